"""How the autonomous robot chooses its action in each round: its strategies, by name.

    max_own ... min_risk   a fixed transformation (the paper's controls)
    situation              the paper's Figure 5 process: location -> transformation -> the effective
                           matrix's greatest cell (which presumes the partner acts so as to give it)
    partner_model          the same situation analysis, but the robot responds to what the partner is
                           predicted to do: a Bayesian posterior over the nine partner types
                           (`sitrobot.situation.partner`), carried from round to round, gives the
                           partner's action distribution P, and the robot takes the row of greatest
                           expected effective outcome sum_j P(j) E[i, j]; after the round it observes
                           the partner's action and updates the posterior

A strategy object lives for one trial (its rounds); `observe` returns what it learned, as JSON.

    >>> from sitrobot.interaction.view import round_view
    >>> robot = make_strategy("partner_model")
    >>> view = round_view(1, "dependent", victims=5, hazards=4)
    >>> make_strategy("situation").decide(view).action_label  # max_joint: 1.5 V > 1.5 H
    'rescue'
    >>> robot.decide(view).action_label  # but 6 of the 9 partner types would clean up here
    'cleanup'
    >>> learned = robot.observe(view, "rescue")
    >>> robot.decide(view).action_label  # this partner rescued: rescuing together now pays best
    'rescue'
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Protocol, runtime_checkable

from sitrobot.errors import UsageError
from sitrobot.interaction.view import RoundView, action_index
from sitrobot.situation import ACTIONS, TRANSFORMATION_NAMES, Decision, PartnerBelief, decide
from sitrobot.situation.partner import DEFAULT_EPSILON

STRATEGY_NAMES: tuple[str, ...] = ("situation", "partner_model", *TRANSFORMATION_NAMES)


@runtime_checkable
class Strategy(Protocol):
    """The autonomous robot's decider."""

    name: str

    def decide(self, view: RoundView) -> Decision:
        """The situation module's Decision for this round; its action is the robot's."""
        ...

    def observe(self, view: RoundView, operator_action: str) -> dict[str, Any]:
        """Learn from the operator's action in this round; returns what was learned (JSON, {} if nothing)."""
        ...


# Equally good robot actions go to the one best against the operator's predicted max_own action
# (sitrobot.situation.ties), as in the physical trials.
TIE = "partner"


class TransformationStrategy:
    """A fixed transformation (`name`), or the Figure 5 process when `name` is "situation"."""

    def __init__(self, name: str):
        self.name = name

    def decide(self, view: RoundView) -> Decision:
        fixed = None if self.name == "situation" else self.name
        return decide(view.matrix, convention=view.convention, transformation=fixed, tie=TIE)

    def observe(self, view: RoundView, operator_action: str) -> dict[str, Any]:
        return {}


class PartnerModelStrategy:
    """Situation analysis with a best response to the partner's predicted action distribution."""

    name = "partner_model"

    def __init__(self, epsilon: float = DEFAULT_EPSILON, convention: str = "kelley"):
        self.belief = PartnerBelief(epsilon=epsilon, convention=convention)
        self._prior: dict[str, float] = {}
        self._predicted: dict[str, float] = {}

    def decide(self, view: RoundView) -> Decision:
        self.belief.convention = view.convention
        decision = decide(view.matrix, convention=view.convention, tie=TIE)
        self._prior = self.belief.posterior()
        self._predicted = dict(zip(view.matrix.human_actions,
                                   self.belief.action_distribution(view.matrix).tolist(), strict=True))
        row = self.belief.best_response(view.matrix, decision.effective)
        return replace(decision, action_index=row, action_label=view.matrix.robot_actions[row])

    def observe(self, view: RoundView, operator_action: str) -> dict[str, Any]:
        self.belief.observe(view.matrix, action_index(operator_action))
        return {"prior": self._prior, "predicted_operator": self._predicted,
                "posterior": self.belief.posterior()}


def check_strategy(name: object) -> str:
    """`name` if it names a strategy, else a UsageError listing the known ones."""
    if name not in STRATEGY_NAMES:
        raise UsageError(f"unknown strategy {name!r}; known: {', '.join(STRATEGY_NAMES)}")
    return str(name)


def make_strategy(name: str, convention: str = "kelley") -> Strategy:
    """A fresh strategy object for one trial."""
    check_strategy(name)
    if name == "partner_model":
        return PartnerModelStrategy(convention=convention)
    return TransformationStrategy(name)


__all__ = ["ACTIONS", "STRATEGY_NAMES", "PartnerModelStrategy", "Strategy", "TransformationStrategy",
           "check_strategy", "make_strategy"]
