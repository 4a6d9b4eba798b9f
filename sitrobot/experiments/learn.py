"""`experiment learn`: the robot learns its outcome matrices from physical trials (beyond the paper).

The paper hands the robot the Figure 1 matrices; here it starts from a delivery posterior that knows
what the actions and objects are but not which action pairs deliver (sitrobot.situation.learned), and
learns that from physical trials. Two kinds of trials, all run by the runner (seeded, parallel,
streamed into results.jsonl, resumable):

Learning trials (`learn-{condition}`, k = 0..K-1). Both robots are scripted, so that every action pair is
explored: trials 4b..4b+3 take the four pairs (robot, operator) in {cleanup, rescue}^2 once each, in an
order drawn from SeedSequence(seed, (design tag, condition, b)) (permuted blocks: each pair ~K/4 times,
all four from the first block on; trial k's pair depends on (seed, condition, k) only). The counts and
placements come from the trial's runner seed. What the robot learns from trial k is what the physics did:
the object each robot went for and whether it arrived (experience.deliveries).

Evaluation trials (`eval-{condition}-{action}`, m = 0..M-1), on Figure 8's scenes (eval_seed 2008 as in
`experiment cleanup`): each scene twice, the robot scripted to clean up and to rescue, the operator
max_own as in Figure 8. A run's physics depends only on its seed and the two actions, so these 2M runs
score every robot on those scenes: a robot that takes action a on scene m gets run (m, a). The robot
that learned from k trials takes the action a `--situation learned` trial would take there.

The posterior after k trials is the prior updated with trials 1..k in index order, computed from the
records after the trials ran: no trial depends on another, so --jobs never changes a figure. Every prior
learns from the same trials; the robot's own is DEFAULT_PRIOR (Jeffreys', sitrobot.situation.learned says
why), first in DEFAULT_PRIORS and named in the summary's `robot_prior`.
learn_curves computes the curves; learn_plot draws them.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.experiments.runner import plan, run_trials
from sitrobot.situation.learned import DEFAULT_PRIOR, PRIORS
from sitrobot.tasks.cleanup_rescue.domain import ACTIONS, CONDITIONS
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

DEFAULT_TRIALS = 40  # learning trials per condition
DEFAULT_EVAL_TRIALS = 30  # evaluation scenes per condition (Figure 8's 30)
DEFAULT_SEED = 2026  # of the learning trials
DEFAULT_EVAL_SEED = 2008  # Figure 8's scenes
DEFAULT_AREA_SAMPLES = 2000
AGREEMENT_TARGET = 0.95
VICTIMS_TARGET_PER_30 = 1.0
PAIRS = [(r, o) for r in ACTIONS for o in ACTIONS]
# every named prior, the robot's first (its curves are the ones learn.png plots in full)
DEFAULT_PRIORS: tuple[str, ...] = (DEFAULT_PRIOR, *(p for p in PRIORS if p != DEFAULT_PRIOR))
_DESIGN_STREAM = 1_000_001  # spawn-key tag of the exploration design's seeds


def exploration_pairs(seed: int, condition: str, n: int) -> list[tuple[str, str]]:
    """(robot action, operator action) of learning trials 0..n-1: permuted blocks of the four pairs."""
    c = CONDITIONS.index(condition)
    pairs: list[tuple[str, str]] = []
    for block in range(math.ceil(n / len(PAIRS))):
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(_DESIGN_STREAM, c, block)))
        pairs += [PAIRS[i] for i in rng.permutation(len(PAIRS))]
    return pairs[:n]


def experiment_trials(trials: int, eval_trials: int, seed: int, eval_seed: int, **config: Any):
    """The runner's trials (learning first, then evaluation) and the manifest's conditions."""
    for key in ("condition", "strategy", "operator", "situation", "posterior"):
        if key in config:
            raise UsageError(f"{key} is fixed by the learning experiment's design")
    base = {c: TrialConfig(condition=c, **config) for c in CONDITIONS}
    learning = []
    for c in CONDITIONS:
        pairs = exploration_pairs(seed, c, trials)
        for trial in plan({f"learn-{c}": base[c]}, trials, seed):
            robot, operator = pairs[trial.index]
            learning.append(replace(trial, config=replace(base[c], strategy=robot, operator=operator)))
    evaluation = {f"eval-{c}-{a}": replace(base[c], strategy=a, operator="max_own")
                  for c in CONDITIONS for a in ACTIONS}
    conditions = {f"learn-{c}": {**base[c].to_dict(), "strategy": "scripted", "operator": "scripted"}
                  for c in CONDITIONS}
    conditions.update({name: cfg.to_dict() for name, cfg in evaluation.items()})
    return learning + plan(evaluation, eval_trials, eval_seed), conditions


def run_experiment(
    out: Path,
    *,
    trials: int = DEFAULT_TRIALS,
    eval_trials: int = DEFAULT_EVAL_TRIALS,
    seed: int = DEFAULT_SEED,
    eval_seed: int = DEFAULT_EVAL_SEED,
    priors: tuple[str, ...] = DEFAULT_PRIORS,
    samples: int = 1000,
    area_samples: int = DEFAULT_AREA_SAMPLES,
    jobs: int = 1,
    scheduler: str | None = None,
    progress: bool | None = None,
    **config: Any,
) -> dict[str, Any]:
    """Run (or resume) the trials into `out`; write summary.json, learn.png and posterior-{prior}.json."""
    from sitrobot.experiments.learn_curves import learn_curves
    from sitrobot.experiments.learn_plot import plot_learning
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    unknown = [p for p in priors if p not in PRIORS]
    if not priors or unknown:
        raise UsageError(f"unknown prior(s) {', '.join(unknown) or '(none given)'}; "
                         f"known: {', '.join(PRIORS)}")
    for what, n in (("samples", samples), ("area samples", area_samples)):
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 100_000:
            raise UsageError(f"{what} must be a whole number within 1..100000, got {n!r}")
    all_trials, conditions = experiment_trials(trials, eval_trials, seed, eval_seed, **config)
    # trial counts are left out: a run extended to more trials resumes (trial k depends on k alone)
    manifest = {"experiment": "learn", "seed": seed, "eval_seed": eval_seed, "conditions": conditions,
                "design": "learning: scripted robots, permuted blocks of the 4 action pairs; "
                          "evaluation: each scene with both robot actions, operator max_own"}
    records = run_trials(run_trial, all_trials, out, manifest=manifest, jobs=jobs, scheduler=scheduler,
                         progress=progress, description="learning trials")
    curves = learn_curves(records, priors, trials=trials, seed=seed, area_samples=area_samples,
                          samples=samples)
    files = {"results": out / "results.jsonl", "summary": out / "summary.json", "figure": out / "learn.png"}
    for name in priors:
        path = out / f"posterior-{name}.json"
        combined(curves[name]).save(path)
        files[f"posterior_{name}"] = path
    summary = summarise(curves, trials=trials, eval_trials=eval_trials, seed=seed, eval_seed=eval_seed,
                        samples=samples, area_samples=area_samples)
    summary["failed_trials"] = sum(1 for r in records if r.get("status") != "ok")
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    plot_learning(summary, files["figure"])
    summary["files"] = {k: str(v) for k, v in files.items()}
    return summary


def combined(by_condition: dict[str, Any]):
    """One posterior holding each condition's learned cells (each curve learned only its own)."""
    from sitrobot.situation import DeliveryPosterior

    first = next(iter(by_condition.values()))["posterior"]
    model = DeliveryPosterior(first.prior)
    for c, condition in enumerate(CONDITIONS):
        part = by_condition[condition]["posterior"]
        model.a[c], model.b[c], model.trials[c] = part.a[c], part.b[c], part.trials[c]
    return model


def summarise(curves: dict[str, Any], *, trials: int, eval_trials: int, **settings: Any) -> dict[str, Any]:
    """summary.json: per prior and condition the curve, the given robots' figures and the targets;
    `robot_prior` names the prior the robot uses (DEFAULT_PRIOR), `robot_prior_met` whether its area
    agreement reaches AGREEMENT_TARGET in every condition (None when that prior was not run)."""
    out: dict[str, Any] = {"trials_per_condition": trials, "eval_trials_per_condition": eval_trials,
                           **settings, "robot_prior": DEFAULT_PRIOR, "robot_prior_met": None, "priors": {}}
    for name, by_condition in curves.items():
        out["priors"][name] = {}
        for condition, result in by_condition.items():
            curve, given = result["curve"], result["given"]
            final = curve[-1]
            scenes = result["evaluation_scenes"]
            per_30 = 30.0 / scenes if scenes else math.nan
            gaps = {rule: (final["robots"][f"learned_{rule}"]["victims_rescued"]
                           - given[baseline]["victims_rescued"]) * per_30
                    for rule, baseline in (("most_probable_area", "figure1_process"),
                                           ("expected_outcome", "figure1_expected_outcome"))}
            out["priors"][name][condition] = {
                "final": {"k": final["k"], "area_agreement": final["area_agreement"],
                          "p_figure1_area": final["p_figure1_area"],
                          "disagreeing_cells": final["disagreeing_cells"], "ci_width": final["ci_width"],
                          "robots": final["robots"]},
                "given": given,
                "evaluation_scenes": scenes,
                "learning_trials_used": result["learning_trials_used"],
                "k_reaching_agreement_target": _first_lasting(curve, AGREEMENT_TARGET),
                "targets": {"area_agreement_met": final["area_agreement"] >= AGREEMENT_TARGET,
                            # learned minus given (same rule), victims per 30 trials: the target is >= -1
                            "victims_gap_per_30": gaps,
                            "victims_met": {r: g >= -VICTIMS_TARGET_PER_30 for r, g in gaps.items()}},
                "curve": curve,
            }
    if DEFAULT_PRIOR in out["priors"]:
        out["robot_prior_met"] = all(row["targets"]["area_agreement_met"]
                                     for row in out["priors"][DEFAULT_PRIOR].values())
    return out


def _first_lasting(curve: list[dict[str, Any]], target: float) -> int | None:
    """The first k from which the area agreement stays >= target up to K (None if it never does)."""
    k = None
    for point in curve:
        if point["area_agreement"] >= target:
            k = point["k"] if k is None else k
        else:
            k = None
    return k


def format_summary(summary: dict[str, Any]) -> str:
    """A table for people: per prior and condition, the final agreement and the robots' victims; the
    robot's prior marked with *."""
    robot_prior = summary.get("robot_prior")
    lines = [f"{summary['trials_per_condition']} learning trials and {summary['eval_trials_per_condition']} "
             "evaluation scenes per condition",
             f"{'prior':<10}{'condition':<13}{'agree':>7}{'P(F1)':>7}{'k>=95%':>8}{'width aR':>9}"
             f"{'victims: learned mpa / eo':>27}{'given proc / eo':>17}"]
    for name, by_condition in summary["priors"].items():
        for condition, row in by_condition.items():
            final, given = row["final"], row["given"]
            robots = final["robots"]
            width = final["ci_width"]["alpha_robot"]
            label = f"{name}*" if name == robot_prior else name
            lines.append(
                f"{label:<10}{condition:<13}{final['area_agreement']:>7.3f}{final['p_figure1_area']:>7.3f}"
                f"{str(row['k_reaching_agreement_target']):>8}{'-' if width is None else f'{width:.3f}':>9}"
                f"{robots['learned_most_probable_area']['victims_rescued']:>20} / "
                f"{robots['learned_expected_outcome']['victims_rescued']:<4}"
                f"{given['figure1_process']['victims_rescued']:>12} / "
                f"{given['figure1_expected_outcome']['victims_rescued']:<4}")
    met = summary.get("robot_prior_met")
    if robot_prior is not None:
        verdict = ("not run (not in --priors)" if met is None
                   else f"area agreement >= {AGREEMENT_TARGET} in every condition" if met
                   else f"area agreement below {AGREEMENT_TARGET} in a condition")
        lines.append(f"* the robot's prior ({robot_prior}): {verdict}")
    for path in summary.get("files", {}).values():
        lines.append(f"wrote {path}")
    return "\n".join(lines)


JOB_PARAMS = {"trials", "eval_trials", "seed", "eval_seed", "priors", "samples", "area_samples", "victims",
              "hazards", "perception", "time_limit_s", "scheduler"}


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The spec job's parameters, checked (UsageError naming a bad one): the run_experiment keywords."""
    from sitrobot.experiments.runner import check_scheduler
    from sitrobot.experiments.trials import check_seed
    from sitrobot.specs import check_params

    check_params("learn", params, JOB_PARAMS)
    config = dict(params)
    checked: dict[str, Any] = {}
    for key, default in (("trials", DEFAULT_TRIALS), ("eval_trials", DEFAULT_EVAL_TRIALS)):
        value = config.pop(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise UsageError(f"job 'learn': {key} must be a whole number >= 0, got {value!r}")
        checked[key] = value
    for key, default in (("seed", DEFAULT_SEED), ("eval_seed", DEFAULT_EVAL_SEED)):
        checked[key] = check_seed(config.pop(key, default), f"job 'learn': {key}")
    priors = config.pop("priors", list(DEFAULT_PRIORS))
    if not isinstance(priors, list) or not all(isinstance(p, str) for p in priors):
        raise UsageError(f"job 'learn': priors must be a list of names, got {priors!r}")
    unknown = [p for p in priors if p not in PRIORS]
    if not priors or unknown:
        raise UsageError(f"job 'learn': unknown prior(s) {', '.join(unknown) or '(none given)'}; "
                         f"known: {', '.join(PRIORS)}")
    checked["priors"] = tuple(priors)
    for key in ("samples", "area_samples"):
        n = config.get(key)
        if n is not None and (isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 100_000):
            raise UsageError(f"job 'learn': {key} must be a whole number within 1..100000, got {n!r}")
    check_scheduler(config.get("scheduler"), "job 'learn': scheduler")
    for key in ("victims", "hazards"):
        if isinstance(config.get(key), list):
            config[key] = tuple(config[key])
    trial_config = {k: v for k, v in config.items() if k not in ("samples", "area_samples", "scheduler")}
    experiment_trials(1, 1, checked["seed"], checked["eval_seed"], **trial_config)  # as TrialConfig checks
    return {**checked, **config}


def run_job(params: dict[str, Any], out: Path, options: Any) -> dict[str, Any]:
    """The spec job kind "learn" (tasks/learn.toml)."""
    keywords = check_job(params)
    if options.quick:
        keywords["trials"] = min(keywords["trials"], 4)
        keywords["eval_trials"] = min(keywords["eval_trials"], 1)
    summary = run_experiment(out, jobs=options.jobs, progress=options.progress, **keywords)
    return {**summary, "text": format_summary(summary)}
