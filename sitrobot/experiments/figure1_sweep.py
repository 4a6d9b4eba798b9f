"""Job kind `figure1_sweep`: the Figure 1 matrices analysed over ranges of victims and hazards.

For every condition (independent, dependent) and every perceived count V (victims) and H (hazards) in
the given inclusive ranges: the situation's location, area, transformation, the robot's action under
situation analysis and under the max_own control, the human's max_own action, and both outcomes.
Writes `figure1.json` (one record per case) into the job's folder. `tie` is the robot's tie rule
("first", the paper's, by default; "partner" is the one the physical task uses, sitrobot.situation.ties).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from sitrobot.errors import UsageError
from sitrobot.experiments.numerical import convention_name, output_folder
from sitrobot.files import write_text
from sitrobot.specs import RunOptions, with_defaults

DEFAULTS: dict[str, Any] = {"victims": [1, 6], "hazards": [1, 6], "convention": "kelley", "tie": "first"}


def _range(params: dict[str, Any], key: str) -> range:
    value = params[key]
    ok = (isinstance(value, list) and len(value) == 2
          and all(isinstance(v, int) and not isinstance(v, bool) for v in value))
    if not ok or value[0] < 0 or value[1] < value[0]:
        raise UsageError(f"job 'figure1_sweep': {key} must be [first, last] with 0 <= first <= last, "
                         f"got {value!r}")
    return range(value[0], value[1] + 1)


def sweep(victims: range, hazards: range, convention: str = "kelley",
          tie: str = "first") -> list[dict[str, Any]]:
    """One record per (condition, V, H); `tie` is the robot's tie rule (situation and control alike)."""
    from sitrobot.situation import CONDITIONS, decide, figure1

    records = []
    for condition in CONDITIONS:
        for v in victims:
            for h in hazards:
                m = figure1(condition, victims=v, hazards=h)
                d = decide(m, convention=convention, tie=tie)
                control = decide(m, convention=convention, transformation="max_own", tie=tie)
                human = decide(m.swapped(), convention=convention, transformation="max_own").action_index
                records.append({
                    "condition": condition, "victims": v, "hazards": h, **d.location.to_dict(),
                    "location": d.area, "transformation": d.transformation,
                    "robot_action": d.action_label, "control_action": control.action_label,
                    "human_action": m.human_actions[human],
                    "robot_outcome": float(m.robot[d.action_index, human]),
                    "human_outcome": float(m.human[d.action_index, human]),
                    "control_robot_outcome": float(m.robot[control.action_index, human]),
                })
    return records


def _table(records: list[dict[str, Any]]) -> str:
    def f(x: float | None) -> str:
        return "  -  " if x is None else f"{x:+.2f}"

    lines = ["condition    V  H  alpha_R alpha_H  beta  area  transformation robot   human   "
             "outcome (control)"]
    for r in records:
        lines.append(f"{r['condition']:11s} {r['victims']:2d} {r['hazards']:2d}  {f(r['alpha_robot']):>6s}  "
                     f"{f(r['alpha_human']):>6s} {f(r['beta']):>6s} {r['location']:5s} "
                     f"{r['transformation']:14s} {r['robot_action']:7s} {r['human_action']:7s} "
                     f"{r['robot_outcome']:g} ({r['control_robot_outcome']:g})")
    return "\n".join(lines)


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The job's parameters with their defaults, checked (UsageError naming a bad one)."""
    merged = with_defaults("figure1_sweep", params, DEFAULTS)
    _range(merged, "victims"), _range(merged, "hazards")
    convention_name(merged["convention"])
    return merged


def run_job(params: dict[str, Any], out: Path, options: RunOptions) -> dict[str, Any]:
    merged = check_job(params)
    victims, hazards = _range(merged, "victims"), _range(merged, "hazards")
    if options.quick:
        victims, hazards = victims[:3], hazards[:3]
    from sitrobot.situation import TIE_RULES

    if merged["tie"] not in TIE_RULES:
        raise UsageError(f"job 'figure1_sweep': unknown tie rule {merged['tie']!r}; known: "
                         f"{', '.join(TIE_RULES)}")
    records = sweep(victims, hazards, merged["convention"], merged["tie"])
    out = output_folder(out)
    write_text(out / "figure1.json", json.dumps({"convention": merged["convention"], "tie": merged["tie"],
                                                 "cases": records}, indent=1) + "\n")
    by_condition = {}
    for condition in ("independent", "dependent"):
        rows = [r for r in records if r["condition"] == condition]
        by_condition[condition] = {
            "cases": len(rows),
            "situation_robot_outcome": sum(r["robot_outcome"] for r in rows),
            "control_robot_outcome": sum(r["control_robot_outcome"] for r in rows),
        }
    return {"files": ["figure1.json"], "totals": by_condition, "text": _table(records)}
