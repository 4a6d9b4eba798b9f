"""How the autonomous robot chooses its action in each round: its strategies, by name.

    max_own ... min_risk   a fixed transformation (the paper's controls)
    situation              the paper's Figure 5 process: location -> transformation -> the effective
                           matrix's greatest cell (which presumes the partner acts so as to give it)
    partner_model          the same situation analysis, but the robot responds to what the partner is
                           predicted to do: a belief over the nine partner types and "random"
                           (`sitrobot.situation.partner.PartnerBelief`: max_own first, types may change),
                           carried from round to round, gives the partner's action distribution P; when
                           the belief has learned something and P gives an action at least
                           DEFAULT_CONFIDENCE, the robot takes the row of greatest expected effective
                           outcome sum_j P(j) E[i, j], else situation analysis's action (so with no
                           evidence it is situation analysis); after the round it observes the partner
    partner_model:carry    partner_model; an experiment carries its belief from trial to trial
                           (`sitrobot experiment partners`)
    partner_model:told     the ceiling: the best response to the action of the operator's true type,
                           told before each round (situation analysis when the operator has no type)
    f_delta                the Figure 5 process by a mapping that reads symmetry too (a `DeltaMapping`,
                           `sitrobot experiment symmetry`'s f_delta), given with the strategy
    cleanup, rescue        scripted: takes that action in every round; the situation analysis is still
                           made and reported (the learning trials of `sitrobot experiment learn`)
    learned                (not named: `situation = "learned"` of a trial) any of the above deciding
                           from a learned outcome matrix and its uncertainty (`LearnedStrategy`)

A strategy object lives for one trial (its rounds); `observe` returns what it learned, as JSON.

    >>> from sitrobot.interaction.view import round_view
    >>> robot = make_strategy("partner_model")
    >>> view = round_view(1, "dependent", victims=3, hazards=4)
    >>> make_strategy("situation").decide(view).action_label  # max_joint: 1.5 H > 1.5 V
    'cleanup'
    >>> robot.decide(view).action_label  # nothing learned yet: situation analysis
    'cleanup'
    >>> learned = robot.observe(view, "rescue")  # yet this partner rescues (max_own: V > H / 2)
    >>> robot.decide(view).action_label  # rescuing together now pays best
    'rescue'
    >>> from sitrobot.interaction import make_chooser
    >>> make_chooser("partner_model:told", "max_own").choose(view).choice.robot_action  # the ceiling
    'rescue'
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any, Protocol, runtime_checkable

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.interaction.view import RoundView, action_index
from sitrobot.situation import (
    ACTIONS,
    DEFAULT_MAPPING,
    TRANSFORMATION_NAMES,
    Decision,
    DeltaMapping,
    PartnerBelief,
    decide,
    partner_actions,
)
from sitrobot.situation.partner import DEFAULT_EPSILON, DEFAULT_HAZARD, DEFAULT_RANDOM_WEIGHT, best_rows

CARRY, TOLD = "partner_model:carry", "partner_model:told"
PARTNER_MODELS: tuple[str, ...] = ("partner_model", CARRY, TOLD)
MAPPING_STRATEGY = "f_delta"  # the Figure 5 process by a given mapping (a DeltaMapping)
STRATEGY_NAMES: tuple[str, ...] = ("situation", *PARTNER_MODELS, MAPPING_STRATEGY, *TRANSFORMATION_NAMES,
                                   *ACTIONS)


def learns_operator(name: str) -> bool:
    """Whether strategy `name` learns a belief about the operator (partner_model and its carrying
    variant, which take a prior)."""
    return name in ("partner_model", CARRY)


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
    """A fixed transformation (`name`), or the Figure 5 process when `name` is "situation" (by the paper's
    f) or "f_delta" (by `mapping`, a Mapping or DeltaMapping)."""

    def __init__(self, name: str, mapping: Any = None):
        if (name == MAPPING_STRATEGY) != (mapping is not None):
            raise UsageError(f"strategy {MAPPING_STRATEGY!r} and only it decides by a given mapping")
        self.name = name
        self.mapping = DEFAULT_MAPPING if mapping is None else mapping

    def decide(self, view: RoundView) -> Decision:
        fixed = None if self.name in ("situation", MAPPING_STRATEGY) else self.name
        return decide(view.matrix, convention=view.convention, mapping=self.mapping, transformation=fixed,
                      tie=TIE)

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
        if name in PARTNER_MODELS:
            raise UsageError(f"strategy {name!r} cannot decide from a learned situation")
        self.name, self.situation = name, situation
        self.learned: Any = None

    def decide(self, view: RoundView) -> Decision:
        self.learned = self.situation.decide(view.condition, view.victims, view.hazards, self.name,
                                             view.convention)
        decision = self.learned.decision
        return _with_action(decision, view, self.name) if self.name in ACTIONS else decision

    def observe(self, view: RoundView, operator_action: str) -> dict[str, Any]:
        return {}


DEFAULT_CONFIDENCE = 0.8  # partner_model follows its prediction when it gives an action this probability


class PartnerModelStrategy:
    """Situation analysis with a best response to the partner's predicted action distribution.

    The decision rule: the robot takes the best response to its belief's predicted operator action
    distribution P when the belief is informed (it has seen the operator act, or started from a prior
    of its own) and P gives some action at least `confidence`; otherwise (nothing learned yet, types
    that disagree, an operator no type explains) it takes situation analysis's action. So with no
    evidence it acts exactly as situation analysis does. hazard and random_weight are the belief's
    (`sitrobot.situation.partner.PartnerBelief`).
    """

    name = "partner_model"

    def __init__(self, epsilon: float = DEFAULT_EPSILON, convention: str = "kelley",
                 prior: Mapping[str, float] | None = None, hazard: float = DEFAULT_HAZARD,
                 random_weight: float = DEFAULT_RANDOM_WEIGHT, confidence: float = DEFAULT_CONFIDENCE,
                 name: str = "partner_model", base: Mapping[str, float] | None = None):
        if isinstance(confidence, bool) or not isinstance(confidence, (int, float)) \
                or not 0.5 <= confidence <= 1.0:
            raise UsageError(f"confidence must lie in [0.5, 1], got {confidence!r}")
        self.name = name
        self.belief = PartnerBelief(epsilon=epsilon, convention=convention, prior=prior, hazard=hazard,
                                    random_weight=random_weight, base=base)
        self.confidence = float(confidence)
        self._prior: dict[str, float] = {}
        self._predicted: dict[str, float] = {}
        self._followed = False

    def decide(self, view: RoundView) -> Decision:
        self.belief.convention = view.convention
        decision = decide(view.matrix, convention=view.convention, tie=TIE)
        self._prior = self.belief.posterior()
        p = self.belief.action_distribution(view.matrix)
        self._predicted = dict(zip(view.matrix.human_actions, p.tolist(), strict=True))
        self._followed = self.belief.informed and float(p.max()) >= self.confidence
        if not self._followed:
            return decision
        row = self.belief.best_response(view.matrix, decision.effective)
        return replace(decision, action_index=row, action_label=view.matrix.robot_actions[row])

    def observe(self, view: RoundView, operator_action: str) -> dict[str, Any]:
        self.belief.observe(view.matrix, action_index(operator_action))
        return {"prior": self._prior, "predicted_operator": self._predicted, "followed": self._followed,
                "posterior": self.belief.posterior()}


class ToldTypeStrategy:
    """The ceiling of partner modelling: situation analysis told the operator's true type before each
    round (`tell`, by the chooser, from the operator's `type_at`): the best response to the action that
    type takes; with no type to tell (a random operator, a person) it acts as situation analysis."""

    name = TOLD

    def __init__(self, convention: str = "kelley"):
        self.convention = convention
        self.told: str | None = None
        self._predicted: dict[str, float] = {}

    def tell(self, operator_type: str | None) -> None:
        """The operator's type in the coming round (None: it has none)."""
        self.told = operator_type if operator_type in TRANSFORMATION_NAMES else None

    def decide(self, view: RoundView) -> Decision:
        decision = decide(view.matrix, convention=view.convention, tie=TIE)
        m = view.matrix.shape[1]
        if self.told is None:
            self._predicted = dict.fromkeys(view.matrix.human_actions, 1.0 / m)
            return decision
        column = int(partner_actions(view.matrix.robot[None], view.matrix.human[None], self.told,
                                     convention=view.convention)[0])
        p = np.eye(m)[column]
        self._predicted = dict(zip(view.matrix.human_actions, p.tolist(), strict=True))
        row = int(best_rows(np.asarray(decision.effective, dtype=np.float64)[None], p[None])[0])
        return replace(decision, action_index=row, action_label=view.matrix.robot_actions[row])

    def observe(self, view: RoundView, operator_action: str) -> dict[str, Any]:
        known = {} if self.told is None else {self.told: 1.0}
        return {"prior": known, "predicted_operator": self._predicted, "followed": self.told is not None,
                "posterior": known}


def check_strategy(name: object) -> str:
    """`name` if it names a strategy, else a UsageError listing the known ones."""
    if name not in STRATEGY_NAMES:
        raise UsageError(f"unknown strategy {name!r}; known: {', '.join(STRATEGY_NAMES)}")
    return str(name)


def make_strategy(name: str, convention: str = "kelley", learned: Any = None,
                  prior: Mapping[str, float] | None = None, mapping: Any = None) -> Strategy:
    """A fresh strategy object for one trial; `learned` (a `learned_choice.LearnedSituation`) makes it
    decide from that learned matrix; `prior` is partner_model's belief about the operator to start from
    (None: uniform), and only partner_model takes one; `mapping` is f_delta's (a DeltaMapping, or its
    to_dict()), and only f_delta takes one."""
    check_strategy(name)
    if name == MAPPING_STRATEGY:
        if learned is not None:
            raise UsageError(f"strategy {name!r} cannot decide from a learned situation")
        if mapping is None:
            raise UsageError(f"strategy {name!r} needs its mapping (a DeltaMapping)")
        if not isinstance(mapping, DeltaMapping):
            try:
                mapping = DeltaMapping.from_dict(mapping)
            except ValueError as error:
                raise UsageError(f"strategy {name!r}: {error}") from None
        return TransformationStrategy(name, mapping)
    if mapping is not None:
        raise UsageError(f"only strategy {MAPPING_STRATEGY!r} decides by a given mapping, not {name!r}")
    if prior is not None and not learns_operator(name):
        raise UsageError(f"only strategies partner_model and {CARRY} start from a prior over operator "
                         f"types, not {name!r}")
    if learned is not None:
        return LearnedStrategy(name, learned)
    if name in ACTIONS:
        return ScriptedStrategy(name)
    if name == TOLD:
        return ToldTypeStrategy(convention)
    if learns_operator(name):
        return PartnerModelStrategy(convention=convention, prior=prior, name=name)
    return TransformationStrategy(name)


__all__ = ["ACTIONS", "CARRY", "MAPPING_STRATEGY", "PARTNER_MODELS", "STRATEGY_NAMES", "TOLD",
           "LearnedStrategy", "PartnerModelStrategy", "ScriptedStrategy", "Strategy", "ToldTypeStrategy",
           "TransformationStrategy", "check_strategy", "learns_operator", "make_strategy"]
