"""SituationController: situation analysis choosing among a user's behaviours, in anyone's task.

The user supplies

* ``situation(state) -> OutcomeMatrix``: the social situation the robot is in, read from the task's
  state (``reads="physics"``: the dm_control Physics; ``reads="observation"``: the timestep's
  observation, the agent's own dict in a multi-agent task);
* one behaviour per robot action (a row of the matrix): ``behaviour(state) -> action``, a callable
  producing the environment's action (the same ``state`` the situation function reads);
* optionally a mapping (area -> transformation), a fixed transformation, a convention, hooks.

At most every ``period_s`` seconds of simulated time the controller asks the situation function for a
matrix, runs the paper's Figure 5 process on it (`sitrobot.situation.decide`) and switches to the
behaviour of the chosen action; between decisions it keeps running the chosen behaviour. A decision is
cached by simulated time, so the environment wrapper and the composer observables asking at the same
instant see one decision. The controller itself imports no MuJoCo: it needs only ``physics.time()``.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.situation import (
    DEFAULT_MAPPING,
    TIE_RULES,
    OutcomeMatrix,
    decide,
    get_convention,
    get_transformation,
)

Behaviour = Callable[[Any], Any]
SituationFunction = Callable[[Any], OutcomeMatrix]
DecisionHook = Callable[["DecisionRecord"], None]

READS = ("physics", "observation")
# Decisions at most this much earlier than due still count as due: control times are sums of floats.
_TIME_TOLERANCE_S = 1e-9


@dataclass(frozen=True)
class DecisionRecord:
    """One decision of a SituationController.

    time_s: simulated time of the state the decision was made on [s]; index: 0, 1, ... within the
    episode; matrix: what the situation function returned; decision: the `sitrobot.situation.Decision`
    (location, area, transformation, effective matrix, action); behaviour: the name of the behaviour
    now running (the chosen robot action's label).
    """

    time_s: float
    index: int
    matrix: OutcomeMatrix
    decision: Any
    behaviour: str

    @property
    def location(self) -> Any:
        return self.decision.location

    @property
    def area(self) -> str:
        return self.decision.area

    @property
    def transformation(self) -> str:
        return self.decision.transformation

    @property
    def action_index(self) -> int:
        return int(self.decision.action_index)

    def location_tuple(self) -> tuple[float | None, ...]:
        """(alpha_robot, alpha_human, beta, gamma, gamma_star, delta); None where a value is 0/0."""
        return tuple(self.decision.location.as_tuple())

    def to_dict(self) -> dict[str, Any]:
        return {"time_s": self.time_s, "index": self.index, "area": self.area,
                "transformation": self.transformation, "action_index": self.action_index,
                "behaviour": self.behaviour, "location": self.decision.location.to_dict(),
                "matrix": self.matrix.to_dict()}


def _behaviour_name(behaviour: Behaviour, index: int) -> str:
    return getattr(behaviour, "__name__", None) or f"behaviour {index}"


class SituationController:
    """Chooses which of the user's behaviours runs, by situation analysis, at a chosen rate.

    Args:
        situation: ``situation(state) -> OutcomeMatrix`` (robot = rows, partner = columns).
        behaviours: one callable per robot action: a sequence (behaviour i runs robot action i) or a
            mapping from the matrix's robot action labels to callables.
        reads: what `situation` and the behaviours receive: ``"physics"`` or ``"observation"``.
        period_s: simulated time between decisions [s]; 0 decides at every control step.
        mapping: a `sitrobot.situation.Mapping` (area -> transformation); None: the paper's.
        transformation: a fixed transformation name instead of the mapping (a control strategy); giving
            both is refused, as the mapping would never be used.
        convention: the analysis' orientation, ``"kelley"`` (default) or ``"paper"``.
        tie: how equally good robot actions are told apart (`sitrobot.situation.ties`): ``"partner"``
            (default: among the tied actions, the one best against the partner's predicted action, its
            max_own on the matrix; then the first) or ``"first"`` (the lowest row, as in the paper).
        on_decision: hooks called with each new `DecisionRecord`, i.e. once every `period_s`.
        seed: None (default): actions still tied after the tie rule go to the first; a seed: they are
            broken at random from `numpy.random.SeedSequence(seed)` (re-seeded every episode's reset).
        name: how errors and summaries name this controller (e.g. the player it drives).
    """

    def __init__(
        self,
        situation: SituationFunction,
        behaviours: Sequence[Behaviour] | Mapping[str, Behaviour],
        *,
        reads: Literal["physics", "observation"] = "physics",
        period_s: float = 0.0,
        mapping: Any = None,
        transformation: str | None = None,
        convention: str = "kelley",
        tie: str = "partner",
        on_decision: DecisionHook | Sequence[DecisionHook] = (),
        seed: int | np.random.SeedSequence | None = None,
        name: str = "controller",
    ) -> None:
        if not callable(situation):
            raise UsageError(f"{name}: situation must be a callable state -> OutcomeMatrix, "
                             f"got {type(situation).__name__}")
        if reads not in READS:
            raise UsageError(f"{name}: reads must be one of {', '.join(READS)}; got {reads!r}")
        number = isinstance(period_s, (int, float)) and not isinstance(period_s, bool)
        if not number or not math.isfinite(period_s) or period_s < 0:
            raise UsageError(f"{name}: period_s must be a finite number of seconds >= 0, got {period_s!r}")
        if mapping is not None and not (callable(getattr(mapping, "area", None))
                                        and callable(getattr(mapping, "transformation", None))):
            raise UsageError(f"{name}: mapping must be a sitrobot.situation.Mapping (or have area(location) "
                             f"and transformation(area) methods), got {type(mapping).__name__}")
        if mapping is not None and transformation is not None:
            raise UsageError(f"{name}: give mapping= or transformation=, not both (a fixed transformation "
                             "never uses the mapping)")
        if not isinstance(tie, str) or tie not in TIE_RULES:
            raise UsageError(f"{name}: unknown tie rule {tie!r}; known: {', '.join(TIE_RULES)}")
        try:  # fail at construction, naming the known ones, not at the first decision
            get_convention(convention)
            if transformation is not None:
                get_transformation(transformation)
        except ValueError as error:
            raise UsageError(f"{name}: {error}") from None
        self.name = name
        self.situation = situation
        self.reads = reads
        self.period_s = float(period_s)
        self.mapping = mapping
        self.transformation = transformation
        self.convention = convention
        self.tie = tie
        self._labels, self._behaviours = self._check_behaviours(behaviours)
        hooks = [on_decision] if callable(on_decision) else list(on_decision)
        for hook in hooks:
            if not callable(hook):
                raise UsageError(f"{name}: on_decision hooks must be callables, got {type(hook).__name__}")
        self._hooks: list[DecisionHook] = hooks
        if seed is None or isinstance(seed, np.random.SeedSequence):
            self._seed = seed
        else:
            self._seed = np.random.SeedSequence(seed)
        self._bounds: _Bounds | None = None
        self.totals = _Totals()
        self.reset()

    # -- set-up ------------------------------------------------------------------------------------
    def _check_behaviours(self, behaviours: Any) -> tuple[tuple[str, ...] | None, tuple[Behaviour, ...]]:
        if isinstance(behaviours, Mapping):
            labels, callables = tuple(str(k) for k in behaviours), tuple(behaviours.values())
        elif isinstance(behaviours, Sequence) and not isinstance(behaviours, (str, bytes)):
            labels, callables = None, tuple(behaviours)
        else:
            raise UsageError(f"{self.name}: behaviours must be a list of callables (one per robot action) "
                             f"or a dict label -> callable, got {type(behaviours).__name__}")
        if not callables:
            raise UsageError(f"{self.name}: no behaviours given; give one per robot action")
        for index, behaviour in enumerate(callables):
            if not callable(behaviour):
                which = repr(labels[index]) if labels else str(index)
                raise UsageError(f"{self.name}: behaviour {which} is not callable "
                                 f"({type(behaviour).__name__})")
        return labels, callables

    def add_hook(self, hook: DecisionHook) -> None:
        """Call `hook(record)` on every new decision from now on."""
        if not callable(hook):
            raise UsageError(f"{self.name}: a hook must be callable, got {type(hook).__name__}")
        self._hooks.append(hook)

    def bind_action_spec(self, spec: Any) -> None:
        """Check every behaviour's action against `spec` (a dm_env Array / BoundedArray) from now on."""
        self._bounds = None if spec is None else _Bounds.of(spec)

    def check_behaviours(self, state: Any) -> None:
        """Run every behaviour once on `state` and check its action (shape, finite, within the bound
        action spec), so that a broken behaviour fails at the episode's start even if situation analysis
        never chooses it. SituationWrapper calls this at each reset; behaviours should therefore not
        count on being called only when chosen."""
        for index, behaviour in enumerate(self._behaviours):
            label = self._labels[index] if self._labels is not None else str(index)
            self._check_action(behaviour(state), behaviour, index, label)

    def reset(self) -> None:
        """Forget the episode's decisions: the next call decides at once (call at each episode start).

        When the environment itself started the episode (`observe_decisions` resets the controller at
        each episode start) and the only decision since is the one on the episode's first state, with
        no time gone by, this keeps that decision: deciding again would count, and report to the hooks,
        the same first decision twice.
        """
        current = getattr(self, "_current", None)
        if (getattr(self, "_started_by_environment", False) and current is not None and self._index == 1
                and self._last_s <= current.time_s + _TIME_TOLERANCE_S):
            return
        self._restart()
        self._started_by_environment = False

    def start_episode(self) -> None:
        """Reset at an episode start signalled by the environment (observe_decisions' hook)."""
        self._restart()
        self._started_by_environment = True

    def _restart(self) -> None:
        self._current: DecisionRecord | None = None
        self._due_s = -math.inf
        self._last_s = -math.inf  # latest simulated time asked about [s]
        self._index = 0
        # one child of the seed per episode, so an episode's ties never depend on the episodes before
        self._rng = None if self._seed is None else np.random.default_rng(self._seed.spawn(1)[0])

    # -- deciding ----------------------------------------------------------------------------------
    @property
    def current(self) -> DecisionRecord | None:
        """The decision in force (None before the episode's first one)."""
        return self._current

    def decision(self, time_s: float, state: Any) -> DecisionRecord:
        """The decision in force at simulated time `time_s` [s]; decides on `state` when one is due."""
        if time_s < self._last_s - _TIME_TOLERANCE_S:
            raise UsageError(f"{self.name}: simulated time went back from {self._last_s:g} s to "
                             f"{time_s:g} s; call reset() at the start of each episode")
        self._last_s = max(self._last_s, float(time_s))
        current = self._current
        if current is not None and (abs(time_s - current.time_s) <= _TIME_TOLERANCE_S
                                    or time_s < self._due_s - _TIME_TOLERANCE_S):
            return current
        return self._decide(time_s, state)

    def _decide(self, time_s: float, state: Any) -> DecisionRecord:
        matrix = self.situation(state)
        if not isinstance(matrix, OutcomeMatrix):
            raise UsageError(f"{self.name}: the situation function returned {type(matrix).__name__}, "
                             "expected a sitrobot.situation.OutcomeMatrix")
        index = self._behaviour_index_table(matrix)
        decision = decide(matrix, convention=self.convention, mapping=self.mapping or DEFAULT_MAPPING,
                          transformation=self.transformation, rng=self._rng, tie=self.tie)
        row = int(decision.action_index)
        record = DecisionRecord(time_s=float(time_s), index=self._index, matrix=matrix, decision=decision,
                                behaviour=self._name_of(index[row], matrix.robot_actions[row]))
        self._current = record
        self._index += 1
        self._due_s = float(time_s) + self.period_s
        self.totals.add(record)
        for hook in self._hooks:
            hook(record)
        return record

    def _behaviour_index_table(self, matrix: OutcomeMatrix) -> tuple[int, ...]:
        """For each robot action (row) of `matrix`, the index of the behaviour that performs it."""
        n = matrix.shape[0]
        if self._labels is None:
            if n != len(self._behaviours):
                raise UsageError(f"{self.name}: the situation function's matrix has {n} robot actions "
                                 f"({', '.join(matrix.robot_actions)}) but {len(self._behaviours)} "
                                 "behaviours were given; give one behaviour per robot action")
            return tuple(range(n))
        missing = [label for label in matrix.robot_actions if label not in self._labels]
        if missing:
            raise UsageError(f"{self.name}: no behaviour for robot action(s) {', '.join(map(repr, missing))} "
                             f"of the situation function's matrix; behaviours given for: "
                             f"{', '.join(self._labels)}")
        return tuple(self._labels.index(label) for label in matrix.robot_actions)

    def _name_of(self, behaviour_index: int, label: str) -> str:
        if self._labels is not None:
            return self._labels[behaviour_index]
        return label

    # -- acting ------------------------------------------------------------------------------------
    def act(self, time_s: float, state: Any) -> np.ndarray:
        """The action of the behaviour in force at `time_s` [s] (deciding first when one is due)."""
        record = self.decision(time_s, state)
        table = self._behaviour_index_table(record.matrix)
        behaviour_index = table[record.action_index]
        behaviour = self._behaviours[behaviour_index]
        return self._check_action(behaviour(state), behaviour, behaviour_index, record.behaviour)

    def _check_action(self, action: Any, behaviour: Behaviour, index: int, label: str) -> np.ndarray:
        def who() -> str:  # built only when an error is raised: this runs every control step
            return f"{self.name}: behaviour {label!r} ({_behaviour_name(behaviour, index)})"

        try:
            array = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise UsageError(f"{who()} returned {type(action).__name__}, not an array of numbers") from None
        bounds = self._bounds
        if bounds is not None and array.shape != bounds.shape:
            raise UsageError(f"{who()} returned an action of shape {array.shape}, but the environment's "
                             f"action spec has shape {bounds.shape}")
        if not np.isfinite(array).all():
            raise UsageError(f"{who()} returned a non-finite action: {array.tolist()}")
        if bounds is None:
            return array
        if bounds.low is not None and bounds.high is not None and (
                (array < bounds.low).any() or (array > bounds.high).any()):
            outside = (array < bounds.low) | (array > bounds.high)
            k = int(np.flatnonzero(outside)[0])
            low, high = bounds.low.flat[k], bounds.high.flat[k]
            raise UsageError(f"{who()} returned an action outside the action spec's bounds: element {k} "
                             f"is {array.flat[k]:g}, allowed [{low:g}, {high:g}]")
        return array.astype(bounds.dtype, copy=False)


@dataclass(frozen=True)
class _Bounds:
    """An action spec's shape, dtype and (for a BoundedArray) limits, broadcast once at binding."""

    shape: tuple[int, ...]
    dtype: Any
    low: np.ndarray | None
    high: np.ndarray | None

    @classmethod
    def of(cls, spec: Any) -> _Bounds:
        shape = tuple(spec.shape)
        low: np.ndarray | None
        high: np.ndarray | None
        if hasattr(spec, "minimum"):
            low = np.broadcast_to(np.asarray(spec.minimum, dtype=np.float64), shape)
            high = np.broadcast_to(np.asarray(spec.maximum, dtype=np.float64), shape)
        else:
            low = high = None
        return cls(shape, getattr(spec, "dtype", np.float64), low, high)


class _Totals:
    """Counts over every decision the controller made (all episodes): for summaries."""

    def __init__(self) -> None:
        self.decisions = 0
        self.areas: Counter[str] = Counter()
        self.transformations: Counter[str] = Counter()
        self.behaviours: Counter[str] = Counter()

    def add(self, record: DecisionRecord) -> None:
        self.decisions += 1
        self.areas[record.area] += 1
        self.transformations[record.transformation] += 1
        self.behaviours[record.behaviour] += 1

    def to_dict(self) -> dict[str, Any]:
        return {"decisions": self.decisions, "areas": dict(sorted(self.areas.items())),
                "transformations": dict(sorted(self.transformations.items())),
                "behaviours": dict(sorted(self.behaviours.items()))}
