"""`sitrobot bench physics`: speed and quality of the simulation's physics (no rendering, no task).

Figures, each from one function in FIGURES (a new figure is one more function appended there):
- scene_figures: the full scene (2 robots, 12 objects from sitrobot.world.scene.DEFAULT_OBJECTS) built and
  compiled (`compile_s`), reset from the seed, then stepped for `--seconds` of simulated time with both
  robots turning in place in the staging area while the objects rest: `steps_per_s` (raw mj_step through
  dm_control's Physics, one thread; `steps_per_cpu_s` counts this process's CPU time only, steadier on
  a shared machine), `realtime_factor`, `warnings` (MuJoCo warnings over the run) and
  `rest_drift_m` (largest displacement of an object over the run, after 0.5 s of settling). The same
  run without MuJoCo 4's sleeping gives `steps_per_s_no_sleep`, so `sleep_speedup` says what sleeping buys,
  and on the scene compiled without its draw-only geoms (`sitrobot.world.physics_only`, what an
  experiment's trials step) `steps_per_cpu_s_physics_only` and `physics_only_speedup`.
- drive_figures: a straight drive at 0.4 m/s for 3 s (`drive_speed_rel_error` over the last second,
  `drive_heading_change_rad`) and a turn in place at 1 rad/s (`turn_rate_rel_error`, `turn_displacement_m`).
- lift_figures: one robot's lift capacity `lift_capacity_kg` (bisection, sitrobot.bench.lift) against the
  props' masses; `heavy_needs_two_robots` is M/2 < C < M.
- task_figures: `task_over_raw`, the cleanup-and-rescue task's stepping (composer, behaviours, IK,
  observables) over raw mj_step of the same model, same controls, same steps (sitrobot.bench.task_overhead).
- trial_figures: `trial_over_raw`, `--trials` whole trials of Figure 8 (build, reset, every control step,
  the result) over raw mj_step replaying their trajectories, and `build_s`, getting a trial's
  environment ready (median), `first_build_s` what a worker pays once per condition
  (sitrobot.bench.trial_overhead).
- stage_figures: the stage split of raw mj_step in sampled states of the first 4 Figure 8 trials
  (`stage_collision_share`, `stage_constraint_solve_share`, `stage_rest_share` of a step, with the
  median contacts, constraint rows and awake dofs; sitrobot.bench.stage_split).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seconds", type=float, default=20.0, metavar="S",
                        help="simulated seconds of the timed scene run (default 20)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the object placement (default 0)")
    parser.add_argument("--trials", type=int, default=8, metavar="K",
                        help="whole trials of Figure 8 timed for trial_over_raw (default 8, at least 3)")
    parser.add_argument("--trial-time-limit", type=float, default=None, metavar="S",
                        help="cut those trials at S simulated seconds (default: their own time limit)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def _scene_run(seconds: float, seed: int, sleep: bool, visuals: bool = True) -> dict:
    import numpy as np

    from sitrobot.world.physics_only import compile_physics
    from sitrobot.world.scene import build_scene, warning_count

    start = time.perf_counter()
    scene = build_scene(sleep=sleep)
    physics = scene.physics() if visuals else compile_physics(scene.mjcf_model, visuals=False)
    compile_s = time.perf_counter() - start
    seed_bits = np.random.SeedSequence(seed).generate_state(1)[0]
    scene.reset(physics, np.random.RandomState(seed_bits))
    for robot in scene.robots.values():
        robot.drive(physics, 0.0, 0.8)  # spin in place: awake, but away from the objects
    dt = physics.model.opt.timestep
    for _ in range(int(round(0.5 / dt))):  # settle
        physics.step()
    resting = np.array([p.position(physics) for p in scene.props])
    n_steps = int(round(seconds / dt))
    start, cpu_start = time.perf_counter(), time.process_time()
    for _ in range(n_steps):
        physics.step()
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    drift = np.linalg.norm(np.array([p.position(physics) for p in scene.props]) - resting, axis=1)
    return {
        "n_robots": len(scene.robots),
        "n_objects": len(scene.props),
        "compile_s": compile_s,
        "steps_per_s": n_steps / wall,
        "steps_per_cpu_s": n_steps / cpu,
        "warnings": warning_count(physics),
        "rest_drift_m": float(drift.max()),
    }


def scene_figures(args: argparse.Namespace) -> dict:
    """Full-scene speed, warnings and resting drift, with and without sleeping, and with sleeping on
    the scene compiled without its draw-only geoms (what experiments step; the better of two runs of
    each, alternating, for their ratio `physics_only_speedup`)."""
    runs = [_scene_run(args.seconds, args.seed, sleep=True, visuals=visuals)
            for _ in range(2) for visuals in (True, False)]
    with_sleep = max(runs[0::2], key=lambda run: run["steps_per_cpu_s"])
    physics_only = max(runs[1::2], key=lambda run: run["steps_per_cpu_s"])
    without = _scene_run(args.seconds, args.seed, sleep=False)
    timestep = 0.002
    return {
        **with_sleep,
        "steps_per_cpu_s_physics_only": physics_only["steps_per_cpu_s"],
        "physics_only_speedup": physics_only["steps_per_cpu_s"] / with_sleep["steps_per_cpu_s"],
        "rest_drift_m_physics_only": physics_only["rest_drift_m"],
        "realtime_factor": with_sleep["steps_per_s"] * timestep,
        "steps_per_s_no_sleep": without["steps_per_s"],
        "steps_per_cpu_s_no_sleep": without["steps_per_cpu_s"],
        "sleep_speedup": with_sleep["steps_per_cpu_s"] / without["steps_per_cpu_s"],
        "warnings": with_sleep["warnings"] + without["warnings"] + physics_only["warnings"],
        "rest_drift_m": max(with_sleep["rest_drift_m"], without["rest_drift_m"]),
        "rest_drift_m_no_sleep": without["rest_drift_m"],
    }


def drive_figures(args: argparse.Namespace) -> dict:
    """Straight-drive speed error and heading, turn-in-place rate and displacement."""
    from sitrobot.bench.drive import drive_trial

    straight = drive_trial(v=0.4, omega=0.0, duration_s=3.0)
    turn = drive_trial(v=0.0, omega=1.0, duration_s=3.0)
    return {
        "drive_speed_rel_error": straight.speed_rel_error,
        "drive_heading_change_rad": abs(straight.heading_change_rad),
        "turn_rate_rel_error": turn.yaw_rate_rel_error,
        "turn_displacement_m": turn.displacement_m,
        "drive_warnings": straight.warnings + turn.warnings,
    }


def lift_figures(args: argparse.Namespace) -> dict:
    """One robot's lift capacity C by bisection on the per-gripper load of a two-robot drum lift
    (0.05 kg resolution), against the light and heavy props' masses."""
    from sitrobot.bench.lift import lift_capacity_sweep
    from sitrobot.world.props import PROP_KINDS, prop_geometry

    held, dropped = 3.0, 10.0  # [kg] per gripper: bracket (checked below)
    if not lift_capacity_sweep([held])[0][1] or lift_capacity_sweep([dropped])[0][1]:
        raise RuntimeError("lift capacity outside the 3-10 kg bracket")
    while dropped - held > 0.05:
        middle = 0.5 * (held + dropped)
        if lift_capacity_sweep([middle])[0][1]:
            held = middle
        else:
            dropped = middle
    heavy = max(prop_geometry(k).mass_kg for k in PROP_KINDS if k.endswith("_heavy"))
    light = max(prop_geometry(k).mass_kg for k in PROP_KINDS if k.endswith("_light"))
    return {
        "lift_capacity_kg": held,
        "light_mass_kg": light,
        "heavy_mass_kg": heavy,
        "heavy_needs_two_robots": bool(heavy / 2 < held < heavy),
    }


def task_figures(args: argparse.Namespace) -> dict:
    """`task_over_raw`: the CleanupRescue task's stepping over raw mj_step (sitrobot.bench.task_overhead)."""
    from sitrobot.bench.task_overhead import task_figures as figures

    return figures(args)


def trial_figures(args: argparse.Namespace) -> dict:
    """`trial_over_raw`: whole trials over raw mj_step of their trajectories (bench.trial_overhead)."""
    from sitrobot.bench.trial_overhead import trial_figures as figures

    return figures(args)


def stage_figures(args: argparse.Namespace) -> dict:
    """Shares of raw mj_step's stages in sampled Figure 8 states (sitrobot.bench.stage_split)."""
    from sitrobot.bench.stage_split import stage_split
    from sitrobot.experiments.cleanup import DEFAULT_SEED

    return stage_split(4, DEFAULT_SEED, time_limit_s=args.trial_time_limit)


# Each returns a dict of figures; `sitrobot bench physics` prints their union in this order.
FIGURES: list[Callable[[argparse.Namespace], dict]] = [
    scene_figures, drive_figures, lift_figures, task_figures, trial_figures, stage_figures,
]


MAX_SECONDS = 3600.0  # [s] simulated: an hour of the scene is ~10 min of wall time at ~3000 steps/s


def run(args: argparse.Namespace) -> int:
    from sitrobot.errors import UsageError

    if not 0 < args.seconds <= MAX_SECONDS:  # NaN fails too; inf was an OverflowError traceback
        raise UsageError(f"--seconds must lie in (0, {MAX_SECONDS:g}] simulated seconds, got {args.seconds}")
    if args.seed < 0:
        raise UsageError(f"--seed must be a non-negative integer, got {args.seed}")
    if args.trials < 3:
        raise UsageError(f"--trials must be at least 3 (both conditions), got {args.trials}")
    if args.trial_time_limit is not None:
        from sitrobot.experiments.trials import check_time_limit

        check_time_limit(args.trial_time_limit, "--trial-time-limit")
    figures: dict = {}
    for figure in FIGURES:
        figures.update(figure(args))
    from sitrobot.commands.formatting import print_figures

    print_figures(figures, args.json)
    return 0
