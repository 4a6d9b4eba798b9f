"""Both robots' choice at each round's decision point: a robot strategy and an operator, or an outside agent.

A chooser answers `choose(view)` with a RoundChoice, or with None when the choice is made outside the
simulation (a reinforcement-learning agent): the task then waits until `ExternalChooser.submit` is called
and the environment resumes it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.interaction.choice import Choice
from sitrobot.interaction.operators import Operator, OperatorContext, make_operator
from sitrobot.interaction.strategies import Strategy, make_strategy
from sitrobot.interaction.view import RoundView
from sitrobot.situation import ACTIONS


@dataclass(frozen=True)
class RoundChoice:
    """What both robots chose in one round and why.

    choice: a `sitrobot.interaction.choice.Choice` (matrix, the robot's Decision or None,
        both actions).
    operator_type: the transformation the operator acted by in this round (None: random, a person, an
        outside agent).
    belief: what a learning strategy knew before and after the round (prior, predicted operator
        action distribution, posterior), None for the others.
    """

    choice: Any
    operator_type: str | None = None
    belief: dict[str, Any] | None = None


class Chooser(Protocol):
    def choose(self, view: RoundView) -> RoundChoice | None: ...


def _choice(view: RoundView, decision, robot_action: str, operator_action: str, learned=None):
    return Choice(view.matrix, decision, robot_action, operator_action, learned)


class StrategyChooser:
    """The autonomous robot's strategy against an operator, for the rounds of one trial."""

    def __init__(self, strategy: Strategy, operator: Operator):
        self.strategy, self.operator = strategy, operator

    def choose(self, view: RoundView) -> RoundChoice:
        tell = getattr(self.strategy, "tell", None)
        if tell is not None:  # the ceiling strategy is told the operator's true type of this round
            tell(self.operator.type_at(view.round))
        decision = self.strategy.decide(view)
        operator_action = self.operator.act(view)
        learned = self.strategy.observe(view, operator_action)
        choice = _choice(view, decision, ACTIONS[int(decision.action_index)], operator_action,
                         getattr(self.strategy, "learned", None))
        return RoundChoice(choice, self.operator.type_at(view.round), learned or None)


def make_chooser(strategy: str, operator: str, convention: str = "kelley",
                 seed: np.random.SeedSequence | None = None, stdin=None, stdout=None,
                 ask=None, learned=None, prior=None, mapping=None) -> StrategyChooser:
    """The chooser of a trial: strategy and operator by name, the operator's seed a child of the trial's,
    `ask` the operator's console (for the web operators), `learned` the robot's learned situation
    (`learned_choice.LearnedSituation`; None: Figure 1), `prior` partner_model's starting belief about
    the operator ({type: probability}; None: uniform), `mapping` strategy f_delta's DeltaMapping."""
    return StrategyChooser(make_strategy(strategy, convention, learned, prior, mapping),
                           make_operator(operator, OperatorContext(seed, stdin, stdout, ask)))


class ExternalChooser:
    """Actions submitted from outside (an agent), one pair per round; `operator` (when given) chooses the
    teleoperated robot's action itself, so only the autonomous robot's comes from outside."""

    def __init__(self, operator: Operator | None = None):
        self.operator = operator
        self._pending: tuple[str, str | None] | None = None

    def submit(self, robot_action: str, operator_action: str | None = None) -> None:
        """The actions of the round now waiting ("cleanup" | "rescue"; the operator's only without an
        `operator`)."""
        for who, action in (("robot", robot_action), ("operator", operator_action)):
            if action is not None and action not in ACTIONS:
                raise UsageError(f"unknown {who} action {action!r}; known: {', '.join(ACTIONS)}")
        if (operator_action is None) != (self.operator is not None):
            raise UsageError("submit the operator's action exactly when no scripted operator chooses it")
        self._pending = (robot_action, operator_action)

    def choose(self, view: RoundView) -> RoundChoice | None:
        if self._pending is None:
            return None
        robot_action, operator_action = self._pending
        self._pending = None
        operator_type = None
        if self.operator is not None:
            operator_action = self.operator.act(view)
            operator_type = self.operator.type_at(view.round)
        return RoundChoice(_choice(view, None, robot_action, str(operator_action)), operator_type)
