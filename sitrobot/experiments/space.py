"""Figure 9 of the paper: situation analysis over the whole interdependence space (section 4.2).

Each trial presents `matrices` random 2x2 matrices to the robot and a max_own partner. Robot strategies:
`situation` (the Figure 5 process with the paper's f), the controls max_own, min_diff, max_joint and
min_risk, and `max_possible`, the best response to the partner's actual action (the paper's "complete
a priori knowledge"). A trial's net outcome is the sum of the robot's outcomes over its matrices.
Trial k draws from SeedSequence(seed).spawn(trials)[k].
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.experiments.numerical import (
    at_most,
    best_response,
    convention_name,
    outcome,
    output_folder,
    positive_int,
    random_matrices,
    same_name,
    seed_value,
)
from sitrobot.experiments.stats import mean_ci95, paired_p
from sitrobot.files import saved, write_text
from sitrobot.situation import DEFAULT_MAPPING, Mapping, decide_batch
from sitrobot.situation.batch import partner_actions

CONTROLS: tuple[str, ...] = ("max_own", "min_diff", "max_joint", "min_risk")
STRATEGIES: tuple[str, ...] = ("max_possible", "situation", *CONTROLS)  # Figure 9's bar order


def trial_matrices(seed: int, trials: int, matrices: int) -> tuple[np.ndarray, np.ndarray]:
    """All trials' matrices stacked: (trials * matrices, 2, 2) each, trial k from its own child seed."""
    parts = [random_matrices(np.random.default_rng(child), matrices)
             for child in np.random.SeedSequence(seed).spawn(trials)]
    return np.concatenate([r for r, _ in parts]), np.concatenate([h for _, h in parts])


def strategy_outcomes(robot: np.ndarray, human: np.ndarray, convention: str,
                      mapping: Mapping = DEFAULT_MAPPING) -> dict[str, np.ndarray]:
    """The robot's outcome of every matrix under each strategy, against a max_own partner."""
    partner = partner_actions(robot, human, "max_own")
    results = {"max_possible": best_response(robot, partner),
               "situation": outcome(robot, decide_batch(robot, human, convention, mapping).actions, partner)}
    for name in CONTROLS:
        results[name] = outcome(robot, decide_batch(robot, human, convention, transformation=name).actions,
                                partner)
    return results


def summarise(per_trial: dict[str, np.ndarray], reference: str = "situation") -> dict[str, dict[str, float]]:
    """Mean and 95% CI of each strategy's per-trial net outcome, and paired p against `reference`."""
    summary = {}
    for name, values in per_trial.items():
        mean, ci, n = mean_ci95(values)
        entry: dict[str, float] = {"mean": mean, "ci95": ci, "n": n}
        if name != reference:
            entry[f"p_vs_{reference}"] = paired_p(values, per_trial[reference])
        summary[name] = entry
    return summary


def check_arguments(trials: Any, matrices: Any, seed: Any, convention: Any,
                    name: Callable[[str], str] = same_name) -> tuple[int, int, int, str]:
    """The arguments of `space`, checked; UsageError naming the bad one as `name` calls it (the spec's
    key by default; the command line passes its option names)."""
    trials = positive_int(trials, name("trials"), 2)
    matrices = positive_int(matrices, name("matrices"))
    at_most(trials * matrices, f"{name('trials')} x {name('matrices')}")
    return trials, matrices, seed_value(seed, name("seed")), convention_name(convention, name("convention"))


def space(trials: int = 100, matrices: int = 1000, seed: int = 2008, convention: str = "kelley"
          ) -> dict[str, Any]:
    """The results.json object of the experiment."""
    trials, matrices, seed, convention = check_arguments(trials, matrices, seed, convention)
    robot, human = trial_matrices(seed, trials, matrices)
    outcomes = strategy_outcomes(robot, human, convention)
    per_trial = {name: values.reshape(trials, matrices).sum(axis=1) for name, values in outcomes.items()}
    summary = summarise(per_trial)
    beats = all(summary["situation"]["mean"] > summary[c]["mean"] and summary[c]["p_vs_situation"] < 0.01
                for c in CONTROLS)
    below = bool(np.all(per_trial["max_possible"] >= per_trial["situation"]))
    return {"strategies": summary, "per_trial": {k: v.tolist() for k, v in per_trial.items()},
            "claims": {"situation_beats_every_control_p_below_0.01": bool(beats),
                       "max_possible_at_least_situation_in_every_trial": below},
            "trials": trials, "matrices": matrices, "convention": convention, "seed": seed}


def text_table(results: dict[str, Any]) -> str:
    lines = [f"Figure 9 ({results['convention']} convention): net robot outcome per trial of "
             f"{results['matrices']} matrices, {results['trials']} trials, partner max_own",
             f"{'strategy':13s} {'mean':>10s} {'95% CI':>9s} {'p vs situation':>15s}"]
    for name in STRATEGIES:
        s = results["strategies"][name]
        p = s.get("p_vs_situation")
        lines.append(f"{name:13s} {s['mean']:10.1f} {s['ci95']:9.1f} {'' if p is None else f'{p:15.2e}'}")
    lines.append("claims: " + ", ".join(f"{k}={v}" for k, v in results["claims"].items()))
    return "\n".join(lines)


def plot(results: dict[str, Any], path: Path) -> None:
    """figure9.png like the paper's: bars with 95% error bars, max_possible leftmost."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = results["strategies"]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    colors = ["#999999", "#d62728"] + ["#7f9fbf"] * len(CONTROLS)
    ax.bar(STRATEGIES, [s[n]["mean"] for n in STRATEGIES], yerr=[s[n]["ci95"] for n in STRATEGIES],
           color=colors, capsize=4)
    low = min(s[n]["mean"] for n in STRATEGIES)
    ax.set_ylim(low * 0.9, max(s[n]["mean"] for n in STRATEGIES) * 1.03)
    ax.set_ylabel(f"net outcome per trial ({results['matrices']} matrices)")
    ax.set_title(f"Figure 9: {results['trials']} trials, partner max_own ({results['convention']})")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write(results: dict[str, Any], out: Path) -> list[str]:
    out = output_folder(out)
    write_text(out / "results.json", json.dumps(results, indent=1) + "\n")
    with saved(out / "figure9.png") as path:
        plot(results, path)
    return ["results.json", "figure9.png"]


DEFAULTS: dict[str, Any] = {"trials": 100, "matrices": 1000, "seed": 2008, "convention": "kelley"}


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The job's parameters with their defaults, checked (UsageError naming a bad one)."""
    from sitrobot.specs import with_defaults

    merged = with_defaults("interdependence_space", params, DEFAULTS)
    check_arguments(merged["trials"], merged["matrices"], merged["seed"], merged["convention"])
    return merged


def run_job(params: dict[str, Any], out: Path, options) -> dict[str, Any]:
    """Job kind `interdependence_space` (tasks/interdependence_space.toml)."""
    merged = check_job(params)  # the spec's own values, before --quick caps them
    if options.quick:
        merged["trials"], merged["matrices"] = min(merged["trials"], 20), min(merged["matrices"], 200)
    results = space(merged["trials"], merged["matrices"], merged["seed"], merged["convention"])
    return {"files": write(results, out), "claims": results["claims"], "text": text_table(results)}
