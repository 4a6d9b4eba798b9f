"""The symmetry experiment's figures, drawn from its summary.json object.

symmetry.png       top: against the paper's max_own partner, the mean outcome of each transformation
                   across delta bins, one panel per area (95% CIs as bands); bottom: the best
                   transformation per (delta bin, partner type), one panel per area, a cell outlined
                   where it differs from the area's best and its held-out gain per matrix written in.
symmetry_test.png  per partner type, the paired per-trial differences of the held-out test with 95% CIs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.experiments.symmetry_test import COMPARISONS, comparison_name
from sitrobot.situation import TRANSFORMATION_NAMES

COLORS = ("#1f77b4", "#aec7e8", "#2ca02c", "#98df8a", "#d62728", "#ff9896", "#9467bd", "#c5b0d5", "#ff7f0e")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _areas(summary: dict[str, Any]) -> dict[str, list[dict[str, Any]]]:
    areas: dict[str, list[dict[str, Any]]] = {}
    for cell in summary["cells"]:
        areas.setdefault(cell["area"], []).append(cell)
    return areas


def plot_table(summary: dict[str, Any], path: Path) -> None:
    plt = _pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch, Rectangle

    areas = _areas(summary)
    partners = list(summary["cells"][0]["partners"])
    fig, axes = plt.subplots(2, len(areas), figsize=(5.2 * len(areas), 9.5),
                             gridspec_kw={"height_ratios": (1, 1.25)})
    for col, (area, cells) in enumerate(areas.items()):
        top, bottom = axes[0, col], axes[1, col]
        centres = np.array([sum(c["delta"]) / 2 for c in cells])
        for i, t in enumerate(TRANSFORMATION_NAMES):
            stats = [c["partners"]["max_own"]["transformations"][t] for c in cells]
            mean = np.array([s["mean"] for s in stats])
            ci = np.array([s["ci95"] for s in stats])
            top.plot(centres, mean, "o-", ms=3, color=COLORS[i], label=t)
            top.fill_between(centres, mean - ci, mean + ci, color=COLORS[i], alpha=0.2, lw=0)
        top.set_title(f"{area}: partner max_own", fontsize=10)
        top.set_xlabel("delta (symmetry; > 0: the robot holds more control)")
        top.set_ylabel("robot's mean outcome")
        top.set_xlim(-1, 1)
        best = np.array([[TRANSFORMATION_NAMES.index(c["partners"][p]["best"]) for c in cells]
                         for p in partners])
        bottom.imshow(best, cmap=ListedColormap(COLORS), vmin=-0.5, vmax=len(COLORS) - 0.5, aspect="auto")
        for row, p in enumerate(partners):
            for k, c in enumerate(cells):
                r = c["partners"][p]
                text = r["best"].replace("_", "\n", 1)
                if r["best"] != r["area_best"]:
                    held = r["held_out_gain"]["mean"]
                    text += "" if held is None else f"\n{held:+.2f}"
                    bottom.add_patch(Rectangle((k - 0.5, row - 0.5), 1, 1, fill=False, lw=1.6, ec="black"))
                bottom.text(k, row, text, ha="center", va="center", fontsize=5.5)
        bottom.set_xticks(range(len(cells)), [f"{c['delta'][0]:+.2f}" for c in cells], fontsize=7)
        bottom.set_yticks(range(len(partners)), partners if col == 0 else [""] * len(partners), fontsize=8)
        bottom.set_xlabel("delta bin (lower edge)")
        bottom.set_title(f"{area}: best transformation per partner type", fontsize=10)
    axes[0, 0].legend(fontsize=7, ncol=3, loc="lower left")
    fig.legend(handles=[Patch(fc="white", ec="black", label="differs from the area's best (delta pooled); "
                              "number: held-out gain per matrix")], loc="lower center", fontsize=8)
    fig.suptitle(f"Table 3 with a symmetry axis ({summary['convention']} convention, {summary['per_cell']:,} "
                 "matrices per cell)")
    fig.tight_layout(rect=(0, 0.03, 1, 0.97))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_test(summary: dict[str, Any], path: Path) -> None:
    plt = _pyplot()
    test = summary["test"]
    partners = list(test["partners"])
    fig, ax = plt.subplots(figsize=(9, 5.5))
    y = np.arange(len(partners))
    height = 0.8 / len(COMPARISONS)
    for i, (a, b) in enumerate(COMPARISONS):
        name = comparison_name(a, b)
        d = [test["partners"][p]["comparisons"][name] for p in partners]
        ax.barh(y + (i - 1) * height, [x["mean"] for x in d], height, xerr=[x["ci95"] for x in d],
                capsize=2, color=COLORS[2 * i], label=name)
    ax.axvline(0, color="black", lw=0.8)
    ax.set_yticks(y, partners)
    ax.invert_yaxis()
    ax.set_ylabel("partner type")
    ax.set_xlabel(f"paired difference in net outcome per trial ({test['matrices']} matrices), 95% CI")
    ax.set_title(f"f_delta against the paper's f, held out ({test['trials']} trials, Figure 9 protocol)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
