"""The unequal-robots experiment's statistics: per cell the means with 95% intervals (the partners
experiment's `summarise_cell`), and every strategy against the paper's f, paired by trial (the same
scene: trial k of every cell has the same seed), with the paired t-test and the Wilcoxon test."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from sitrobot.experiments.partners_stats import mean_text, paired, paired_text, summarise_cell
from sitrobot.experiments.runner import KEY

AGAINST = "situation"  # the paper's f: every other strategy is compared with it


def summarise(records: Iterable[dict[str, Any]], cells: dict[str, Any]) -> dict[str, Any]:
    """{"cells": name -> summary, "paired": "operator-strategy" -> strategy minus the paper's f}."""
    records = list(records)
    by_cell = {name: [r for r in records if r.get(KEY) == name] for name in cells}
    out: dict[str, Any] = {"cells": {name: {**summarise_cell(rows, 1), "promised_net": promised(rows)}
                                     for name, rows in by_cell.items()}, "paired": {}}
    for name, config in cells.items():
        if config.strategy == AGAINST:
            continue
        other = next((n for n, c in cells.items() if c.strategy == AGAINST and c.operator == config.operator),
                     None)
        if other is not None:
            out["paired"][name] = {"a": name, "b": other, "strategy": config.strategy,
                                   "operator": config.operator, **paired(by_cell[name], by_cell[other])}
    return out


def promised(records: list[dict[str, Any]]) -> float | None:
    """The mean over the completed trials of both robots' matrix cells of the action pair they chose:
    the net outcome the matrices promise if every object they went for arrives (the physics' net
    outcome falls short by what did not arrive)."""
    import numpy as np

    cells = []
    for r in records:
        matrix = (r.get("matrices") or {}).get("figure1")
        if r.get("status") != "ok" or not matrix:
            continue
        i, j = (matrix["robot_actions"].index(r["robot_action"]),
                matrix["human_actions"].index(r["operator_action"]))
        cells.append(float(matrix["robot"][i][j]) + float(matrix["human"][i][j]))
    return float(np.mean(cells)) if cells else None


def format_summary(summary: dict[str, Any]) -> str:
    """Tables for people: the design (delta's signs), the cells, the paired tests, the learned matrices."""
    robots = summary["robots"]
    lines = [f"unequal robots: robot {robots['robot']}, operator's robot {robots['operator']}; "
             f"{summary['trials_per_cell']} trials per cell; means per trial ± 95% half-width"]
    design = summary["design"]
    for label, part in (("built matrices over the scene distribution", design["distribution"]),
                        ("built matrices of this run's scenes (as perceived)", design["run"])):
        if not part or not part.get("scenes"):
            continue
        signs, areas = part["delta_sign"], part["areas"]
        lines.append(f"{label}: {part['scenes']} scenes, delta > 0 in {signs['+']:.0%}, < 0 in "
                     f"{signs['-']:.0%}, = 0 in {signs['0']:.0%}; areas "
                     + ", ".join(f"{a} {s:.0%}" for a, s in areas.items())
                     + f" (equal robots: delta > 0 in {part['equal_robots']['delta_sign']['+']:.0%}, "
                       f"< 0 in {part['equal_robots']['delta_sign']['-']:.0%})")
    if design.get("perceived_as_built") is not None:
        lines.append(f"perception agrees with the built capabilities in {design['perceived_as_built']:.0%} "
                     "of the run's scenes")
    lines.append(f"{'operator':<12}{'strategy':<22}{'victims':>12}{'hazards':>12}{'net robot':>12}"
                 f"{'net oper.':>12}{'net':>12}{'promised':>10}{'coord.':>8}{'failed':>7}")
    for operator in summary["operators"]:
        for strategy in summary["strategies"]:
            row = summary["cells"][f"{operator}-{strategy}"]
            coordination = "-" if row["coordination"] is None else f"{row['coordination']:.2f}"
            promise = "-" if row.get("promised_net") is None else f"{row['promised_net']:.2f}"
            means = "".join(f"{mean_text(row[metric], 2):>12}"
                            for metric in ("victims", "hazards", "net_robot", "net_operator", "net"))
            lines.append(f"{operator:<12}{strategy:<22}{means}{promise:>10}{coordination:>8}"
                         f"{row['failed_trials']:>7}")
    if summary["paired"]:
        lines.append(f"minus {AGAINST} (the paper's f), paired by trial: mean ± 95% (paired t p, Wilcoxon p)")
        for comparison in summary["paired"].values():
            label = f"{comparison['operator']} {comparison['strategy']}"
            lines.append(f"  {label:<34}{comparison['pairs']:>3} pairs: " + paired_text(comparison))
    learning = summary.get("learning") or {}
    if learning.get("curve"):
        final = learning["curve"][-1]
        verdict = "met" if final["both"] >= learning["target"] else "not met"
        lines.append(f"learned matrices after {final['k']} learning trials ({learning['trials_used']} used): "
                     f"area agrees with the built matrices in {final['area']:.1%} of {learning['cells']} "
                     f"(V, H) cells, sign of delta in {final['delta_sign']:.1%}, both in {final['both']:.1%} "
                     f"(target {learning['target']:.0%}: {verdict})")
    for name in summary.get("files", {}).values():
        lines.append(f"wrote {name}")
    return "\n".join(lines)


__all__ = ["AGAINST", "format_summary", "summarise"]
