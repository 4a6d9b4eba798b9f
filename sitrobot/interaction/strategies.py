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
    cleanup, rescue        scripted: takes that action in every round; the situation analysis is still
                           made and reported (the learning trials of `sitrobot experiment learn`)
    learned                (not named: `situation = "learned"` of a trial) any of the above deciding
                           from a learned outcome matrix and its uncertainty (`LearnedStrategy`)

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

from collections.abc import Mapping
from dataclasses import replace
from typing import Any, Protocol, runtime_checkable

from sitrobot.errors import UsageError
from sitrobot.interaction.view import RoundView, action_index
from sitrobot.situation import ACTIONS, TRANSFORMATION_NAMES, Decision, PartnerBelief, decide
from sitrobot.situation.partner import DEFAULT_EPSILON

STRATEGY_NAMES: tuple[str, ...] = ("situation", "partner_model", *TRANSFORMATION_NAMES, *ACTIONS)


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


class ScriptedStrategy:
    """Takes `action` in every round; its Decision is still the Figure 5 process's (reported as the
    robot's analysis), with the scripted action."""

    def __init__(self, action: str):
        self.name = action

    def decide(self, view: RoundView) -> Decision:
        decision = decide(view.matrix, convention=view.convention, tie=TIE)
        return _with_action(decision, view, self.name)

    def observe(self, view: RoundView, operator_action: str) -> dict[str, Any]:
        return {}


def _with_action(decision: Decision, view: RoundView, action: str) -> Decision:
    row = action_index(action)
    return replace(decision, action_index=row, action_label=view.matrix.robot_actions[row])


class LearnedStrategy:
    """Strategy `name` deciding from a learned outcome matrix (a `learned_choice.LearnedSituation` of the
    task) instead of Figure 1: `learned` holds what it believed in the last round decided (the result's
    `learned` part). A scripted action keeps its action, the learned analysis reported."""

    def __init__(self, name: str, situation: Any):
        if name == "partner_model":
            raise UsageError("strategy 'partner_model' cannot decide from a learned situation")
        self.name, self.situation = name, situation
        self.learned: Any = None

    def decide(self, view: RoundView) -> Decision:
        self.learned = self.situation.decide(view.condition, view.victims, view.hazards, self.name,
                                             view.convention)
        decision = self.learned.decision
        return _with_action(decision, view, self.name) if self.name in ACTIONS else decision

    def observe(self, view: RoundView, operator_action: str) -> dict[str, Any]:
        return {}


class PartnerModelStrategy:
    """Situation analysis with a best response to the partner's predicted action distribution."""

    name = "partner_model"

    def __init__(self, epsilon: float = DEFAULT_EPSILON, convention: str = "kelley",
                 prior: Mapping[str, float] | None = None):
        self.belief = PartnerBelief(epsilon=epsilon, convention=convention, prior=prior)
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


def make_strategy(name: str, convention: str = "kelley", learned: Any = None,
                  prior: Mapping[str, float] | None = None) -> Strategy:
    """A fresh strategy object for one trial; `learned` (a `learned_choice.LearnedSituation`) makes it
    decide from that learned matrix; `prior` is partner_model's belief about the operator to start from
    (None: uniform), and only partner_model takes one."""
    check_strategy(name)
    if prior is not None and name != "partner_model":
        raise UsageError(f"only strategy 'partner_model' starts from a prior over operator types, "
                         f"not {name!r}")
    if learned is not None:
        return LearnedStrategy(name, learned)
    if name in ACTIONS:
        return ScriptedStrategy(name)
    if name == "partner_model":
        return PartnerModelStrategy(convention=convention, prior=prior)
    return TransformationStrategy(name)


__all__ = ["ACTIONS", "STRATEGY_NAMES", "LearnedStrategy", "PartnerModelStrategy", "ScriptedStrategy",
           "Strategy", "TransformationStrategy", "check_strategy", "make_strategy"]
