"""Grasp-and-carry trials behind `sitrobot bench grasp`: full physical runs of the behaviours.

Three kinds of trial, each in its own freshly built scene with props at random placements from the
trial's seed (numpy SeedSequence child):
- pickup: two light hazards and two light victims; the autonomous robot runs cleanup and the
  teleoperated robot rescue at the same time (two pickups per trial). A pickup succeeds when the
  behaviour reports success and its prop lies in the right zone afterwards.
- joint: one heavy hazard and one heavy victim; both robots carry one together (cleanup on even trials,
  rescue on odd ones). Success as above.
- solo_heavy: one heavy prop, one robot alone. A success would be the prop ever leaving the floor for
  transport or reaching the zone; physics should make it fail every time.
"""

from __future__ import annotations

import time

import numpy as np

from sitrobot.bench.grasp_force import GraspForceMonitor, grasp_force_bound_n
from sitrobot.errors import SitrobotError
from sitrobot.tasks.cleanup_rescue.domain import OPERATOR, PHYSICS_STEPS_PER_CONTROL_STEP, ROBOT, destination

TIME_LIMIT_S = 150.0  # [s] simulated; a behaviour still running then counts as failed


def _run(scene, physics, behaviours, monitor: GraspForceMonitor) -> float:
    start = time.perf_counter()
    while not all(b.done for b in behaviours) and physics.data.time < TIME_LIMIT_S:
        for b in behaviours:
            b.step(physics)
        for _ in range(PHYSICS_STEPS_PER_CONTROL_STEP):
            monitor.step()  # physics.step(), with the pads' contact forces read in the middle
    return time.perf_counter() - start


def _monitor(scene, physics) -> GraspForceMonitor:
    """A force monitor on every robot's finger pads against every prop's handle bars (the grasp's
    contacts; a pad pressed against a tipping drum's wall is the arm's push, not the grip's)."""
    bind = physics.bind
    pads = np.concatenate([np.ravel(bind(r.finger_geoms).element_id) for r in scene.robots.values()])
    handles = np.concatenate([np.ravel(bind(list(p.handle_geoms)).element_id) for p in scene.props])
    return GraspForceMonitor(physics, pads, handles)


def _record(scene, physics, behaviour, kind: str) -> dict:
    zone = None
    if behaviour.prop is not None:
        zone = scene.arena.zone_of(behaviour.prop.position())
    delivered = bool(behaviour.success) and zone == destination(behaviour.action)[1]
    summary = behaviour.summary()
    return {
        "trial": kind,
        "behaviour": behaviour.action,
        "object": behaviour.object_name,
        "success": delivered,
        "reported_success": behaviour.success,
        "failure_reason": behaviour.failure_reason or ("" if behaviour.done else "time limit"),
        "zone": zone,
        "max_slip_m": behaviour.max_slip_m,
        "sim_time_s": summary["sim_time_s"],
        "reached_transport": any(t["to"] == "transport" for t in summary["transitions"]),
    }


def run_trial(kind: str, index: int, seed: np.random.SeedSequence) -> list[dict]:
    """One trial of `kind` ("pickup", "joint", "solo_heavy"); a record per behaviour."""
    from sitrobot.behaviours import BehaviourContext, CarryBehaviour, JointCarry, PickCarry
    from sitrobot.world.scene import build_scene, warning_count

    rng = np.random.default_rng(seed)
    if kind == "pickup":
        scene = build_scene({"hazard_light": 2, "victim_light": 2})
    elif kind == "joint":
        scene = build_scene({"hazard_heavy": 1, "victim_heavy": 1})
    elif kind == "solo_heavy":
        scene = build_scene(["hazard_heavy" if index % 2 == 0 else "victim_heavy"])
    else:
        raise SitrobotError(f"unknown trial kind {kind!r}; known: pickup, joint, solo_heavy")
    physics = scene.physics()
    scene.reset(physics, rng)
    context = BehaviourContext(scene, physics)
    behaviours: list[CarryBehaviour]
    if kind == "pickup":
        behaviours = [PickCarry(context, ROBOT, "cleanup"), PickCarry(context, OPERATOR, "rescue")]
    elif kind == "joint":
        action = "cleanup" if index % 2 == 0 else "rescue"
        behaviours = [JointCarry(context, (ROBOT, OPERATOR), action)]
    else:
        action = "cleanup" if index % 2 == 0 else "rescue"
        behaviours = [PickCarry(context, ROBOT, action)]
    monitor = _monitor(scene, physics)
    wall = _run(scene, physics, behaviours, monitor)
    records = [_record(scene, physics, b, kind) for b in behaviours]
    for k, record in enumerate(records):  # warnings are the scene's: counted on its first record
        record.update(index=index, wall_time_s=wall, warnings=warning_count(physics) if k == 0 else 0,
                      final_sim_time_s=float(physics.data.time), peak_grasp_force_n=monitor.peak_n,
                      peak_grasp_force_time_s=monitor.peak_time_s)
        if kind == "solo_heavy":
            # for a lone robot on a heavy prop, "success" would mean it lifted it: it must never happen
            goal = destination(record["behaviour"])[1]
            record["success"] = record["reached_transport"] or record["zone"] == goal
    return records


def heaviest_prop_kg() -> float:
    """[kg] the heaviest prop kind's mass, from the models (sets the grasp-force bound)."""
    from sitrobot.world.props import PROP_KINDS, prop_geometry

    return max(prop_geometry(kind).mass_kg for kind in PROP_KINDS)


def _tasks(trials: int, seed: int) -> list[tuple[str, int, np.random.SeedSequence]]:
    """The (kind, index, SeedSequence) of every trial of one root seed."""
    root = np.random.SeedSequence(seed)
    children = dict(zip(("pickup", "joint", "solo_heavy"), root.spawn(3), strict=True))
    return [(kind, k, s) for kind, child in children.items() for k, s in enumerate(child.spawn(trials))]


def _run_all(trials: int, seeds: list[int], jobs: int) -> tuple[list[dict], float]:
    """Every trial of every seed in one pool of `jobs` processes; the records (each with its seed)."""
    from joblib import Parallel, delayed

    if trials < 1:
        raise SitrobotError(f"--trials must be >= 1, got {trials}")
    tasks = [(seed, kind, k, s) for seed in seeds for kind, k, s in _tasks(trials, seed)]
    start = time.perf_counter()
    runs = Parallel(n_jobs=jobs)(delayed(run_trial)(kind, k, s) for _, kind, k, s in tasks)
    wall = time.perf_counter() - start
    records = []
    for (seed, *_), run in zip(tasks, runs, strict=True):
        for record in run:
            record["seed"] = seed
            records.append(record)
    return records, wall


def figures(records: list[dict], trials: int) -> dict:
    """The figures of `sitrobot bench grasp` over `records` (one seed's or several seeds' pooled);
    `trials`: trials of each kind per seed."""
    def of(kind):
        return [r for r in records if r["trial"] == kind]

    def rate(rows):
        return round(sum(r["success"] for r in rows) / len(rows), 4) if rows else None

    def mean_time(rows):
        times = [r["sim_time_s"] for r in rows if r["sim_time_s"] is not None]
        return round(float(np.mean(times)), 2) if times else None

    carried = [r for r in records if r["trial"] in ("pickup", "joint") and r["reached_transport"]]
    failures = [
        {k: r[k] for k in ("seed", "trial", "index", "behaviour", "object", "failure_reason", "zone",
                           "max_slip_m")}
        for r in records if not r["success"] and r["trial"] != "solo_heavy"
    ]
    peak = max(records, key=lambda r: r["peak_grasp_force_n"])
    return {
        "trials_per_kind": trials,
        "grasp_mode": "friction",
        "pickup_success_rate": rate(of("pickup")),
        "pickups": len(of("pickup")),
        "joint_carry_success_rate": rate(of("joint")),
        "joint_carries": len(of("joint")),
        "solo_heavy_lift_success_rate": rate(of("solo_heavy")),
        "solo_heavy_gave_up_rate": round(
            sum(bool(r["failure_reason"]) and r["reported_success"] is False for r in of("solo_heavy"))
            / max(1, len(of("solo_heavy"))), 4),
        "max_carry_slip_m": round(max((r["max_slip_m"] for r in carried), default=0.0), 5),
        "max_carry_slip_m_by_kind": {
            kind: round(max((r["max_slip_m"] for r in carried if r["trial"] == kind), default=0.0), 5)
            for kind in ("pickup", "joint")
        },
        "max_carry_slip_m_delivered": round(max((r["max_slip_m"] for r in carried if r["success"]),
                                                default=0.0), 5),
        "median_carry_slip_m": round(float(np.median([r["max_slip_m"] for r in carried] or [0.0])), 5),
        "peak_grasp_force_n": round(float(peak["peak_grasp_force_n"]), 1),
        "peak_grasp_force_at": {k: peak[k] for k in ("seed", "trial", "index", "peak_grasp_force_time_s")},
        "grasp_force_bound_n": round(grasp_force_bound_n(heaviest_prop_kg()), 1),
        "mean_sim_time_s": {"pickup": mean_time(of("pickup")), "joint_carry": mean_time(of("joint")),
                            "solo_heavy": mean_time(of("solo_heavy"))},
        "mean_wall_time_per_trial_s": round(float(np.mean([r["wall_time_s"] for r in records])), 2),
        "warnings": int(sum(r["warnings"] for r in records)),
        "failures": failures,
    }


def run_benchmark(trials: int, seed: int, jobs: int = 1, progress=None) -> dict:
    """All three kinds, `trials` each, in `jobs` processes; the figures of `sitrobot bench grasp`."""
    records, wall = _run_all(trials, [seed], jobs)
    return {**figures(records, trials), "seed": seed, "wall_time_s": round(wall, 1), "jobs": jobs}


def run_seeds(trials: int, seeds: list[int], jobs: int = 1) -> dict:
    """`run_benchmark` for each of `seeds` (in one pool): the figures per seed and pooled over all."""
    if not seeds or len(set(seeds)) != len(seeds):
        raise SitrobotError(f"--seeds must name distinct seeds, got {seeds}")
    records, wall = _run_all(trials, seeds, jobs)
    per_seed = {str(s): figures([r for r in records if r["seed"] == s], trials) for s in seeds}
    return {"seeds": seeds, "trials_per_kind": trials, "per_seed": per_seed,
            "pooled": figures(records, trials), "wall_time_s": round(wall, 1), "jobs": jobs}
