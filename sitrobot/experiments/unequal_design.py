"""The unequal-robots variant's built matrices over its scenes, and how far learned ones agree with them.

Built: in the platform layout a scene holds heavy props on the floor and light ones on the shelf; which
robot takes a light prop up there is decided by its arm, measured on its compiled model
(`sitrobot.skills.reach`: the highest handle it takes from the closest park against the shelf's handle
height), so the built capabilities of a scene are

    alone[p][c] = light props of class c, if robot p reaches the shelf, else 0;   joint[c] = heavy ones

and its matrix `sitrobot.situation.unequal.capability_matrix` of them. `design` gives delta's signs and
the areas over the scene distribution (the trials' own count draws, no physics) and over the run's
scenes as the robot perceived them, with the equal robots' Figure 1 on the same counts for contrast.

Learned: `learned_agreement` updates a `CapabilityPosterior` with the learning trials in index order and
after every fourth k compares it with the built matrices on every cell of the count space (victims and
hazards 1..6 each, split into heavy on the floor and light on the shelf within its capacity): the share
of cells whose most probable area over AREA_SAMPLES posterior draws (as `experiment learn` measures its
area agreement) is the built matrix's, the same for the sign of delta (|delta| < SIGN_TOLERANCE counts
as 0), and both.
"""

from __future__ import annotations

import functools
from collections import Counter
from collections.abc import Sequence
from typing import Any

import numpy as np

from sitrobot.situation import AREA_NAMES, analyze_batch, decide, figure1
from sitrobot.situation.figure1 import OBJECT_CLASSES
from sitrobot.situation.unequal import PERSONS, capability_matrix, capability_outcomes
from sitrobot.situation.unequal_learned import DOERS, WEIGHTS, CapabilityPosterior
from sitrobot.tasks.cleanup_rescue.domain import OPERATOR, ROBOT, ROLES
from sitrobot.tasks.cleanup_rescue.trial import draw_counts, draw_raised
from sitrobot.tasks.cleanup_rescue.trial_config import MAX_PER_KIND

SIGN_TOLERANCE = 0.05  # |delta| below this counts as 0 (balanced) when signs are compared
AGREEMENT_TARGET = 0.90
DISTRIBUTION_SCENES = 2000
_DESIGN_STREAM = 1_000_003  # spawn-key tag of the distribution's scene seeds
_AREA_STREAM = 1_000_004  # spawn-key tag of the learned agreement's posterior draws
AREA_SAMPLES = 1000  # posterior draws per k: the most probable area and sign over them
PERSON = {ROBOT: "robot", OPERATOR: "human"}


@functools.cache
def takes_platform(robots: tuple[str, ...]) -> dict[str, bool]:
    """Per person, whether its robot's arm takes a light prop's handle on the shelf (measured)."""
    from sitrobot.behaviours.params import BehaviourParams
    from sitrobot.skills.reach import handle_ceiling_m
    from sitrobot.world.platform import PLATFORM
    from sitrobot.world.props import prop_geometry
    from sitrobot.world.robot import WheeledManipulator
    from sitrobot.world.robots import robot_spec

    params = BehaviourParams()
    handle = PLATFORM.height_m + max(prop_geometry(f"{c}_light").handle_height_m for c in OBJECT_CLASSES)
    out = {}
    for role, name in zip(ROLES, robots, strict=True):
        robot = WheeledManipulator(spec=robot_spec(name))
        closest_m = robot.spec.reach_m - params.repark_closer_m
        ceiling = handle_ceiling_m(robot, closest_m, params.pre_grasp_height_m)
        out[PERSON[role]] = bool(handle <= ceiling)
    return out


def built_capabilities(light: dict[str, int], heavy: dict[str, int], takes: dict[str, bool]) -> dict:
    return {"alone": {p: {c: (light[c] if takes[p] else 0) for c in OBJECT_CLASSES} for p in PERSONS},
            "joint": {c: heavy[c] for c in OBJECT_CLASSES}}


def sign(delta: float | None) -> str:
    """"+", "-" or "0" (|delta| < SIGN_TOLERANCE, or undefined)."""
    if delta is None or abs(delta) < SIGN_TOLERANCE:
        return "0"
    return "+" if delta > 0 else "-"


def _shares(values: Sequence[str], names: Sequence[str]) -> dict[str, float]:
    counts = Counter(values)
    return {n: counts[n] / len(values) if values else 0.0 for n in names}


def _locations(capabilities: Sequence[dict], totals: Sequence[tuple[int, int]]) -> dict[str, Any]:
    """delta's signs and percentiles and the areas of the built matrices, and the equal robots' signs."""
    decisions = [decide(capability_matrix(c["alone"], c["joint"])) for c in capabilities]
    deltas = [d.location.delta for d in decisions]
    equal = [decide(figure1("dependent", v, h)).location.delta for v, h in totals]
    defined = [x for x in deltas if x is not None]
    return {"scenes": len(decisions), "delta_sign": _shares([sign(x) for x in deltas], "+-0"),
            "delta_percentiles": {str(q): float(np.percentile(defined, q)) for q in (10, 50, 90)}
            if defined else {},
            "areas": _shares([d.area for d in decisions], ("l_l", "l_hh", "l_hl")),
            "equal_robots": {"delta_sign": _shares([sign(x) for x in equal], "+-0")}}


def _split(config, seed: np.random.SeedSequence) -> tuple[dict[str, int], dict[str, int]]:
    """(light on the shelf, heavy on the floor) per class of the trial of `seed`."""
    victims, hazards = draw_counts(config, seed)
    raised = draw_raised(config, seed, victims, hazards)
    assert raised is not None
    light = {"victim": raised[0], "hazard": raised[1]}
    return light, {"victim": victims - light["victim"], "hazard": hazards - light["hazard"]}


def design(cells: dict[str, Any], trials: int, seed: int,
           records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Built matrices over the scene distribution and over the run's scenes (see the module)."""
    config = next(iter(cells.values()))
    takes = takes_platform(tuple(config.robots))
    scenes = np.random.SeedSequence(seed, spawn_key=(_DESIGN_STREAM,)).spawn(DISTRIBUTION_SCENES)
    built, totals = [], []
    for s in scenes:
        light, heavy = _split(config, s)
        built.append(built_capabilities(light, heavy, takes))
        totals.append((light["victim"] + heavy["victim"], light["hazard"] + heavy["hazard"]))
    first = next(iter(cells))
    run = [r for r in records if r.get("condition_name") == first and r.get("status") == "ok"
           and r.get("capabilities")]
    agree = 0
    for r in run:
        s = r["seed_sequence"]
        light, heavy = _split(config, np.random.SeedSequence(s["entropy"], spawn_key=tuple(s["spawn_key"])))
        agree += built_capabilities(light, heavy, takes) == r["capabilities"]
    return {"takes_platform": takes, "sign_tolerance": SIGN_TOLERANCE,
            "distribution": _locations(built, totals),
            "run": _locations([r["capabilities"] for r in run],
                              [(r["victims"], r["hazards"]) for r in run]) if run else {},
            "perceived_as_built": agree / len(run) if run else None}


def count_cells() -> list[tuple[dict[str, int], dict[str, int]]]:
    """Every (light, heavy) split of victims and hazards 1..MAX_PER_KIND each within the shelf's capacity."""
    from sitrobot.world.platform import PLATFORM

    out = []
    for v in range(1, MAX_PER_KIND + 1):
        for h in range(1, MAX_PER_KIND + 1):
            for vl in range(v + 1):
                for hl in range(h + 1):
                    if vl + hl <= PLATFORM.capacity:
                        out.append(({"victim": vl, "hazard": hl}, {"victim": v - vl, "hazard": h - hl}))
    return out


def experience(record: dict[str, Any]) -> list[tuple[str, str, str, bool]]:
    """(doer, class, weight, delivered) of every object a learning trial's robots went for (a joint
    carry's object once, by the doer "joint")."""
    sent = record.get("sent_for") or {}
    joint = bool(record.get("joint_carry"))
    out, seen = [], set()
    for role in ROLES:
        item = sent.get(role)
        if not item or item["object"] in seen:
            continue
        seen.add(item["object"])
        weight = "heavy" if "_heavy_" in item["object"] else "light"
        out.append(("joint" if joint else PERSON[role], item["class"], weight, bool(item["delivered"])))
    return out


def _sign_codes(delta: np.ndarray) -> np.ndarray:
    """0 for "+", 1 for "-", 2 for "0" (|delta| < SIGN_TOLERANCE, or undefined), as `sign`."""
    delta = np.nan_to_num(np.asarray(delta, dtype=np.float64), nan=0.0)
    return np.where(delta >= SIGN_TOLERANCE, 0, np.where(delta <= -SIGN_TOLERANCE, 1, 2))


def _most_probable(codes: np.ndarray, n_codes: int) -> np.ndarray:
    """Per row of (cells, samples) codes, the most frequent one (ties to the lowest code)."""
    counts = np.stack([(codes == k).sum(axis=-1) for k in range(n_codes)], axis=-1)
    return np.argmax(counts, axis=-1)


def _agreement(posterior: CapabilityPosterior, light: np.ndarray, heavy: np.ndarray, truth: np.ndarray,
               rng: np.random.SeedSequence) -> dict[str, float]:
    """Shares of cells whose most probable area, sign of delta and both (over AREA_SAMPLES posterior
    draws) are the built matrix's (truth: (cells, 2) area code, sign code)."""
    robot, human = posterior.sample_outcomes(light, heavy, AREA_SAMPLES, rng)
    cells = robot.shape[0]
    batch = analyze_batch(robot.reshape(-1, 2, 2), human.reshape(-1, 2, 2))
    areas = _most_probable(batch.areas.reshape(cells, -1), len(AREA_NAMES))
    signs = _most_probable(_sign_codes(batch.location.delta).reshape(cells, -1), 3)
    same_area, same_sign = areas == truth[:, 0], signs == truth[:, 1]
    return {"area": float(same_area.mean()), "delta_sign": float(same_sign.mean()),
            "both": float((same_area & same_sign).mean())}


def learned_agreement(records: Sequence[dict[str, Any]], robots: Sequence[str], trials: int,
                      seed: int = 2026) -> dict[str, Any]:
    """The agreement curve k = 0..trials of the learned matrices with the built ones (see the module);
    the posterior draws after k trials come from SeedSequence(seed, (tag, k))."""
    if trials == 0:
        return {}
    takes = takes_platform(tuple(robots))
    cells = count_cells()
    light = np.array([[lt[c] for c in OBJECT_CLASSES] for lt, _ in cells], dtype=float)
    heavy = np.array([[hv[c] for c in OBJECT_CLASSES] for _, hv in cells], dtype=float)
    built = [built_capabilities(lt, hv, takes) for lt, hv in cells]
    alone = np.array([[[b["alone"][p][c] for c in OBJECT_CLASSES] for p in PERSONS] for b in built])
    joint = np.array([[b["joint"][c] for c in OBJECT_CLASSES] for b in built])
    robot, human = capability_outcomes(alone, joint, joint > 0)
    batch = analyze_batch(robot, human)
    truth = np.stack([batch.areas.astype(int), _sign_codes(batch.location.delta)], axis=-1)
    by_k = {int(r["trial"]): r for r in records}
    posterior = CapabilityPosterior()

    def point(k: int) -> dict[str, Any]:
        rng = np.random.SeedSequence(seed, spawn_key=(_AREA_STREAM, k))
        return {"k": k, **_agreement(posterior, light, heavy, truth, rng)}

    curve, used = [point(0)], 0
    for k in range(trials):
        record = by_k.get(k)
        if record is not None and record.get("status") == "ok":
            for doer, _, weight, delivered in experience(record):
                posterior.update(doer, weight, delivered)
            used += 1
        if (k + 1) % 4 == 0 or k + 1 == trials:
            curve.append(point(k + 1))
    theta = posterior.mean()
    return {"cells": len(cells), "trials_used": used, "target": AGREEMENT_TARGET, "curve": curve,
            "samples": AREA_SAMPLES, "observations": posterior.observations(),
            "theta": {d: {w: float(theta[i, j]) for j, w in enumerate(WEIGHTS)} for i, d in enumerate(DOERS)}}


__all__ = ["AGREEMENT_TARGET", "AREA_SAMPLES", "SIGN_TOLERANCE", "built_capabilities", "count_cells",
           "design", "experience", "learned_agreement", "sign", "takes_platform"]
