"""Who teleoperates the second robot: operator types, named by a spec string, made through a registry.

    max_own ... min_risk   any of the nine transformations: in every round the operator takes the action
                           that transformation gives it on its own view of the Figure 1 matrix (the
                           paper's static human strategy is max_own)
    random                 cleanup or rescue with probability 1/2 each round (seeded by the trial)
    cleanup, rescue        scripted: takes that action in every round whatever the situation (the
                           learning trials of `sitrobot experiment learn` explore every action pair so)
    switch:A,B,K           type A (a transformation or random) up to round K - 1, type B from round K
    prompt                 a person types the action on standard input each round
    web, web-drive         a person answers at the operator's console (sitrobot.console), through the
                           context's `ask`; no answer in time means max_own

Another front end (a game pad...) adds its own kind with `register_operator`: a kind checks its argument
without building anything (so configurations can be validated when they are made, in any process) and
builds the operator inside the process that runs the trial.

    >>> from sitrobot.interaction.view import round_view
    >>> operator = make_operator("switch:max_own,max_other,2")
    >>> view = round_view(1, "dependent", victims=4, hazards=2)
    >>> operator.act(view), operator.type_at(1), operator.type_at(2)
    ('rescue', 'max_own', 'max_other')
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol, TextIO, runtime_checkable

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.interaction.view import RoundView
from sitrobot.situation import ACTIONS, TRANSFORMATION_NAMES, decide


@runtime_checkable
class Operator(Protocol):
    """The teleoperated robot's decider: one action per round."""

    spec: str

    def act(self, view: RoundView) -> str:
        """The operator's action in this round: "cleanup" or "rescue"."""
        ...

    def type_at(self, round: int) -> str | None:
        """The transformation the operator acts by in `round` (None when it acts by none: random, a
        person)."""
        ...


@dataclass(frozen=True)
class OperatorContext:
    """What an operator may need from the trial that runs it.

    seed: the operator's own seed (a child of the trial's), for operators that draw at random.
    stdin, stdout: where an interactive operator reads and writes (default standard input / error).
    ask: the operator's console, ``ask(matrix, situation) -> action or None`` (None: no answer in time).
    """

    seed: np.random.SeedSequence | None = None
    stdin: TextIO | None = None
    stdout: TextIO | None = None
    ask: Callable[..., str | None] | None = None


@dataclass(frozen=True)
class OperatorKind:
    """One kind of operator in the registry.

    name: the spec's first part (before any ":").
    summary: one line for help texts.
    check: refuses a bad argument (the spec's part after ":", None without one) with a UsageError.
    build: makes the operator from the argument and the trial's context.
    interactive: whether a person decides (such an operator cannot be part of a switch).
    usage: how the spec is written ("switch:A,B,K"); default the name alone.
    """

    name: str
    summary: str
    check: Callable[[str | None], None]
    build: Callable[[str | None, OperatorContext], Operator]
    interactive: bool = False
    usage: str = ""

    @property
    def spec_usage(self) -> str:
        return self.usage or self.name


_KINDS: dict[str, OperatorKind] = {}


def register_operator(kind: OperatorKind, *, replace: bool = False) -> None:
    """Make operators of `kind` available as `--operator NAME[:ARG]`."""
    if not kind.name.replace("-", "_").isidentifier():
        raise ValueError(f"an operator kind's name must be an identifier (dashes allowed), got {kind.name!r}")
    if kind.name in _KINDS and not replace:
        raise ValueError(f"operator kind {kind.name!r} already exists (pass replace=True to replace it)")
    _KINDS[kind.name] = kind


def operator_kinds() -> tuple[str, ...]:
    """The registered kinds' names, in registration order."""
    return tuple(_KINDS)


def operator_help() -> str:
    """The kinds as a help text names them: "max_own | ... | switch:A,B,K | prompt"."""
    return " | ".join(kind.spec_usage for kind in _KINDS.values())


def _kind(spec: object) -> tuple[OperatorKind, str | None]:
    if not isinstance(spec, str):
        raise UsageError(f"an operator must be named by a string, got {spec!r}")
    name, _, argument = spec.partition(":")
    if name not in _KINDS:
        known = ", ".join(kind.spec_usage for kind in _KINDS.values())
        raise UsageError(f"unknown operator {spec!r}; known: {known}")
    return _KINDS[name], (argument if ":" in spec else None)


def check_operator(spec: str) -> str:
    """`spec` if it names a valid operator, else a UsageError saying what is wrong."""
    kind, argument = _kind(spec)
    kind.check(argument)
    return spec


def is_interactive(spec: str) -> bool:
    """Whether the operator `spec` is a person (who must be asked in the process that holds the terminal)."""
    return _kind(spec)[0].interactive


def make_operator(spec: str, context: OperatorContext | None = None) -> Operator:
    """The operator named by `spec`, built for one trial."""
    kind, argument = _kind(spec)
    kind.check(argument)
    return kind.build(argument, context or OperatorContext())


# -- the kinds ----------------------------------------------------------------------------------------
class TransformationOperator:
    """Acts by one transformation on its own view of the matrix (the partner model's nine types)."""

    def __init__(self, transformation: str):
        self.spec = self.transformation = transformation

    def act(self, view: RoundView) -> str:
        swapped = view.matrix.swapped()  # the operator's view: its own actions are the rows
        decision = decide(swapped, convention=view.convention, transformation=self.transformation)
        return ACTIONS[int(decision.action_index)]

    def type_at(self, round: int) -> str | None:
        return self.transformation


class RandomOperator:
    """Cleanup or rescue with probability 1/2 each, independently in every round."""

    spec = "random"

    def __init__(self, seed: np.random.SeedSequence | None):
        if seed is None:
            raise UsageError("the random operator needs a seed (the trial's)")
        self._rng = np.random.default_rng(seed)

    def act(self, view: RoundView) -> str:
        return ACTIONS[int(self._rng.integers(len(ACTIONS)))]

    def type_at(self, round: int) -> str | None:
        return None


class ScriptedOperator:
    """Takes one action in every round, whatever the situation."""

    def __init__(self, action: str):
        self.spec = self.action = action

    def act(self, view: RoundView) -> str:
        return self.action

    def type_at(self, round: int) -> str | None:
        return None


class SwitchOperator:
    """Operator `first` up to round `from_round` - 1, operator `second` from round `from_round` on."""

    def __init__(self, spec: str, first: Operator, second: Operator, from_round: int):
        self.spec, self.first, self.second, self.from_round = spec, first, second, from_round

    def _at(self, round: int) -> Operator:
        return self.first if round < self.from_round else self.second

    def act(self, view: RoundView) -> str:
        return self._at(view.round).act(view)

    def type_at(self, round: int) -> str | None:
        return self._at(round).type_at(round)


class PromptOperator:
    """A person: types the action at a prompt each round (`sitrobot.interaction.choice.prompt_operator`)."""

    spec = "prompt"

    def __init__(self, stdin: TextIO | None, stdout: TextIO | None):
        self._stdin, self._stdout = stdin, stdout

    def act(self, view: RoundView) -> str:
        from sitrobot.interaction.choice import prompt_operator

        stdout = self._stdout or sys.stderr
        if view.round > 1:
            stdout.write(f"Round {view.round}: {view.victims} victims and {view.hazards} hazards left\n")
        return prompt_operator(view.matrix, self._stdin or sys.stdin, stdout)

    def type_at(self, round: int) -> str | None:
        return None


class ConsoleOperator:
    """A person at the operator's console: asked each round; no answer in time means max_own."""

    def __init__(self, spec: str, ask: Callable[..., str | None] | None):
        if ask is None:
            raise UsageError(f"operator {spec!r} needs the operator's console (sitrobot trial, "
                             "experiment cleanup and study start one)")
        self.spec, self._ask = spec, ask
        self._fallback = TransformationOperator("max_own")

    def act(self, view: RoundView) -> str:
        situation = {"condition": view.condition, "victims": view.victims, "hazards": view.hazards}
        return self._ask(view.matrix, situation) or self._fallback.act(view)

    def type_at(self, round: int) -> str | None:
        return None


def _no_argument(name: str) -> Callable[[str | None], None]:
    def check(argument: str | None) -> None:
        if argument is not None:
            raise UsageError(f"operator {name!r} takes no argument, got {name}:{argument}")
    return check


SWITCH_PARTS = ("random", *TRANSFORMATION_NAMES)  # what a switch may switch between


def _switch_parts(argument: str | None) -> tuple[str, str, int]:
    usage = "switch:A,B,K (A, B: a transformation or random; K: the round B starts, >= 1)"
    parts = (argument or "").split(",")
    if len(parts) != 3:
        raise UsageError(f"operator switch needs three parts, {usage}; got switch:{argument or ''}")
    first, second, k = (part.strip() for part in parts)
    for part in (first, second):
        if part not in SWITCH_PARTS:
            raise UsageError(f"operator switch: {part!r} cannot be switched to or from; known: "
                             f"{', '.join(SWITCH_PARTS)}")
    try:
        from_round = int(k)
    except ValueError:
        raise UsageError(f"operator switch: the round K must be a whole number >= 1, got {k!r}") from None
    if from_round < 1:
        raise UsageError(f"operator switch: the round K must be a whole number >= 1, got {from_round}")
    return first, second, from_round


def _check_switch(argument: str | None) -> None:
    _switch_parts(argument)


def _child(seed: np.random.SeedSequence, index: int) -> np.random.SeedSequence:
    """The index-th child of `seed` without advancing its spawn counter."""
    return np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, index), pool_size=seed.pool_size)


def _build_switch(argument: str | None, context: OperatorContext) -> Operator:
    first, second, from_round = _switch_parts(argument)
    # each part draws from its own child of the operator's seed: a random part gives the same actions
    # whichever part it is paired with
    seeds = (None, None) if context.seed is None else (_child(context.seed, 0), _child(context.seed, 1))
    parts = [make_operator(name, OperatorContext(seed, context.stdin, context.stdout))
             for name, seed in zip((first, second), seeds, strict=True)]
    return SwitchOperator(f"switch:{first},{second},{from_round}", parts[0], parts[1], from_round)


def _transformation_kind(name: str) -> OperatorKind:
    def build(argument: str | None, context: OperatorContext) -> Operator:
        return TransformationOperator(name)

    return OperatorKind(name, f"acts by {name} on its own view of the matrix", _no_argument(name), build)


def _scripted_kind(action: str) -> OperatorKind:
    def build(argument: str | None, context: OperatorContext) -> Operator:
        return ScriptedOperator(action)

    return OperatorKind(action, f"scripted: {action} in every round", _no_argument(action), build)


def _build_random(argument: str | None, context: OperatorContext) -> Operator:
    return RandomOperator(context.seed)


def _build_prompt(argument: str | None, context: OperatorContext) -> Operator:
    return PromptOperator(context.stdin, context.stdout)


def _console_kind(name: str, summary: str) -> OperatorKind:
    def build(argument: str | None, context: OperatorContext) -> Operator:
        return ConsoleOperator(name, context.ask)

    return OperatorKind(name, summary, _no_argument(name), build, interactive=True)


for _name in TRANSFORMATION_NAMES:
    register_operator(_transformation_kind(_name))
register_operator(OperatorKind("random", "cleanup or rescue with probability 1/2 each round",
                               _no_argument("random"), _build_random))
for _action in ACTIONS:
    register_operator(_scripted_kind(_action))
register_operator(OperatorKind("switch", "type A, then type B from round K", _check_switch, _build_switch,
                               usage="switch:A,B,K"))
register_operator(OperatorKind("prompt", "a person types the action on standard input",
                               _no_argument("prompt"), _build_prompt, interactive=True))
register_operator(_console_kind("web", "a person chooses at the operator's console page"))
register_operator(_console_kind("web-drive", "a person chooses and drives the robot from the console page"))
