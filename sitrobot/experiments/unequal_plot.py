"""unequal.png: per operator type, each strategy's victims, hazards and net outcome per trial with 95%
intervals; and the learned matrices' agreement with the built ones over the learning trials."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

COLOURS = {"victims": "#d95f02", "hazards": "#1b9e77"}


def plot_unequal(summary: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    operators, strategies = summary["operators"], summary["strategies"]
    learning = summary.get("learning") or {}
    panels = len(operators) + (1 if learning.get("curve") else 0)
    figure, axes = plt.subplots(1, panels, figsize=(4.6 * panels, 4.2), dpi=100, squeeze=False)
    x = np.arange(len(strategies))
    for axis, operator in zip(axes[0], operators, strict=False):
        cells = [summary["cells"][f"{operator}-{s}"] for s in strategies]
        for offset, metric in ((-0.18, "victims"), (0.18, "hazards")):
            means = [c[metric]["mean"] or 0.0 for c in cells]
            cis = [c[metric]["ci95"] or 0.0 for c in cells]
            axis.bar(x + offset, means, 0.36, yerr=cis, color=COLOURS[metric], capsize=3,
                     label=f"{metric} per trial")
        names = [s.replace("partner_model:carry", "partner\nmodel") for s in strategies]
        axis.set_xticks(x, names, fontsize=8)
        axis.set_ylabel("objects delivered per trial")
        net = axis.twinx()
        net.errorbar(x, [c["net"]["mean"] or 0.0 for c in cells],
                     yerr=[c["net"]["ci95"] or 0.0 for c in cells], color="black", marker="o",
                     linestyle="none", capsize=3, label="net outcome")
        net.set_ylabel("net outcome per trial (both robots)")
        net.set_ylim(bottom=0)
        axis.set_ylim(0, max(1.0, axis.get_ylim()[1]) * 1.3)
        axis.set_title(f"operator {operator}", fontsize=10)
        handles = [h for a in (axis, net) for h in a.get_legend_handles_labels()[0]]
        labels = [lab for a in (axis, net) for lab in a.get_legend_handles_labels()[1]]
        axis.legend(handles, labels, loc="best", fontsize=7)
    if learning.get("curve"):
        axis = axes[0][-1]
        k = [p["k"] for p in learning["curve"]]
        for key, label in (("area", "area"), ("delta_sign", "sign of delta"), ("both", "both")):
            axis.plot(k, [p[key] for p in learning["curve"]], marker=".", label=label)
        axis.axhline(learning["target"], color="grey", linestyle="--", linewidth=0.8)
        axis.set_ylim(0, 1.02)
        axis.set_xlabel("learning trials")
        axis.set_ylabel(f"share of {learning['cells']} (V, H) cells agreeing")
        axis.set_title("learned vs built matrices", fontsize=10)
        axis.legend(fontsize=7, loc="lower right")
    robots = summary["robots"]
    figure.suptitle(f"Unequal robots (robot {robots['robot']}, operator {robots['operator']}): "
                    f"{summary['trials_per_cell']} trials per cell", fontsize=10)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


__all__ = ["plot_unequal"]
