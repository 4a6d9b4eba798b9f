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
after every k compares the posterior-mean matrix with the built one on every cell of the count space
(victims and hazards 1..6 each, split into heavy on the floor and light on the shelf within its
capacity): the share of cells with the same area, the same sign of delta, and both.
"""

from __future__ import annotations

import functools
from collections import Counter
from collections.abc import Sequence
from typing import Any

import numpy as np

from sitrobot.situation import decide, figure1
from sitrobot.situation.figure1 import OBJECT_CLASSES
from sitrobot.situation.unequal import PERSONS, capability_matrix
from sitrobot.situation.unequal_learned import CapabilityPosterior
from sitrobot.tasks.cleanup_rescue.domain import OPERATOR, ROBOT, ROLES
from sitrobot.tasks.cleanup_rescue.trial import draw_counts, draw_raised
from sitrobot.tasks.cleanup_rescue.trial_config import MAX_PER_KIND

SIGN_TOLERANCE = 0.05  # |delta| below this counts as 0 (balanced) when signs are compared
AGREEMENT_TARGET = 0.90
DISTRIBUTION_SCENES = 2000
_DESIGN_STREAM = 1_000_003  # spawn-key tag of the distribution's scene seeds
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


def _agreement(posterior: CapabilityPosterior, cells, truth) -> dict[str, float]:
    area = delta = both = 0
    for (light, heavy), (true_area, true_sign) in zip(cells, truth, strict=True):
        d = decide(posterior.matrix({"light": light, "heavy": heavy}))
        same_area, same_sign = d.area == true_area, sign(d.location.delta) == true_sign
        area += same_area
        delta += same_sign
        both += same_area and same_sign
    n = len(cells)
    return {"area": area / n, "delta_sign": delta / n, "both": both / n}


def learned_agreement(records: Sequence[dict[str, Any]], robots: Sequence[str],
                      trials: int) -> dict[str, Any]:
    """The agreement curve k = 0..trials of the learned matrices with the built ones (see the module)."""
    if trials == 0:
        return {}
    takes = takes_platform(tuple(robots))
    cells = count_cells()
    truth = []
    for light, heavy in cells:
        d = decide(capability_matrix(**_as_kwargs(built_capabilities(light, heavy, takes))))
        truth.append((d.area, sign(d.location.delta)))
    by_k = {int(r["trial"]): r for r in records}
    posterior = CapabilityPosterior()
    curve, used = [{"k": 0, **_agreement(posterior, cells, truth)}], 0
    for k in range(trials):
        record = by_k.get(k)
        if record is not None and record.get("status") == "ok":
            for doer, category, weight, delivered in experience(record):
                posterior.update(doer, category, weight, delivered)
            used += 1
        if k + 1 in (1, 2, 4, 8, 12, 16, 20, 24, 28, 32, 36, 40) or k + 1 == trials:
            curve.append({"k": k + 1, **_agreement(posterior, cells, truth)})
    doers = ("robot", "human", "joint")
    theta = posterior.mean()
    return {"cells": len(cells), "trials_used": used, "target": AGREEMENT_TARGET, "curve": curve,
            "observations": posterior.observations(),
            "theta": {d: {c: {w: float(theta[i, k, j]) for j, w in enumerate(("light", "heavy"))}
                          for k, c in enumerate(OBJECT_CLASSES)} for i, d in enumerate(doers)}}


def _as_kwargs(capabilities: dict) -> dict:
    return {"alone": capabilities["alone"], "joint": capabilities["joint"]}


__all__ = ["AGREEMENT_TARGET", "SIGN_TOLERANCE", "built_capabilities", "count_cells", "design", "experience",
           "learned_agreement", "sign", "takes_platform"]
