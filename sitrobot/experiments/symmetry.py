"""`sitrobot experiment symmetry`: beyond the paper -- what symmetry (delta, eq. 4) should change.

The paper's section 6: "We did not, for example, explore the effect of a situation's symmetry on the
behavior of the robot." This experiment

1. draws random matrices stratified by area and delta bin (sitrobot.experiments.symmetry_sample),
2. tabulates the robot's mean outcome of each of its nine transformations against partners of each of
   the nine types, per (area, delta bin) (sitrobot.experiments.symmetry_table),
3. fits f_delta (area and delta bin -> the table's best, a `DeltaMapping`) and tests it against the
   paper's f on held-out matrices, Figure 9's protocol (sitrobot.experiments.symmetry_test).

The table draws from child 0 of SeedSequence(seed), the held-out trials from child 1.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.experiments.numerical import (
    MAX_MATRICES,
    at_most,
    convention_name,
    output_folder,
    positive_int,
    same_name,
    seed_value,
)
from sitrobot.experiments.symmetry_sample import cell_label, draw_stratified
from sitrobot.experiments.symmetry_table import PARTNER_TYPES, fit_mappings, table
from sitrobot.experiments.symmetry_test import (
    COMPARISONS,
    comparison_name,
    held_out_gains,
    held_out_matrices,
    held_out_test,
)
from sitrobot.files import write_text
from sitrobot.situation import DEFAULT_MAPPING, TRANSFORMATION_NAMES, DeltaMapping
from sitrobot.situation.delta_mapping import MAX_BINS, equal_bins

DEFAULTS: dict[str, Any] = {"per_cell": 5000, "bins": 8, "trials": 100, "matrices": 1000, "seed": 2008,
                            "convention": "kelley"}
# the stratified sample, with 9 outcomes and 9 actions per matrix (~180 bytes each) while a partner
# type is tabulated, and its paired differences: this many matrices keep the table near 1 GB
MAX_TABLE_MATRICES = 3_000_000


def check_arguments(per_cell: Any = 5000, bins: Any = 8, trials: Any = 100, matrices: Any = 1000,
                    seed: Any = 2008, convention: Any = "kelley",
                    name: Callable[[str], str] = same_name) -> dict[str, Any]:
    """The arguments of `symmetry`, checked; UsageError naming the bad one as `name` calls it (the spec's
    key by default; the command line passes its option names)."""
    checked = {"per_cell": positive_int(per_cell, name("per_cell"), 2),
               "bins": positive_int(bins, name("bins")),
               "trials": positive_int(trials, name("trials"), 2),
               "matrices": positive_int(matrices, name("matrices"))}
    if checked["bins"] > MAX_BINS:
        raise UsageError(f"{name('bins')} must be an integer 1..{MAX_BINS}, got {bins!r}")
    at_most(3 * checked["bins"] * checked["per_cell"], f"3 areas x {name('bins')} x {name('per_cell')}",
            MAX_TABLE_MATRICES)
    at_most(checked["trials"] * checked["matrices"], f"{name('trials')} x {name('matrices')}")
    return {**checked, "seed": seed_value(seed, name("seed")),
            "convention": convention_name(convention, name("convention"))}


def _gain(values: np.ndarray) -> dict[str, Any]:
    """{mean, ci95, p[, n]} of a gain row; None for a value that could not be measured (NaN)."""
    keys = ("mean", "ci95", "p", "n")[:len(values)]
    return {k: (None if np.isnan(v) else int(v) if k == "n" else float(v))
            for k, v in zip(keys, values, strict=True)}


def _cells_report(cells: DeltaMapping, strata_natural: np.ndarray, drawn: int, tab: dict[str, Any],
                  held_out: np.ndarray) -> list[dict[str, Any]]:
    """One entry per (area, delta bin): its range, counts and, per partner type, every transformation."""
    out = []
    for c, fine in enumerate(cells.area_names):
        area, k = cells.split(fine)
        lo, hi = cells.bin_range(k)
        partners = {}
        for p, partner in enumerate(PARTNER_TYPES):
            partners[partner] = {
                "transformations": {t: {"mean": float(tab["means"][p, i, c]),
                                        "ci95": float(tab["ci95"][p, i, c])}
                                    for i, t in enumerate(TRANSFORMATION_NAMES)},
                "best": TRANSFORMATION_NAMES[int(tab["best"][p, c])],
                "area_best": TRANSFORMATION_NAMES[int(tab["area_best"][p, c])],
                "gain": _gain(tab["gain"][p, c]), "held_out_gain": _gain(held_out[p, c])}
        out.append({"cell": fine, "area": area, "bin": k, "delta": [lo, hi], "label": cell_label(cells, c),
                    "drawn_here": int(strata_natural[c]), "natural_share": float(strata_natural[c] / drawn),
                    "partners": partners})
    return out


def confirmed(held_out_gain: dict[str, Any]) -> bool:
    """Whether a held-out gain's 95% interval lies wholly above 0 (the change holds out of sample)."""
    mean, ci = held_out_gain["mean"], held_out_gain["ci95"]
    return mean is not None and ci is not None and mean - ci > 0


def symmetry(per_cell: int = 5000, bins: int = 8, trials: int = 100, matrices: int = 1000,
             seed: int = 2008, convention: str = "kelley") -> tuple[dict[str, Any], dict[str, DeltaMapping]]:
    """(summary.json object, f_delta per partner type)."""
    a = check_arguments(per_cell, bins, trials, matrices, seed, convention)
    convention = a["convention"]
    seeds = np.random.SeedSequence(a["seed"]).spawn(2)
    cells = DeltaMapping(DEFAULT_MAPPING, equal_bins(a["bins"]))
    strata = draw_stratified(np.random.default_rng(seeds[0]), a["per_cell"], cells, convention,
                             limit=MAX_MATRICES)
    tab = table(strata, convention)
    f_delta, f_area = fit_mappings(cells, tab["best"], tab["area_best"])
    test_seed = int(seeds[1].generate_state(1)[0])
    robot, human = held_out_matrices(test_seed, a["trials"], a["matrices"])
    test = held_out_test(f_delta, f_area, robot, human, a["trials"], a["matrices"], convention)
    held_out = held_out_gains(robot, human, cells, tab["best"], tab["area_best"], convention)
    report = _cells_report(cells, strata.natural, strata.drawn, tab, held_out)
    changed = [{"cell": c["cell"], "label": c["label"], "partner": p, "best": r["best"],
                "area_best": r["area_best"], "gain": r["gain"], "held_out_gain": r["held_out_gain"],
                "confirmed": confirmed(r["held_out_gain"])}
               for c in report for p, r in c["partners"].items() if r["best"] != r["area_best"]]
    summary = {
        "question": "does a situation's symmetry (delta, eq. 4) change the best transformation?",
        "delta_edges": list(cells.delta_edges), "bins": a["bins"], "per_cell": a["per_cell"],
        "drawn": strata.drawn, "cells": report,
        "area_best": {p: dict(f_area[p].f) for p in PARTNER_TYPES},
        "best_changed_by_delta": changed,
        "f_delta": {p: f_delta[p].to_dict() for p in PARTNER_TYPES},
        "test": test, "convention": convention, "seed": a["seed"], "test_seed": test_seed,
    }
    return summary, f_delta


ABBREVIATIONS = {"max_own": "own", "min_own": "-own", "max_other": "oth", "min_other": "-oth",
                 "max_joint": "jnt", "min_joint": "-jnt", "max_diff": "dif", "min_diff": "-dif",
                 "min_risk": "rsk"}


def _bin_heads(summary: dict[str, Any]) -> list[str]:
    edges = [-1.0, *summary["delta_edges"], 1.0]
    return [f"[{lo:+.2f},{hi:+.2f}" + ("]" if k == len(edges) - 2 else ")")
            for k, (lo, hi) in enumerate(zip(edges, edges[1:], strict=False))]


def _by_area(summary: dict[str, Any]) -> dict[str, list[dict[str, Any]]]:
    areas: dict[str, list[dict[str, Any]]] = {}
    for cell in summary["cells"]:
        areas.setdefault(cell["area"], []).append(cell)
    return areas


def _changed_text(r: dict[str, Any]) -> str:
    """A cell's best as the terminal shows it: ``jnt``, or ``*own +0.56/+0.52!`` where it differs from the
    area's best (in-sample / held-out gain per matrix; ! = the held-out gain's 95% CI is above 0)."""
    if r["best"] == r["area_best"]:
        return ABBREVIATIONS[r["best"]]
    held = r["held_out_gain"]["mean"]
    held_text = "?" if held is None else f"{held:+.2f}"
    return (f"*{ABBREVIATIONS[r['best']]} {r['gain']['mean']:+.2f}/{held_text}"
            + ("!" if confirmed(r["held_out_gain"]) else ""))


def text_report(summary: dict[str, Any]) -> str:
    """The best transformation per (area, delta bin, partner type), then the held-out test."""
    heads = _bin_heads(summary)
    n_changed = len(summary["best_changed_by_delta"])
    n_confirmed = sum(c["confirmed"] for c in summary["best_changed_by_delta"])
    lines = [f"Symmetry ({summary['convention']} convention, seed {summary['seed']}): the robot's best "
             f"transformation per area, delta bin and partner type; {summary['per_cell']:,} matrices per "
             f"cell ({summary['drawn']:,} drawn).",
             "  * = differs from the area's best (delta bins pooled): gain per matrix in-sample / on the "
             "held-out matrices, ! = held-out 95% CI above 0",
             "  " + ", ".join(f"{v}={k}" for k, v in ABBREVIATIONS.items())]
    for area, cells in _by_area(summary).items():
        lines.append(f"{area}  share of random matrices per bin: "
                     + " ".join(f"{100 * c['natural_share']:.1f}%" for c in cells))
        lines.append(f"  {'partner':10s} {'area':5s} " + " ".join(f"{h:>18s}" for h in heads))
        for partner in PARTNER_TYPES:
            row = " ".join(f"{_changed_text(c['partners'][partner]):>18s}" for c in cells)
            area_best = ABBREVIATIONS[cells[0]["partners"][partner]["area_best"]]
            lines.append(f"  {partner:10s} {area_best:5s} {row}")
    lines.append(f"delta changes the best transformation in {n_changed} of {len(summary['cells']) * 9} "
                 f"(cell, partner) pairs; the gain holds on held-out matrices in {n_confirmed}")
    t = summary["test"]
    lines.append(f"Held-out test (Figure 9 protocol, {t['trials']} trials x {t['matrices']} matrices, seed "
                 f"{summary['test_seed']}): net outcome per trial and paired differences (± 95% CI, p, share "
                 "of the second strategy's gap to max_possible closed)")
    lines.append(f"  {'partner':10s} {'paper_f':>9s} {'f_delta':>9s} {'max_poss':>9s}  "
                 + "  ".join(f"{comparison_name(a, b):>34s}" for a, b in COMPARISONS))
    for partner, r in t["partners"].items():
        s = r["strategies"]
        diffs = []
        for a, b in COMPARISONS:
            d = r["comparisons"][comparison_name(a, b)]
            closed = "" if d["gap_closed"] is None else f" {100 * d['gap_closed']:+.0f}%"
            diffs.append(f"{d['mean']:+7.1f} ± {d['ci95']:4.1f} (p {d['p']:.0e}{closed})".rjust(34))
        lines.append(f"  {partner:10s} {s['paper_f']['mean']:9.1f} {s['f_delta']['mean']:9.1f} "
                     f"{s['max_possible']['mean']:9.1f}  " + "  ".join(diffs))
    return "\n".join(lines)


def markdown(summary: dict[str, Any]) -> str:
    """table.md: per area and partner type, every transformation's mean ± 95% CI in each delta bin."""
    heads = _bin_heads(summary)
    lines = [f"# Table 3 with a symmetry axis ({summary['convention']} convention, seed {summary['seed']})",
             "", f"{summary['per_cell']:,} random matrices per (area, delta bin) cell, {summary['drawn']:,} "
             "drawn in all. Each entry: the robot's mean outcome ± 95% CI half-width; the best of the cell "
             "in bold; a cell whose best differs from the area's best (delta bins pooled, weighed by how "
             "often random matrices lie in them) is marked with *.", ""]
    for area, cells in _by_area(summary).items():
        lines += [f"## {area}", "", "Share of random matrices per bin: "
                  + ", ".join(f"{h} {100 * c['natural_share']:.2f}%"
                              for h, c in zip(heads, cells, strict=True)),
                  ""]
        for partner in PARTNER_TYPES:
            area_best = cells[0]["partners"][partner]["area_best"]
            lines += [f"### {area}, partner {partner} (area best: {area_best})",
                      "", "| transformation | " + " | ".join(heads) + " |", "|---|" + "---|" * len(heads)]
            for t in TRANSFORMATION_NAMES:
                entries = []
                for c in cells:
                    r = c["partners"][partner]
                    s = r["transformations"][t]
                    text = f"{s['mean']:.2f} ± {s['ci95']:.2f}"
                    if r["best"] == t:
                        text = f"**{text}**" + ("*" if r["best"] != r["area_best"] else "")
                    entries.append(text)
                lines.append(f"| {t} | " + " | ".join(entries) + " |")
            lines.append("")
    return "\n".join(lines)


def csv_rows(summary: dict[str, Any]) -> str:
    """table.csv: one row per (area, delta bin, partner type, transformation)."""
    rows = ["area,delta_lo,delta_hi,natural_share,partner,transformation,mean,ci95,n,best,area_best"]
    for c in summary["cells"]:
        for partner, r in c["partners"].items():
            for t, s in r["transformations"].items():
                rows.append(f"{c['area']},{c['delta'][0]:.4f},{c['delta'][1]:.4f},{c['natural_share']:.6f},"
                            f"{partner},{t},{s['mean']:.4f},{s['ci95']:.4f},{summary['per_cell']},"
                            f"{int(r['best'] == t)},{int(r['area_best'] == t)}")
    return "\n".join(rows) + "\n"


FILES = ("summary.json", "table.md", "table.csv", "f_delta.json", "symmetry.png", "symmetry_test.png")


def write(summary: dict[str, Any], out: Path) -> list[str]:
    from sitrobot.experiments.symmetry_plot import plot_table, plot_test
    from sitrobot.files import saved

    out = output_folder(out)
    write_text(out / "summary.json", json.dumps(summary, indent=1, allow_nan=False) + "\n")
    write_text(out / "table.md", markdown(summary))
    write_text(out / "table.csv", csv_rows(summary))
    write_text(out / "f_delta.json", json.dumps(summary["f_delta"], indent=1) + "\n")
    with saved(out / "symmetry.png") as path:
        plot_table(summary, path)
    with saved(out / "symmetry_test.png") as path:
        plot_test(summary, path)
    return list(FILES)


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The job's parameters with their defaults, checked (UsageError naming a bad one)."""
    from sitrobot.specs import with_defaults

    merged = with_defaults("symmetry", params, DEFAULTS)
    check_arguments(**merged)
    return merged


def run_job(params: dict[str, Any], out: Path, options) -> dict[str, Any]:
    """Job kind `symmetry` (tasks/symmetry.toml)."""
    merged = check_job(params)  # the spec's own values, before --quick caps them
    if options.quick:
        merged.update(per_cell=min(merged["per_cell"], 300), trials=min(merged["trials"], 20),
                      matrices=min(merged["matrices"], 200))
    summary, _ = symmetry(**merged)
    return {"files": write(summary, out), "text": text_report(summary)}
