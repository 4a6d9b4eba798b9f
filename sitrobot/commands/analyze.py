"""`sitrobot analyze`: situation analysis (Figure 5) of one outcome matrix given on the command line."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from sitrobot.commands.formatting import location_text
from sitrobot.errors import UsageError

AREA_WORDS = {
    "l_l": "low interdependence",
    "l_hh": "high interdependence, high correspondence",
    "l_hl": "high interdependence, low correspondence",
}


# Sizes (in --help and the README): the analysis's memory and the printed table grow with the cells, so
# larger matrices are refused, and a large one's text is a summary; 500 x 500 takes ~0.2 s and ~20 MB.
MAX_ACTIONS = 500  # actions per person at most
MAX_FILE_BYTES = 32 * 2**20  # a --file larger than this cannot hold a matrix of MAX_ACTIONS
TABLE_ACTIONS = 12  # above this many actions of either person, the text output is a summary (--full: all)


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
    parser.add_argument("--full", action="store_true",
                        help=f"print the whole table and effective matrix even above {TABLE_ACTIONS} actions "
                             "(otherwise a summary)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.epilog = (f"At most {MAX_ACTIONS} actions per person (a --file of at most "
                     f"{MAX_FILE_BYTES // 2**20} MB).")


def _nesting(text: str) -> int:
    """How deep the JSON text's arrays and objects nest (brackets inside strings do not count)."""
    import re

    import numpy as np

    brackets = re.sub(r'"(?:[^"\\]|\\.)*"', "", text)  # strings out, with their escaped quotes
    steps = np.frombuffer(brackets.encode("utf-8", "replace"), dtype=np.uint8)
    change = np.isin(steps, (ord("["), ord("{"))).astype(np.int64) - np.isin(steps, (ord("]"), ord("}")))
    return int(np.cumsum(change).max(initial=0))


def _loads(text: str, what: str, levels: int, shape: str):
    """json.loads of `text`, refusing first what nests deeper than `levels` (deep JSON exhausts the
    parser's recursion) with a message naming `what` and the expected `shape`."""
    depth = _nesting(text)
    if depth > levels:
        raise UsageError(f"{what} is nested {depth} levels deep; {shape} is nested {levels}")
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        raise UsageError(f"{what} is not valid JSON ({error.msg} at character {error.pos})") from None


def _matrix(robot, human, robot_actions, human_actions):
    """The OutcomeMatrix, its refusal (a ValueError of the situation module) as a UsageError."""
    from sitrobot.situation import OutcomeMatrix

    for who, rows in (("robot", robot), ("human", human)):
        if isinstance(rows, list) and rows and isinstance(rows[0], list):
            n, m = len(rows), len(rows[0])
            if max(n, m) > MAX_ACTIONS:
                raise UsageError(f"{who} outcomes are {n}x{m}: at most {MAX_ACTIONS} actions per person")
    try:
        return OutcomeMatrix(robot, human, robot_actions, human_actions)
    except ValueError as error:
        raise UsageError(str(error)) from None


def load_matrix(args: argparse.Namespace):
    """The OutcomeMatrix the arguments describe; UsageError naming the problem."""
    rows = "a matrix (a list of rows of numbers)"
    if args.file:
        if args.robot or args.human:
            raise UsageError("give either --file or --robot/--human, not both")
        path = Path(args.file)
        if not path.is_file():
            raise UsageError(f"matrix file not found: {path}" if not path.exists()
                             else f"matrix file {path} is not a file")
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise UsageError(f"matrix file {path} is {size / 2**20:.0f} MB: at most "
                             f"{MAX_FILE_BYTES // 2**20} MB ({MAX_ACTIONS} actions per person)")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise UsageError(f"matrix file {path} is not UTF-8 text (a JSON object is expected)") from None
        except OSError as error:
            raise UsageError(f"cannot read matrix file {path}: {error.strerror or error}") from None
        data = _loads(text, f"matrix file {path}", 3, 'an object {"robot": matrix, "human": matrix}')
        if not isinstance(data, dict):
            raise UsageError(f"matrix file {path} must hold a JSON object, got {type(data).__name__}")
        unknown = set(data) - {"robot", "human", "robot_actions", "human_actions"}
        if unknown or "robot" not in data or "human" not in data:
            raise UsageError(f"matrix file {path} must have the keys robot and human (and optionally "
                             f"robot_actions, human_actions); it has {', '.join(sorted(data)) or 'none'}")
        return _matrix(data["robot"], data["human"], args.robot_actions or data.get("robot_actions"),
                       args.human_actions or data.get("human_actions"))
    if not args.robot or not args.human:
        raise UsageError("give both --robot and --human (JSON lists of rows), or --file")
    return _matrix(_loads(args.robot, "--robot", 2, rows), _loads(args.human, "--human", 2, rows),
                   args.robot_actions, args.human_actions)


def render_text(decision, full: bool = False) -> str:
    """The readable report of one Decision; above TABLE_ACTIONS actions a summary unless `full`."""
    m = decision.matrix
    shown = full or max(m.shape) <= TABLE_ACTIONS
    lines = [f"situation ({decision.convention} convention): robot's, human's outcome per cell"]
    if shown:
        width = max(len(label) for label in (*m.robot_actions, *m.human_actions, "robot \\ human")) + 2
        lines.append("robot \\ human".ljust(width) + "".join(h.rjust(width + 6) for h in m.human_actions))
        for i, label in enumerate(m.robot_actions):
            cells = (f"{m.robot[i, j]:g}, {m.human[i, j]:g}".rjust(width + 6) for j in range(m.shape[1]))
            lines.append(label.ljust(width) + "".join(cells))
    else:
        lines.append(f"{m.shape[0]} robot actions x {m.shape[1]} human actions; robot's outcomes "
                     f"{m.robot.min():g}..{m.robot.max():g}, human's {m.human.min():g}..{m.human.max():g} "
                     f"(more than {TABLE_ACTIONS} actions: the table is left out; --full prints it)")
    comps = decision.components
    lines.append("components: " + "  ".join(f"{k.upper()}={v:g}" for k, v in comps.items()))
    lines.append(f"location: {location_text(decision.location.to_dict())}")
    lines.append(f"area: {decision.area} ({AREA_WORDS.get(decision.area, 'user-defined area')})")
    effective = decision.effective.tolist() if shown else f"{'x'.join(map(str, decision.effective.shape))}"
    lines.append(f"transformation: {decision.transformation}  effective matrix: {effective}")
    lines.append(f"robot action: {decision.action_label} (index {decision.action_index})")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from sitrobot.situation import decide

    decision = decide(load_matrix(args), convention=args.convention)
    if args.json:
        json.dump(decision.to_dict(), sys.stdout)
        print()
    else:
        print(render_text(decision, args.full))
    return 0
