"""Table 3 of the paper: the mean outcome of each transformation in each area of interdependence space.

Section 3.4's procedure: random 2x2 matrices are drawn and kept in their area (l_l, l_hh, l_hl) until
every area holds `per_area`; for every kept matrix and each of the nine transformations the robot acts
on the transformed matrix, the partner acts max_own on the original, and the robot's outcome of that
pair in the original matrix is recorded. f is derived as the paper does: the transformation with the
greatest mean in each area (ties to the first in the paper's order).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.experiments.numerical import (
    at_most,
    convention_name,
    outcome,
    output_folder,
    positive_int,
    random_matrices,
    same_name,
    seed_value,
)
from sitrobot.experiments.stats import stat_dict
from sitrobot.files import saved, write_text
from sitrobot.situation import AREA_NAMES, TRANSFORMATION_NAMES, analyze_batch, decide_batch
from sitrobot.situation.batch import partner_actions

# The published Table 3: mean outcome and 95% half-width per area and transformation.
PUBLISHED: dict[str, dict[str, tuple[float, float]]] = {
    "l_l": {"max_own": (13.47, 0.46), "min_own": (10.36, 0.46), "max_other": (11.67, 0.43),
            "min_other": (11.86, 0.43), "max_joint": (12.90, 0.43), "min_joint": (11.16, 0.44),
            "max_diff": (11.41, 0.46), "min_diff": (12.08, 0.42), "min_risk": (13.08, 0.41)},
    "l_hh": {"max_own": (15.01, 0.39), "min_own": (8.75, 0.40), "max_other": (15.10, 0.36),
             "min_other": (10.52, 0.42), "max_joint": (16.03, 0.34), "min_joint": (9.55, 0.41),
             "max_diff": (10.41, 0.43), "min_diff": (12.48, 0.43), "min_risk": (14.82, 0.38)},
    "l_hl": {"max_own": (14.27, 0.41), "min_own": (7.712, 0.38), "max_other": (7.80, 0.37),
             "min_other": (12.94, 0.42), "max_joint": (13.40, 0.42), "min_joint": (10.52, 0.43),
             "max_diff": (9.93, 0.47), "min_diff": (12.10, 0.41), "min_risk": (14.79, 0.37)},
}
PUBLISHED_PER_AREA = 1000
AREA_TITLES = {"l_l": "low interdependence", "l_hh": "high interdependence / high correspondence",
               "l_hl": "high interdependence / low correspondence"}


def draw_per_area(rng: np.random.Generator, per_area: int, convention: str
                  ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Random matrices kept in draw order until every area of the paper's mapping holds per_area."""
    kept: dict[int, list[tuple[np.ndarray, np.ndarray]]] = {code: [] for code in range(len(AREA_NAMES))}
    counts = dict.fromkeys(kept, 0)
    block = max(4 * per_area, 4096)  # l_hh and l_hl each hold ~1/4 of random matrices
    while min(counts.values()) < per_area:
        robot, human = random_matrices(rng, block)
        areas = analyze_batch(robot, human, convention).areas
        for code in kept:
            need = per_area - counts[code]
            if need > 0:
                chosen = np.flatnonzero(areas == code)[:need]
                kept[code].append((robot[chosen], human[chosen]))
                counts[code] += len(chosen)
    return {AREA_NAMES[code]: (np.concatenate([r for r, _ in parts]), np.concatenate([h for _, h in parts]))
            for code, parts in kept.items()}


def robot_outcomes(robot: np.ndarray, human: np.ndarray, convention: str) -> dict[str, np.ndarray]:
    """The robot's outcome under each of the nine transformations against a max_own partner."""
    partner = partner_actions(robot, human, "max_own")
    return {name: outcome(robot, decide_batch(robot, human, convention, transformation=name).actions, partner)
            for name in TRANSFORMATION_NAMES}


def derive_mapping(areas: dict[str, dict[str, dict[str, float]]]) -> dict[str, str]:
    """f as the paper derives it: in each area the transformation of greatest mean (first on ties)."""
    def best(scores: dict[str, dict[str, float]]) -> str:
        return max(TRANSFORMATION_NAMES, key=lambda t: (scores[t]["mean"], -TRANSFORMATION_NAMES.index(t)))

    return {area: best(areas[area]) for area in areas}


def check_arguments(per_area: Any, seed: Any, convention: Any,
                    name: Callable[[str], str] = same_name) -> tuple[int, int, str]:
    """The arguments of `table3`, checked; UsageError naming the bad one as `name` calls it (the spec's
    key by default; the command line passes its option names)."""
    per_area = positive_int(per_area, name("per_area"), 2)
    at_most(4 * per_area, f"4 x {name('per_area')} (the matrices drawn per round)")
    return per_area, seed_value(seed, name("seed")), convention_name(convention, name("convention"))


def table3(per_area: int = 1000, seed: int = 2008, convention: str = "kelley") -> dict[str, Any]:
    """The results.json object of the experiment."""
    per_area, seed, convention = check_arguments(per_area, seed, convention)
    rng = np.random.default_rng(np.random.SeedSequence(seed))
    areas = {}
    for area, (robot, human) in draw_per_area(rng, per_area, convention).items():
        outcomes = robot_outcomes(robot, human, convention)
        areas[area] = {name: stat_dict(values) for name, values in outcomes.items()}
    return {"areas": areas, "mapping": derive_mapping(areas), "convention": convention, "seed": seed,
            "per_area": per_area}


def markdown(results: dict[str, Any]) -> str:
    """This run beside the published values; the best of each area in bold."""
    lines = [f"# Table 3: mean robot outcome per transformation and area "
             f"({results['convention']} convention, {results['per_area']} matrices per area, seed "
             f"{results['seed']})", "",
             "Each cell: this run's mean ± 95% CI half-width / the paper's (1000 per area). "
             "Best per area in bold.",
             "", "| transformation | " + " | ".join(f"{a} ({AREA_TITLES[a]})" for a in AREA_NAMES) + " |",
             "|---|" + "---|" * len(AREA_NAMES)]
    def published_best(published: dict[str, Any]) -> str:
        return max(published, key=lambda t: published[t][0])

    best_published = {a: published_best(PUBLISHED[a]) for a in AREA_NAMES}
    for name in TRANSFORMATION_NAMES:
        cells = []
        for area in AREA_NAMES:
            ours = results["areas"][area][name]
            here = f"{ours['mean']:.2f} ± {ours['ci95']:.2f}"
            if results["mapping"][area] == name:
                here = f"**{here}**"
            mean, ci = PUBLISHED[area][name]
            paper = f"{mean:.2f} ± {ci:.2f}"
            if best_published[area] == name:
                paper = f"**{paper}**"
            cells.append(f"{here} / {paper}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "Derived f: " + ", ".join(f"{a} -> {t}" for a, t in results["mapping"].items())
              + "  (paper: l_l -> max_own, l_hh -> max_joint, l_hl -> min_risk)", ""]
    return "\n".join(lines)


def text_table(results: dict[str, Any]) -> str:
    """Readable table for the terminal, the published mean beside each."""
    head = f"{'transformation':14s}" + "".join(f" {a + ' (paper)':>22s}" for a in AREA_NAMES)
    lines = [f"Table 3 ({results['convention']} convention, {results['per_area']} per area, seed "
             f"{results['seed']}); * = best in the area", head]
    for name in TRANSFORMATION_NAMES:
        row = f"{name:14s}"
        for area in AREA_NAMES:
            s = results["areas"][area][name]
            star = "*" if results["mapping"][area] == name else " "
            row += f" {s['mean']:6.2f}±{s['ci95']:.2f}{star} ({PUBLISHED[area][name][0]:5.2f})"
        lines.append(row)
    lines.append("f: " + ", ".join(f"{a} -> {t}" for a, t in results["mapping"].items()))
    return "\n".join(lines)


def plot(results: dict[str, Any], path: Path) -> None:
    """table3.png: per area, horizontal bars of this run's means with 95% CIs, the paper's as dots."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), sharex=True)
    y = np.arange(len(TRANSFORMATION_NAMES))
    for ax, area in zip(axes, AREA_NAMES, strict=True):
        stats = results["areas"][area]
        means = [stats[t]["mean"] for t in TRANSFORMATION_NAMES]
        cis = [stats[t]["ci95"] for t in TRANSFORMATION_NAMES]
        colors = ["#d62728" if results["mapping"][area] == t else "#7f9fbf" for t in TRANSFORMATION_NAMES]
        ax.barh(y, means, xerr=cis, color=colors, capsize=3, label=f"this run ({results['convention']})")
        ax.plot([PUBLISHED[area][t][0] for t in TRANSFORMATION_NAMES], y, "ko", ms=4, label="paper")
        ax.set_yticks(y, TRANSFORMATION_NAMES)
        ax.invert_yaxis()
        ax.set_title(f"{area}: {AREA_TITLES[area]}", fontsize=9)
        ax.set_xlabel("mean robot outcome")
    # zoom in on the range the means span, so the differences between transformations show
    values = [results["areas"][a][t]["mean"] for a in AREA_NAMES for t in TRANSFORMATION_NAMES]
    values += [PUBLISHED[a][t][0] for a in AREA_NAMES for t in TRANSFORMATION_NAMES]
    axes[0].set_xlim(max(0.0, min(values) - 2.0), max(values) + 1.0)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8)
    fig.suptitle("Table 3: robot's mean outcome per transformation (red = best, f); partner max_own")
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write(results: dict[str, Any], out: Path) -> list[str]:
    out = output_folder(out)
    write_text(out / "results.json", json.dumps(results, indent=2, sort_keys=False) + "\n")
    write_text(out / "table3.md", markdown(results))
    with saved(out / "table3.png") as path:
        plot(results, path)
    return ["results.json", "table3.md", "table3.png"]


DEFAULTS: dict[str, Any] = {"per_area": 1000, "seed": 2008, "convention": "kelley"}


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The job's parameters with their defaults, checked (UsageError naming a bad one)."""
    from sitrobot.specs import with_defaults

    merged = with_defaults("table3", params, DEFAULTS)
    check_arguments(merged["per_area"], merged["seed"], merged["convention"])
    return merged


def run_job(params: dict[str, Any], out: Path, options) -> dict[str, Any]:
    """Job kind `table3` (tasks/table3.toml)."""
    merged = check_job(params)  # the spec's own values, before --quick caps them
    if options.quick:
        merged["per_area"] = min(merged["per_area"], 200)
    results = table3(merged["per_area"], merged["seed"], merged["convention"])
    files = write(results, out)
    return {"files": files, "mapping": results["mapping"], "text": text_table(results)}
