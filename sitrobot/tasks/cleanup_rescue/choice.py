"""Steps 2 and 3 of a trial: both robots choose their action from the Figure 1 outcome matrix.

The autonomous robot builds the matrix from the counts it perceived and lets the situation module decide
(Figure 5's process, or a fixed transformation as a control); the teleoperated robot's operator picks
max_own on its own outcomes (the paper's static human strategy), acts by another type
(`sitrobot.interaction.operators`), a person types the action at a prompt, or a person answers at the
operator's console (`ask`: sitrobot.console; no answer in time means max_own). All matrix algebra is the
situation module's; this module holds what both chose and talks to the person.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TextIO

from sitrobot.errors import UsageError
from sitrobot.tasks.cleanup_rescue.domain import ACTIONS

PROMPT_ATTEMPTS = 5  # wrong answers accepted before the prompt gives up


@dataclass(frozen=True)
class Choice:
    """What both robots chose, and why (the JSON parts of a trial result)."""

    matrix: Any  # sitrobot.situation.OutcomeMatrix
    decision: Any  # sitrobot.situation.Decision
    robot_action: str
    operator_action: str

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


def choose(
    condition: str,
    victims: int,
    hazards: int,
    strategy: str,
    operator: str,
    convention: str = "kelley",
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
    ask: Callable[..., str | None] | None = None,
    seed=None,
) -> Choice:
    """Build the Figure 1 matrix for the perceived counts and choose both robots' actions, once (a
    one-round interaction; `sitrobot.interaction` holds the strategies and operator types).

    ask: for the console operators ("web", "web-drive"): ``ask(matrix, situation) -> action or None``
        (None: the person did not answer in time, and the operator acts max_own).
    seed: the operator's seed (a random operator needs one).
    """
    from sitrobot.interaction.choosers import make_chooser
    from sitrobot.interaction.operators import check_operator
    from sitrobot.interaction.view import round_view

    chooser = make_chooser(strategy, check_operator(operator), convention, seed=seed, stdin=stdin,
                           stdout=stdout, ask=ask)
    return chooser.choose(round_view(1, condition, victims, hazards, convention)).choice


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
