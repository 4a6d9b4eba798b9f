"""The partners experiment's figures (matplotlib, PNG).

partners.png: one row per condition, one column per metric (victims rescued, hazards cleaned, net outcome
of both robots, per trial); bars grouped by operator type, one per robot strategy, with 95% intervals.
partners_identification.png: for the partner-modelling robot, one line per operator type, one column per
condition: the probability it gave the operator's actual action before each round (top) and the share of
trials in which that action was the one it thought more likely (bottom).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

PANELS = (("victims", "victims rescued"), ("hazards", "hazards cleaned"), ("net", "net outcome (both)"))
COLOURS = ("#7570b3", "#1b9e77", "#d95f02", "#e7298a", "#66a61e", "#e6ab02")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _label(operator: str) -> str:
    return operator.replace("switch:", "switch\n").replace(",", " ")


def plot_partners(summary: dict[str, Any], path: Path) -> None:
    """Grouped bars with 95% intervals: rows conditions, columns metrics (module docstring)."""
    plt = _pyplot()
    conditions, operators, strategies = summary["conditions"], summary["operators"], summary["strategies"]
    size = (5.0 * len(PANELS), 3.6 * len(conditions))
    figure, axes = plt.subplots(len(conditions), len(PANELS), figsize=size, dpi=100, squeeze=False)
    width = 0.8 / len(strategies)
    for row, condition in enumerate(conditions):
        for column, (metric, title) in enumerate(PANELS):
            axis = axes[row][column]
            for s, strategy in enumerate(strategies):
                stats = [summary["cells"][f"{condition}-{strategy}-{o}"][metric] for o in operators]
                means = [st["mean"] if st["mean"] is not None else 0.0 for st in stats]
                errors = [st["ci95"] if st["ci95"] is not None else 0.0 for st in stats]
                x = [i + (s - (len(strategies) - 1) / 2) * width for i in range(len(operators))]
                axis.bar(x, means, width, yerr=errors, capsize=2, color=COLOURS[s % len(COLOURS)],
                         label=strategy)
            axis.set_xticks(range(len(operators)), [_label(o) for o in operators], fontsize=7)
            axis.set_title(f"{condition}: {title}", fontsize=9)
            axis.set_ylabel("per trial", fontsize=8)
            axis.set_xlabel("operator type", fontsize=8)
            if row == 0 and column == 0:
                axis.legend(title="robot strategy", fontsize=7, title_fontsize=7)
    figure.suptitle(f"Repeated interaction with partner types: {summary['trials_per_cell']} trials per cell, "
                    f"up to {summary['rounds']} rounds, 95% intervals", fontsize=10)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


IDENTIFICATION_ROWS = (("p_actual_action", "P(operator's actual action)", 0.9),
                       ("share_predicted", "share of trials predicted", 0.5))


def plot_identification(summary: dict[str, Any], path: Path) -> None:
    """What partner_model predicted of the operator before each round, per operator type (see the module)."""
    plt = _pyplot()
    conditions, operators = summary["conditions"], summary["operators"]
    figure, axes = plt.subplots(len(IDENTIFICATION_ROWS), len(conditions),
                                figsize=(5.5 * len(conditions), 6.6), dpi=100, squeeze=False)
    for row, (key, label, line) in enumerate(IDENTIFICATION_ROWS):
        for column, condition in enumerate(conditions):
            axis = axes[row][column]
            for k, operator in enumerate(operators):
                cell = summary["cells"].get(f"{condition}-partner_model-{operator}", {})
                values = (cell.get("identification") or {}).get(key) or []
                points = [(r + 1, p) for r, p in enumerate(values) if p is not None]
                if points:
                    axis.plot(*zip(*points, strict=True), marker="o", color=COLOURS[k % len(COLOURS)],
                              label=operator)
            axis.set_ylim(0, 1.05)
            axis.set_xticks(range(1, int(summary["rounds"]) + 1))
            axis.set_xlabel("round")
            axis.set_ylabel(label, fontsize=8)
            if row == 0:
                axis.set_title(f"{condition}: partner_model learning the operator", fontsize=9)
            axis.axhline(line, color="grey", linewidth=0.6, linestyle="--")
            if row == 0 and axis.get_legend_handles_labels()[0]:
                axis.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)
