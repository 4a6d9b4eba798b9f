"""Learning curves of `experiment learn`, computed from its trial records alone (no physics here).

For each prior and condition, the posterior after k = 0..K learning trials (the prior updated with
trials 1..k in index order) gives

* `area_agreement`: the share of (V, H) in {1..6}^2 whose most probable area, over `area_samples`
  posterior samples (one draw of the delivery probabilities, seeded by (seed, condition, k), makes
  every cell's matrices), equals the area of the Figure 1 matrix; cells whose P(area) is near an even
  split flip with the draw, so `p_figure1_area`, the mean over the cells of P(Figure 1's area), says
  how settled the agreement is;
* `ci_width`: per dimension, the mean over those cells of the width of the 90 % credible interval;
* `robots`: victims rescued, hazards cleaned, net outcome (both robots) and the robot's own outcome on
  the evaluation scenes of a robot deciding from that posterior, by each rule: on scene m it takes the
  action a `--situation learned` trial on that scene would take (its posterior samples seeded by child 2
  of the scene's seed), and scores what the evaluation run with that robot action delivered.

`given` holds the same figures for robots given the Figure 1 matrix: by Figure 5's process (the
`--situation figure1` robot; what most_probable_area does with a posterior without spread) and by the
expected_outcome rule on Figure 1 alone.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from sitrobot.situation import (
    AREA_NAMES,
    CONDITIONS,
    DEFAULT_MAPPING,
    DIMENSIONS,
    UNCERTAIN_RULES,
    DeliveryPosterior,
    decide,
    decide_uncertain,
    figure1,
    location_distribution,
)
from sitrobot.situation.figure1 import outcomes
from sitrobot.situation.learned import PRIORS
from sitrobot.tasks.cleanup_rescue.choice import robot_decision
from sitrobot.tasks.cleanup_rescue.domain import ACTIONS
from sitrobot.tasks.cleanup_rescue.experience import deliveries
from sitrobot.tasks.cleanup_rescue.learned_choice import PARTNER_MODEL, LearnedSituation
from sitrobot.tasks.cleanup_rescue.trial import decision_seed
from sitrobot.tasks.cleanup_rescue.trial_config import MAX_PER_KIND

CELLS = [(v, h) for v in range(1, MAX_PER_KIND + 1) for h in range(1, MAX_PER_KIND + 1)]
_AREA_STREAM = 1_000_002  # spawn-key tag of the area samples' seeds (apart from the trials' children)


def figure1_areas(condition: str) -> np.ndarray:
    """(36,) area codes of the Figure 1 matrices over CELLS."""
    return np.array([AREA_NAMES.index(decide(figure1(condition, v, h)).area) for v, h in CELLS])


def posterior_location(posterior: DeliveryPosterior, condition: str, samples: int,
                       rng: np.random.SeedSequence) -> tuple[np.ndarray, dict[str, float | None]]:
    """(36, areas) P(area) over CELLS, and the mean credible-interval width per dimension."""
    c = CONDITIONS.index(condition)
    draws = posterior.sample(samples, np.random.default_rng(rng))[:, c]
    robot, human = zip(*(outcomes(draws, v, h) for v, h in CELLS), strict=True)
    dist = location_distribution(np.stack(robot), np.stack(human))
    widths: dict[str, float | None] = {}
    for name in DIMENSIONS:
        width = np.diff(dist.intervals[name], axis=-1)[..., 0]
        widths[name] = float(np.nanmean(width)) if np.isfinite(width).any() else None
    return np.asarray(dist.p_area), widths


def area_agreement(p_area: np.ndarray, condition: str) -> dict[str, Any]:
    """How far the most probable areas of P(area) (36, areas) over CELLS agree with Figure 1's:
    `area_agreement` the share of cells whose most probable area is Figure 1's (ties to the mapping's
    first area, as most_probable_area), `p_figure1_area` the mean over the cells of P(Figure 1's area),
    `disagreeing_cells` the [V, H] of the others."""
    truth = figure1_areas(condition)
    areas = np.argmax(p_area, axis=-1)
    return {"area_agreement": float(np.mean(areas == truth)),
            "p_figure1_area": float(np.mean(p_area[np.arange(len(CELLS)), truth])),
            "disagreeing_cells": [list(CELLS[i]) for i in np.flatnonzero(areas != truth)]}


def _seed(record: dict[str, Any]) -> np.random.SeedSequence:
    s = record["seed_sequence"]
    return np.random.SeedSequence(s["entropy"], spawn_key=tuple(s["spawn_key"]))


def _score(record: dict[str, Any]) -> dict[str, float]:
    victims, hazards = int(record["delivered"]["victims"]), int(record["delivered"]["hazards"])
    robot, operator = float(record["outcome"]["robot"]), float(record["outcome"]["operator"])
    return {"victims_rescued": victims, "hazards_cleaned": hazards, "net_outcome": robot + operator,
            "robot_outcome": robot}


def _total(rows: Iterable[dict[str, float]]) -> dict[str, float]:
    keys = ("victims_rescued", "hazards_cleaned", "net_outcome", "robot_outcome")
    rows = list(rows)
    return {k: sum(r[k] for r in rows) for k in keys}


def evaluation_scenes(records: Sequence[dict[str, Any]], condition: str) -> list[dict[str, Any]]:
    """The evaluation scenes of `condition` with both robot actions completed: perceived counts, the
    scene's seed and the score of each robot action."""
    runs: dict[int, dict[str, dict[str, Any]]] = {}
    for r in records:
        for action in ACTIONS:
            if r["condition_name"] == f"eval-{condition}-{action}":
                runs.setdefault(int(r["trial"]), {})[action] = r
    scenes = []
    for m in sorted(runs):
        pair = runs[m]
        if len(pair) != len(ACTIONS) or any(r.get("status") != "ok" for r in pair.values()):
            continue
        first = pair[ACTIONS[0]]
        scenes.append({"trial": m, "victims": int(first["perceived"]["victims"]),
                       "hazards": int(first["perceived"]["hazards"]), "seed": _seed(first),
                       "score": {a: _score(r) for a, r in pair.items()}})
    return scenes


def learned_actions(posterior: DeliveryPosterior, condition: str, scene: dict[str, Any], samples: int,
                    convention: str) -> dict[str, str]:
    """The action the learned robot takes on `scene` under each rule (one decide_uncertain call: its
    samples are the trial's, its `actions` hold f(most probable area)'s action as well)."""
    situation = LearnedSituation(posterior, "expected_outcome", samples, decision_seed(scene["seed"]))
    belief = situation.decide(condition, scene["victims"], scene["hazards"], "situation", convention)
    u = belief.uncertain
    return {"expected_outcome": ACTIONS[u.action_index],
            "most_probable_area": ACTIONS[u.actions[DEFAULT_MAPPING.transformation(u.area)]]}


def given_actions(condition: str, scene: dict[str, Any], convention: str) -> dict[str, str]:
    """The actions of robots given Figure 1: Figure 5's process, and the expected_outcome rule."""
    m = figure1(condition, scene["victims"], scene["hazards"])
    process = robot_decision(m, "situation", convention)
    rule = decide_uncertain(m.robot[None], m.human[None], "expected_outcome", partner=PARTNER_MODEL,
                            convention=convention, tie="partner")
    return {"figure1_process": ACTIONS[int(process.action_index)],
            "figure1_expected_outcome": ACTIONS[rule.action_index]}


def condition_curve(records: Sequence[dict[str, Any]], condition: str, prior: tuple[float, float], *,
                    trials: int, seed: int, area_samples: int, samples: int,
                    convention: str = "kelley") -> dict[str, Any]:
    """The curve of one condition under one prior, k = 0..trials."""
    learning = sorted((r for r in records if r["condition_name"] == f"learn-{condition}"
                       and int(r["trial"]) < trials), key=lambda r: int(r["trial"]))
    scenes = evaluation_scenes(records, condition)
    c = CONDITIONS.index(condition)
    posterior = DeliveryPosterior(prior)
    curve, used = [], 0
    by_k = {int(r["trial"]): r for r in learning}
    for k in range(trials + 1):
        if k > 0 and k - 1 in by_k and by_k[k - 1].get("status") == "ok":
            posterior.update(deliveries(by_k[k - 1]))
            used += 1
        rng = np.random.SeedSequence(seed, spawn_key=(_AREA_STREAM, c, k))
        p_area, widths = posterior_location(posterior, condition, area_samples, rng)
        chosen = [learned_actions(posterior, condition, s, samples, convention) for s in scenes]
        robots = {f"learned_{rule}": _total(s["score"][a[rule]] for s, a in zip(scenes, chosen, strict=True))
                  for rule in UNCERTAIN_RULES}
        curve.append({"k": k, "trials_used": used, **area_agreement(p_area, condition),
                      "ci_width": widths, "robots": robots})
    given = [given_actions(condition, s, convention) for s in scenes]
    baselines = {name: _total(s["score"][a[name]] for s, a in zip(scenes, given, strict=True))
                 for name in ("figure1_process", "figure1_expected_outcome")}
    return {"curve": curve, "given": baselines, "evaluation_scenes": len(scenes),
            "learning_trials": len(learning), "learning_trials_used": used, "posterior": posterior}


def learn_curves(records: Sequence[dict[str, Any]], priors: Sequence[str], **options: Any) -> dict[str, Any]:
    """prior name -> condition -> condition_curve(...) (its `posterior` the final one of that condition)."""
    return {name: {condition: condition_curve(records, condition, PRIORS[name], **options)
                   for condition in CONDITIONS} for name in priors}
