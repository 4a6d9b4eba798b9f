"""`sitrobot analyze`: situation analysis (Figure 5) of one outcome matrix given on the command line."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

AREA_WORDS = {
    "l_l": "low interdependence",
    "l_hh": "high interdependence, high correspondence",
    "l_hl": "high interdependence, low correspondence",
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", metavar="JSON",
                        help="robot's outcomes, rows = robot actions: '[[4,2],[1,3]]'")
    parser.add_argument("--human", metavar="JSON", help="human's outcomes, same shape: '[[1,5],[2,0]]'")
    parser.add_argument("--robot-actions", metavar="A,B", help="labels of the robot's actions (rows)")
    parser.add_argument("--human-actions", metavar="A,B", help="labels of the human's actions (columns)")
    parser.add_argument("--file", metavar="MATRIX.json",
                        help='a JSON file {"robot": .., "human": .., '
                             '"robot_actions": .., "human_actions": ..}')
    parser.add_argument("--convention", choices=("kelley", "paper"), default="kelley",
                        help="orientation of the analysis (default kelley; paper reproduces Table 3)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def _parse_rows(text: str, option: str):
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        raise ValueError(f"{option} is not valid JSON ({error.msg} at character {error.pos})") from None


def load_matrix(args: argparse.Namespace):
    """The OutcomeMatrix the arguments describe; ValueError naming the problem."""
    from sitrobot.situation import OutcomeMatrix

    if args.file:
        if args.robot or args.human:
            raise ValueError("give either --file or --robot/--human, not both")
        path = Path(args.file)
        if not path.is_file():
            raise ValueError(f"matrix file not found: {path}" if not path.exists()
                             else f"matrix file {path} is not a file")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise ValueError(f"matrix file {path} is not UTF-8 text (a JSON object is expected)") from None
        matrix = OutcomeMatrix.from_json(text)
        if args.robot_actions or args.human_actions:
            matrix = OutcomeMatrix(matrix.robot, matrix.human, args.robot_actions or matrix.robot_actions,
                                   args.human_actions or matrix.human_actions)
        return matrix
    if not args.robot or not args.human:
        raise ValueError("give both --robot and --human (JSON lists of rows), or --file")
    return OutcomeMatrix(_parse_rows(args.robot, "--robot"), _parse_rows(args.human, "--human"),
                         args.robot_actions, args.human_actions)


def _fmt(value: float | None) -> str:
    return "undefined" if value is None else f"{value:+.4f}"


def render_text(decision) -> str:
    """The readable report of one Decision."""
    m = decision.matrix
    width = max(len(label) for label in (*m.robot_actions, *m.human_actions, "robot \\ human")) + 2
    lines = [f"situation ({decision.convention} convention): robot's, human's outcome per cell",
             "robot \\ human".ljust(width) + "".join(h.rjust(width + 6) for h in m.human_actions)]
    for i, label in enumerate(m.robot_actions):
        cells = "".join(f"{m.robot[i, j]:g}, {m.human[i, j]:g}".rjust(width + 6) for j in range(m.shape[1]))
        lines.append(label.ljust(width) + cells)
    comps = decision.components
    lines.append("components: " + "  ".join(f"{k.upper()}={v:g}" for k, v in comps.items()))
    loc = decision.location
    lines.append(f"location: alpha_R={_fmt(loc.alpha_robot)} alpha_H={_fmt(loc.alpha_human)} "
                 f"beta={_fmt(loc.beta)} gamma={_fmt(loc.gamma)} gamma*={_fmt(loc.gamma_star)} "
                 f"delta={_fmt(loc.delta)}")
    lines.append(f"area: {decision.area} ({AREA_WORDS.get(decision.area, 'user-defined area')})")
    lines.append(f"transformation: {decision.transformation}  "
                 f"effective matrix: {decision.effective.tolist()}")
    lines.append(f"robot action: {decision.action_label} (index {decision.action_index})")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from sitrobot.situation import decide

    decision = decide(load_matrix(args), convention=args.convention)
    if args.json:
        json.dump(decision.to_dict(), sys.stdout)
        print()
    else:
        print(render_text(decision))
    return 0
