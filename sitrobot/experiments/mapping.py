"""`sitrobot experiment mapping`: beyond the paper -- a finer f, and a partner-aware robot.

1. Finer f: decision trees of growing depth (sitrobot.experiments.tree_mapping) are learned on training
   matrices (the robot's outcome of each of the nine transformations against a max_own partner) and
   evaluated on held-out trials with the Figure 9 protocol, beside the paper's f and max_possible.
   Reported: net outcome per trial with its 95% CI and the share of the gap between the paper's f and
   max_possible that each closes.
2. Partner-aware robot (sitrobot.experiments.partner_model) against partners of each of the nine
   transformation types: net outcome per interaction beside the paper's f and max_possible, and the
   interactions it needs until the posterior gives the true type >= 0.9.
Training, test and partner runs draw from separate children of SeedSequence(seed).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any, cast

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.experiments.numerical import (
    at_most,
    convention_name,
    output_folder,
    positive_int,
    random_matrices,
    same_name,
    seed_value,
)
from sitrobot.experiments.partner_model import interact
from sitrobot.experiments.space import strategy_outcomes, trial_matrices
from sitrobot.experiments.stats import mean_ci95, paired_p
from sitrobot.experiments.table3 import robot_outcomes
from sitrobot.experiments.tree_mapping import feature_matrix, fit_tree
from sitrobot.files import saved, write_text
from sitrobot.situation import TRANSFORMATION_NAMES, analyze_batch, decide_batch
from sitrobot.situation.batch import partner_actions

DEFAULTS: dict[str, Any] = {"train": 200_000, "trials": 100, "matrices": 1000, "depths": [1, 2, 3, 4, 6, 8],
                            "min_leaf": 200, "partner_trials": 200, "interactions": 50, "show_depth": None,
                            "seed": 2008, "convention": "kelley"}


def _ci(values: np.ndarray) -> dict[str, float]:
    mean, ci, _ = mean_ci95(values)
    return {"mean": mean, "ci95": ci}


def finer_f(train: int, trials: int, matrices: int, depths: list[int], min_leaf: int, show_depth: int,
            seeds: list[np.random.SeedSequence], convention: str) -> tuple[dict[str, Any], str]:
    """Learn trees on training matrices; evaluate them on held-out trials (Figure 9 protocol)."""
    robot, human = random_matrices(np.random.default_rng(seeds[0]), train)
    x = feature_matrix(analyze_batch(robot, human, convention).location)
    outcomes = robot_outcomes(robot, human, convention)
    y = np.stack([outcomes[t] for t in TRANSFORMATION_NAMES], axis=1)
    test_seed = int(seeds[1].generate_state(1)[0])
    r_test, h_test = trial_matrices(test_seed, trials, matrices)
    base = strategy_outcomes(r_test, h_test, convention)
    partner = partner_actions(r_test, h_test)

    def per_trial(values: np.ndarray) -> np.ndarray:
        return values.reshape(trials, matrices).sum(axis=1)

    paper, best = per_trial(base["situation"]), per_trial(base["max_possible"])
    gap = best.mean() - paper.mean()
    sizes = []
    k = np.arange(len(r_test))
    deepest = fit_tree(x, y, max(depths), min_leaf)  # greedy: shallower trees are its truncations
    for depth in depths:
        tree = deepest.truncated(depth)
        # a TreeMapping answers the calls decide_batch makes of a Mapping (area_code, transformations)
        actions = decide_batch(r_test, h_test, convention, mapping=cast(Any, tree)).actions
        net = per_trial(r_test[k, actions, partner])
        sizes.append({"depth": depth, "leaves": len(tree.leaves), **_ci(net),
                      # None when the paper's f already reaches max_possible (no gap to close)
                      "gap_closed": float((net.mean() - paper.mean()) / gap) if gap > 0 else None,
                      "p_vs_paper_f": paired_p(net, paper),
                      "transformations_used": sorted(set(tree.leaves))})
    shown_tree = deepest.truncated(show_depth)  # greedy growth: the same tree as fitting that depth
    shown = shown_tree.describe()
    result = {"paper_f": _ci(paper), "max_possible": _ci(best), "sizes": sizes,
              "learned_f": {"depth": show_depth, **shown_tree.to_dict()},
              "train_matrices": train, "trials": trials, "matrices": matrices, "min_leaf": min_leaf}
    return result, shown


def partner_aware(partner_trials: int, interactions: int, seed: np.random.SeedSequence,
                  convention: str) -> dict[str, Any]:
    """The aware robot against each partner type, partner_trials pairs per type."""
    types = np.repeat(np.arange(len(TRANSFORMATION_NAMES)), partner_trials)
    rng = np.random.default_rng(seed)
    robots, humans = zip(*(random_matrices(rng, len(types)) for _ in range(interactions)), strict=True)
    run = interact(list(robots), list(humans), types, convention)
    report = {}
    for t, name in enumerate(TRANSFORMATION_NAMES):
        mine = types == t
        net = {key: run[key][:, mine].mean(axis=0) for key in ("aware", "situation", "max_possible")}
        confident = run["posterior_true"][:, mine] >= 0.9
        first = np.where(confident.any(axis=0), confident.argmax(axis=0) + 1, interactions + 1)
        identified = first <= interactions
        report[name] = {
            **{key: _ci(value) for key, value in net.items()},
            "p_aware_vs_situation": paired_p(net["aware"], net["situation"]),
            "interactions_to_identify": {
                "median": float(np.median(first[identified])) if identified.any() else None,
                "p90": float(np.percentile(first[identified], 90)) if identified.any() else None,
                "share_identified": float(identified.mean())},
            "learning_curve_aware": run["aware"][:, mine].mean(axis=1).tolist(),
            "learning_curve_max_possible": run["max_possible"][:, mine].mean(axis=1).tolist(),
        }
    return {"types": report, "partner_trials_per_type": partner_trials, "interactions": interactions}


def check_arguments(train: Any = 200_000, trials: Any = 100, matrices: Any = 1000, depths: Any = None,
                    min_leaf: Any = 200, partner_trials: Any = 200, interactions: Any = 50,
                    show_depth: Any = None, seed: Any = 2008, convention: Any = "kelley",
                    name: Callable[[str], str] = same_name) -> dict[str, Any]:
    """The arguments of `mapping_experiment`, checked and completed (show_depth); UsageError naming the
    bad one as `name` calls it (the spec's key by default; the command line passes its option names)."""
    depths = DEFAULTS["depths"] if depths is None else depths
    if (not isinstance(depths, list | tuple) or not depths
            or not all(isinstance(d, int) and not isinstance(d, bool) and 0 <= d <= 12 for d in depths)):
        raise UsageError(f"{name('depths')} must be a non-empty list of integers 0..12, got {depths!r}")
    depths = list(depths)
    if show_depth is None:  # the depth printed in readable form: 3, or the deepest evaluated if less
        show_depth = min(3, max(depths))
    if isinstance(show_depth, bool) or not isinstance(show_depth, int) or not 0 <= show_depth <= max(depths):
        raise UsageError(f"{name('show_depth')} must be an integer 0..{max(depths)} (the deepest of "
                         f"{name('depths')}), got {show_depth!r}")
    checked = {"train": positive_int(train, name("train"), 100),
               "trials": positive_int(trials, name("trials"), 2),
               "matrices": positive_int(matrices, name("matrices")),
               "min_leaf": positive_int(min_leaf, name("min_leaf")),
               "partner_trials": positive_int(partner_trials, name("partner_trials"), 2),
               "interactions": positive_int(interactions, name("interactions"))}
    at_most(checked["train"], name("train"))
    at_most(checked["trials"] * checked["matrices"], f"{name('trials')} x {name('matrices')}")
    at_most(len(TRANSFORMATION_NAMES) * checked["partner_trials"] * checked["interactions"],
            f"9 partner types x {name('partner_trials')} x {name('interactions')}")
    return {**checked, "depths": depths, "show_depth": show_depth, "seed": seed_value(seed, name("seed")),
            "convention": convention_name(convention, name("convention"))}


def mapping_experiment(train: int = 200_000, trials: int = 100, matrices: int = 1000,
                       depths: list[int] | None = None, min_leaf: int = 200, partner_trials: int = 200,
                       interactions: int = 50, show_depth: int | None = None, seed: int = 2008,
                       convention: str = "kelley") -> tuple[dict[str, Any], str]:
    """(results.json object, readable learned f)."""
    a = check_arguments(train, trials, matrices, depths, min_leaf, partner_trials, interactions, show_depth,
                        seed, convention)
    train, trials, matrices, depths = a["train"], a["trials"], a["matrices"], a["depths"]
    min_leaf, partner_trials, interactions = a["min_leaf"], a["partner_trials"], a["interactions"]
    show_depth, seed, convention = a["show_depth"], a["seed"], a["convention"]
    seeds = np.random.SeedSequence(seed).spawn(3)
    finer, shown = finer_f(train, trials, matrices, depths, min_leaf, show_depth, seeds[:2], convention)
    results = {"finer_f": finer, "partner_aware": partner_aware(partner_trials, interactions, seeds[2],
                                                                convention),
               "convention": convention, "seed": seed}
    return results, shown


def text_report(results: dict[str, Any], shown: str) -> str:
    f = results["finer_f"]
    lines = [f"Finer f ({results['convention']}): net outcome per held-out trial of {f['matrices']} matrices "
             f"({f['trials']} trials), trees learned on {f['train_matrices']:,} matrices",
             f"  paper's f (3 areas)  {f['paper_f']['mean']:9.1f} ± {f['paper_f']['ci95']:.1f}",
             f"  max_possible         {f['max_possible']['mean']:9.1f} ± {f['max_possible']['ci95']:.1f}"]
    for s in f["sizes"]:
        closed = "-" if s["gap_closed"] is None else f"{100 * s['gap_closed']:.1f}%"
        lines.append(f"  tree depth {s['depth']:2d} ({s['leaves']:3d} leaves) "
                     f"{s['mean']:9.1f} ± {s['ci95']:.1f}"
                     f"   gap closed {closed:>6s}   p vs paper's f {s['p_vs_paper_f']:.1e}")
    if shown:
        lines += [f"learned f at depth {f['learned_f']['depth']}:", *("  " + r for r in shown.splitlines())]
    p = results["partner_aware"]
    lines.append(f"Partner-aware robot: mean outcome per interaction over {p['interactions']} interactions, "
                 f"{p['partner_trials_per_type']} pairs per partner type")
    lines.append(f"  {'partner type':12s} {'aware':>7s} {'paper f':>8s} {'max poss':>9s}  identified "
                 "(median / p90 interactions, share)")
    for name, r in p["types"].items():
        ident = r["interactions_to_identify"]
        med = "-" if ident["median"] is None else f"{ident['median']:.0f} / {ident['p90']:.0f}"
        lines.append(f"  {name:12s} {r['aware']['mean']:7.2f} {r['situation']['mean']:8.2f} "
                     f"{r['max_possible']['mean']:9.2f}  {med:>9s}  {100 * ident['share_identified']:.0f}%")
    return "\n".join(lines)


def plot(results: dict[str, Any], path: Path) -> None:
    """mapping.png: gap closed vs leaves; learning curves of the aware robot per partner type."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.2))
    sizes = results["finer_f"]["sizes"]
    left.plot([s["leaves"] for s in sizes], [np.nan if s["gap_closed"] is None else 100 * s["gap_closed"]
                                             for s in sizes], "o-")
    left.set_xscale("log", base=2)
    left.set_xlabel("leaves of the learned f (areas of interdependence space)")
    left.set_ylabel("% of the gap paper's f -> max_possible closed")
    left.set_title("A finer f (held-out, Figure 9 protocol)")
    for name, r in results["partner_aware"]["types"].items():
        curve = np.array(r["learning_curve_aware"]) / np.array(r["learning_curve_max_possible"])
        right.plot(np.arange(1, len(curve) + 1), curve, label=name)
    right.set_xlabel("interaction")
    right.set_ylabel("aware robot's outcome / max_possible")
    right.set_title("Partner-aware robot, per partner type")
    right.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write(results: dict[str, Any], shown: str, out: Path) -> list[str]:
    out = output_folder(out)
    write_text(out / "results.json", json.dumps(results, indent=1) + "\n")
    write_text(out / "mapping.txt", text_report(results, shown) + "\n")
    with saved(out / "mapping.png") as path:
        plot(results, path)
    return ["results.json", "mapping.txt", "mapping.png"]


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The job's parameters with their defaults, checked (UsageError naming a bad one)."""
    from sitrobot.specs import with_defaults

    merged = with_defaults("mapping", params, DEFAULTS)
    check_arguments(**merged)
    return merged


def run_job(params: dict[str, Any], out: Path, options) -> dict[str, Any]:
    """Job kind `mapping` (tasks/mapping.toml)."""
    merged = check_job(params)  # the spec's own values, before --quick caps them
    if options.quick:
        merged.update(train=min(merged["train"], 20_000), trials=min(merged["trials"], 20),
                      partner_trials=min(merged["partner_trials"], 30))
    results, shown = mapping_experiment(**merged)
    return {"files": write(results, shown, out), "text": text_report(results, shown)}
