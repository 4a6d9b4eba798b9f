"""The partners experiment's statistics: per-cell means with 95% intervals, paired tests, identification.

Each trial is a repeated interaction; its metrics are summed over its rounds: victims rescued, hazards
cleaned, each robot's net outcome and both robots' together. A cell (condition x robot strategy x
operator type) gives the mean of each over its trials with a two-sided 95% Student-t interval. Trial k
of every cell has the same seed (the same scene and, for a random operator, the same coin flips), so
partner_model and situation are compared pairwise: the mean of the differences, its interval, the paired
t-test and the Wilcoxon signed-rank test.

Identification: before each round the partner-modelling robot predicts the operator's action
distribution; the probability it gave the operator's actual action says how well it knew the operator
by then (types that act alike on every matrix seen cannot be told apart, but need not be). Per trial,
the robot "predicts the operator from round k" when from round k on, in every round the trial played,
the action it thought more likely was the one the operator took; the cell gives the median k and the
share of trials that reached one. The posterior of the operator's true type is reported too, where the
operator has one.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from sitrobot.experiments.runner import KEY
from sitrobot.experiments.stats import mean_ci95, paired_p
from sitrobot.interaction.record import totals, trial_rounds

METRICS = ("victims", "hazards", "net_robot", "net_operator", "net")
KNOWN = 0.9  # a round's prediction "knows" the operator when it gives the actual action this probability
PREDICTED = 0.5  # ... and "predicts" it when it gives the actual action more than this


def trial_metrics(record: dict[str, Any]) -> dict[str, float]:
    """The metrics of one trial's record, summed over its rounds."""
    summed = record.get("totals") or totals(trial_rounds(record))
    robot, operator = float(summed["outcome"]["robot"]), float(summed["outcome"]["operator"])
    return {
        "victims": float(summed["delivered"]["victims"]), "hazards": float(summed["delivered"]["hazards"]),
        "net_robot": robot, "net_operator": operator, "net": robot + operator,
        "rounds": float(summed["rounds"]),
    }


def _stat(values: list[float]) -> dict[str, float | int | None]:
    if not values:
        return {"mean": None, "ci95": None, "n": 0}
    mean, ci, n = mean_ci95(np.asarray(values))
    return {"mean": mean, "ci95": None if np.isnan(ci) else ci, "n": n}


def predicted_from(p_actual: list[float]) -> int | None:
    """The first round (1-based) from which on every probability of the operator's actual action in
    p_actual (one per round played) is above PREDICTED; None when the last round's is not."""
    first = None
    for k, p in enumerate(p_actual):
        if p > PREDICTED:
            first = k + 1 if first is None else first
        else:
            first = None
    return first


def identification(records: list[dict[str, Any]], rounds: int) -> dict[str, Any]:
    """Per round (1..rounds): the mean predicted probability of the operator's actual action, the shares
    of trials in which it was at least KNOWN and above PREDICTED, and the mean posterior of the true type
    after the round; per trial the round it predicted the operator from (`predicted_from`): its median
    over the trials that reached one and their share."""
    predicted: list[list[float]] = [[] for _ in range(rounds)]
    true_type: list[list[float]] = [[] for _ in range(rounds)]
    firsts: list[int | None] = []
    followed: list[bool] = []
    for record in records:
        trial_p: list[float] = []
        for r in trial_rounds(record):
            belief, k = r.get("belief"), int(r["round"]) - 1
            if not belief or k >= rounds:
                continue
            p = float(belief["predicted_operator"][r["operator_action"]])
            followed.append(bool(belief.get("followed", True)))
            predicted[k].append(p)
            trial_p.append(p)
            if r.get("operator_type") in belief["posterior"]:
                true_type[k].append(float(belief["posterior"][r["operator_type"]]))
        if trial_p:
            firsts.append(predicted_from(trial_p))
    reached = [k for k in firsts if k is not None]
    return {
        "p_actual_action": [float(np.mean(p)) if p else None for p in predicted],
        "share_known": [float(np.mean(np.asarray(p) >= KNOWN)) if p else None for p in predicted],
        "share_predicted": [float(np.mean(np.asarray(p) > PREDICTED)) if p else None for p in predicted],
        "posterior_true_type": [float(np.mean(t)) if t else None for t in true_type],
        "trials": [len(p) for p in predicted],
        "predicted_from_median": float(np.median(reached)) if reached else None,
        "predicted_from_share": len(reached) / len(firsts) if firsts else None,
        "followed": float(np.mean(followed)) if followed else 0.0,
    }


def learning_curve(records: list[dict[str, Any]]) -> dict[str, Any]:
    """Over the trial index (0, 1, ...): each trial's victims and hazards (None: failed) and, for a
    strategy with a belief, the probability its first round gave the operator's actual action and
    whether it followed its prediction there; the trial from which on (1-based) every first-round
    prediction was right (`predicted_from` over the trials: for a belief carried across trials, when
    it has learned the operator), and the trial from which on it followed its prediction in every
    first round (None: not in the last one)."""
    by_index = {int(r["trial"]): r for r in records}
    n = max(by_index) + 1 if by_index else 0
    victims: list[float | None] = []
    hazards: list[float | None] = []
    p_first: list[float | None] = []
    followed: list[bool | None] = []
    for k in range(n):
        record = by_index.get(k)
        ok = record is not None and record.get("status") == "ok"
        metrics = trial_metrics(record) if ok and record is not None else None
        victims.append(None if metrics is None else metrics["victims"])
        hazards.append(None if metrics is None else metrics["hazards"])
        rounds = trial_rounds(record) if ok and record is not None else []
        belief = rounds[0].get("belief") if rounds else None
        p_first.append(None if not belief
                       else float(belief["predicted_operator"][rounds[0]["operator_action"]]))
        followed.append(None if not belief else bool(belief.get("followed", True)))
    played = [p for p in p_first if p is not None]
    complete = bool(played) and len(played) == n
    return {"victims": victims, "hazards": hazards, "p_actual_first_round": p_first,
            "followed_first_round": followed,
            "predicted_from_trial": predicted_from(played) if complete else None,
            "followed_from_trial": predicted_from([float(bool(f)) for f in followed]) if complete else None}


def rounds_to_know(ident: dict[str, Any]) -> int | None:
    """The first round from which on at least 90% of the trials predicted the operator's action with
    probability KNOWN or more (None when no such round)."""
    shares = ident["share_known"]
    for k, share in enumerate(shares):
        # rounds no trial reached (the area was empty by then) do not count against it
        if share is not None and all(s >= 0.9 for s in shares[k:] if s is not None):
            return k + 1
    return None


def summarise_cell(records: list[dict[str, Any]], rounds: int) -> dict[str, Any]:
    """One cell's summary: counts, metric statistics, actions, failures, time, identification."""
    ok = [r for r in records if r.get("status") == "ok"]
    metrics = [trial_metrics(r) for r in ok]
    all_rounds = [x for r in ok for x in trial_rounds(r)]
    summary: dict[str, Any] = {
        "trials": len(records),
        "completed": len(ok),
        "failed_trials": len(records) - len(ok),
        "failure_reasons": sorted({str(r.get("reason")) for r in records if r.get("status") != "ok"}),
        **{name: _stat([m[name] for m in metrics]) for name in METRICS},
        "rounds_played": _stat([m["rounds"] for m in metrics]),
        "coordination": float(np.mean([x["robot_action"] == x["operator_action"] for x in all_rounds]))
        if all_rounds else None,
        "robot_behaviour_failures": sum(1 for x in all_rounds if x["failures"].get("robot")),
        "operator_behaviour_failures": sum(1 for x in all_rounds if x["failures"].get("operator")),
        "sim_time_s": sum(float(r["sim_time_s"]) for r in ok),
        "wall_time_s": sum(float(r.get("wall_time_s", 0.0)) for r in records),
        "cpu_time_s": sum(float(r.get("cpu_time_s", 0.0)) for r in records),
        "trial_rounds": len(all_rounds),
    }
    if any(x.get("belief") for x in all_rounds):
        ident = identification(ok, rounds)
        summary["identification"] = {**ident, "rounds_to_know": rounds_to_know(ident)}
    summary["learning_curve"] = learning_curve(records)
    return summary


def paired(a: list[dict[str, Any]], b: list[dict[str, Any]]) -> dict[str, Any]:
    """a minus b, trial by trial (trials completed in both), for each metric."""
    from scipy.stats import wilcoxon

    by_trial_a = {r["trial"]: trial_metrics(r) for r in a if r.get("status") == "ok"}
    by_trial_b = {r["trial"]: trial_metrics(r) for r in b if r.get("status") == "ok"}
    common = sorted(set(by_trial_a) & set(by_trial_b))
    out: dict[str, Any] = {"pairs": len(common)}
    for name in METRICS:
        x = np.array([by_trial_a[k][name] for k in common])
        y = np.array([by_trial_b[k][name] for k in common])
        diff = x - y
        entry: dict[str, Any] = {"mean_difference": None, "ci95": None, "t_p": None, "wilcoxon_p": None}
        if len(common) >= 2:
            mean, ci, _ = mean_ci95(diff)
            entry.update(mean_difference=mean, ci95=None if np.isnan(ci) else ci, t_p=paired_p(x, y))
            entry["wilcoxon_p"] = 1.0 if not diff.any() else float(wilcoxon(x, y).pvalue)
        elif len(common) == 1:
            entry["mean_difference"] = float(diff[0])
        out[name] = entry
    return out


def summarise(records: Iterable[dict[str, Any]], cells: dict[str, Any], rounds: int,
              against: str = "situation") -> dict[str, Any]:
    """Every cell's summary and the paired comparisons of each partner-modelling strategy against
    `against` for each (condition, operator) in which both were run (keyed "condition-operator" for
    partner_model, "condition-operator-strategy" for the others). cells: name -> TrialConfig."""
    from sitrobot.interaction.strategies import PARTNER_MODELS

    records = list(records)
    by_cell = {name: [r for r in records if r.get(KEY) == name] for name in cells}
    summary: dict[str, Any] = {
        "cells": {name: summarise_cell(rows, rounds) for name, rows in by_cell.items()}, "paired": {},
    }
    played = sum(c["trial_rounds"] for c in summary["cells"].values())
    cpu = sum(c["cpu_time_s"] for c in summary["cells"].values())
    summary["cost"] = {"trial_rounds": played, "cpu_time_s": cpu,
                       "cpu_s_per_trial_round": cpu / played if played else None}
    for name, config in cells.items():
        if config.strategy not in PARTNER_MODELS:
            continue
        other = next((n for n, c in cells.items() if c.strategy == against
                      and (c.condition, c.operator) == (config.condition, config.operator)), None)
        if other is not None:
            key = f"{config.condition}-{config.operator}"
            key += "" if config.strategy == "partner_model" else f"-{config.strategy}"
            summary["paired"][key] = {"a": name, "b": other, "strategy": config.strategy,
                                      **paired(by_cell[name], by_cell[other])}
    return summary


def mean_text(stat: dict[str, Any], digits: int = 1) -> str:
    """A cell's statistic (`summarise_cell`'s {"mean", "ci95"}) as "mean±half-width" with `digits`
    decimals; "-" where there was nothing to average."""
    if stat["mean"] is None:
        return "-"
    ci = "" if stat["ci95"] is None else f"±{stat['ci95']:.{digits}f}"
    return f"{stat['mean']:.{digits}f}{ci}"


def paired_text(comparison: dict[str, Any], metrics: tuple[str, ...] = ("victims", "hazards", "net")) -> str:
    """One paired comparison (`paired`'s entry) as text: per metric the mean difference ± its 95 %
    half-width (paired t-test p, Wilcoxon p), "-" where there were no pairs."""
    parts = []
    for metric in metrics:
        entry = comparison[metric]
        if entry["mean_difference"] is None:
            parts.append(f"{metric} -")
            continue
        ci = "" if entry["ci95"] is None else f" ± {entry['ci95']:.2f}"
        ps = "" if entry["t_p"] is None else f" (p {entry['t_p']:.2g}, {entry['wilcoxon_p']:.2g})"
        parts.append(f"{metric} {entry['mean_difference']:+.2f}{ci}{ps}")
    return "; ".join(parts)
