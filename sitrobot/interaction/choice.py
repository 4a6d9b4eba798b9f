"""What both robots chose in one round, and a person's answer at a prompt.

`Choice` is the record every chooser (`sitrobot.interaction.choosers`) gives back: the matrix, the
robot's Decision, both actions; `prompt_operator` asks a person at a terminal for the teleoperated robot's
action. Task-independent: actions are the situation module's (Figure 1's) labels.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, TextIO

from sitrobot.errors import UsageError
from sitrobot.situation import ACTIONS

PROMPT_ATTEMPTS = 5  # wrong answers accepted before the prompt gives up


@dataclass(frozen=True)
class Choice:
    """What both robots chose, and why (the JSON parts of a trial result)."""

    matrix: Any  # sitrobot.situation.OutcomeMatrix
    decision: Any  # sitrobot.situation.Decision
    robot_action: str
    operator_action: str
    learned: Any = None  # a learned_choice.LearnedDecision when the robot's matrix is learned

    @property
    def robot_index(self) -> int:
        return ACTIONS.index(self.robot_action)

    @property
    def operator_index(self) -> int:
        return ACTIONS.index(self.operator_action)

    def cell(self) -> tuple[float, float]:
        """(robot, operator) outcomes of the realised action pair."""
        i, j = self.robot_index, self.operator_index
        return float(self.matrix.robot[i][j]), float(self.matrix.human[i][j])


def prompt_operator(matrix: Any, stdin: TextIO, stdout: TextIO) -> str:
    """Ask the person teleoperating the second robot for its action; 'cleanup'/'rescue' (or c/r, 0/1).

    The question goes to ``stdout`` (standard error by default, so that ``--json`` output stays clean).
    """
    stdout.write(
        "Teleoperated robot: your outcomes (rows: autonomous robot's action, columns: yours)\n"
        f"{'':>10}{ACTIONS[0]:>10}{ACTIONS[1]:>10}\n"
    )
    for i, label in enumerate(ACTIONS):
        stdout.write(f"{label:>10}" + "".join(f"{matrix.human[i][j]:>10g}" for j in range(2)) + "\n")
    answers = {key: action for action in ACTIONS for key in (action, action[0], str(ACTIONS.index(action)))}
    for _ in range(PROMPT_ATTEMPTS):
        stdout.write("teleoperated robot's action [cleanup/rescue]: ")
        stdout.flush()
        line = stdin.readline()
        if not line:
            raise UsageError("the operator prompt got no answer (standard input ended)")
        answer = answers.get(line.strip().lower())
        if answer is not None:
            return answer
        stdout.write(f"  {line.strip()!r} is not an action; type cleanup or rescue\n")
    raise UsageError(f"the operator prompt got no valid action in {PROMPT_ATTEMPTS} tries")


__all__ = ["PROMPT_ATTEMPTS", "Choice", "prompt_operator"]
