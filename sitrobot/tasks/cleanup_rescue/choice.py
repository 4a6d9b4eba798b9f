"""Steps 2 and 3 of a trial: both robots choose their action from the Figure 1 outcome matrix.

The autonomous robot builds the matrix from the counts it perceived and lets the situation module decide
(Figure 5's process, or a fixed transformation as a control); the teleoperated robot's operator picks
max_own on its own outcomes (the paper's static human strategy), acts by another type
(`sitrobot.interaction.operators`), a person types the action at a prompt, or a person answers at the
operator's console (`ask`: sitrobot.console; no answer in time means max_own). The robot may decide
from a learned matrix and its uncertainty instead (`learned_choice`), and either may be scripted to take
one action (learning trials explore every action pair so). All matrix algebra is the situation module's;
this module holds what both chose and talks to the person.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TextIO

from sitrobot.interaction.choice import PROMPT_ATTEMPTS, Choice, prompt_operator
from sitrobot.tasks.cleanup_rescue.domain import ACTIONS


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
    learned: Any = None,
    seed=None,
) -> Choice:
    """Build the Figure 1 matrix for the perceived counts and choose both robots' actions, once (a
    one-round interaction; `sitrobot.interaction` holds the strategies and operator types).

    ask: for the console operators ("web", "web-drive"): ``ask(matrix, situation) -> action or None``
        (None: the person did not answer in time, and the operator acts max_own).
    learned: a `learned_choice.LearnedSituation`: the robot decides from it instead of Figure 1 (the
        Figure 1 matrix stays what the realised cell is scored by and what the operator knows).
    seed: the operator's seed (a random operator needs one).
    """
    from sitrobot.interaction.choosers import make_chooser
    from sitrobot.interaction.operators import check_operator
    from sitrobot.interaction.view import round_view

    chooser = make_chooser(strategy, check_operator(operator), convention, seed=seed, stdin=stdin,
                           stdout=stdout, ask=ask, learned=learned)
    return chooser.choose(round_view(1, condition, victims, hazards, convention)).choice


def robot_decision(matrix: Any, strategy: str, convention: str = "kelley") -> Any:
    """The robot's Decision on a given matrix: Figure 5's process for "situation" (and for a scripted
    action, whose analysis is reported), else the fixed transformation `strategy`."""
    from sitrobot.situation import decide

    fixed = None if strategy == "situation" or strategy in ACTIONS else strategy
    # ties go to the action best against the operator's max_own action (sitrobot.situation.ties)
    return decide(matrix, convention=convention, transformation=fixed, tie="partner")


__all__ = ["PROMPT_ATTEMPTS", "Choice", "choose", "prompt_operator", "robot_decision"]
