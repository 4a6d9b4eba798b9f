"""A small finite-state machine with per-state timeouts, failure reasons and a transition log.

The behaviours of section 4.1 ("locate the closest attractor, pickup the attractor, transport the
attractor to a disposal area where it is dropped off and finally return to a staging area") are state
machines over the states in `STATES`. This module knows nothing of MuJoCo: time is whatever clock the
caller passes (simulated seconds), so the machine can be tested on its own.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from dataclasses import dataclass

from sitrobot.errors import SitrobotError

LOG = logging.getLogger("sitrobot.behaviours")

# The states of a pick-carry-drop-return behaviour, in their usual order.
STATES: tuple[str, ...] = (
    "locate",
    "go_to",
    "pre_grasp",
    "grasp",
    "lift",
    "transport",
    "place",
    "release",
    "retreat",
    "return",
)
DONE = "done"  # the terminal state; `success` and `failure_reason` say how it ended


@dataclass(frozen=True)
class StateSpec:
    """One state: its name, how long it may last [s of simulated time] and why it fails when it does."""

    name: str
    timeout_s: float
    timeout_reason: str

    def __post_init__(self) -> None:
        if not self.timeout_s > 0:
            raise SitrobotError(f"state {self.name!r}: timeout_s must be > 0, got {self.timeout_s}")


@dataclass(frozen=True)
class Transition:
    """A logged change of state at simulated time `time_s`."""

    time_s: float
    source: str
    target: str
    reason: str

    def to_dict(self) -> dict[str, object]:
        return {"t": round(self.time_s, 4), "from": self.source, "to": self.target, "reason": self.reason}


class StateMachine:
    """States with timeouts; `transition` moves between them and logs why.

    Args:
        specs: the states (their names must be unique; `DONE` is added implicitly).
        initial: the state the machine starts in.
        start_time_s: the clock value at which `initial` was entered [s].
        name: a label for log lines (e.g. the robot's prefix).
    """

    def __init__(self, specs: Iterable[StateSpec], initial: str, start_time_s: float = 0.0, name: str = ""):
        self.specs: dict[str, StateSpec] = {}
        for spec in specs:
            if spec.name in self.specs or spec.name == DONE:
                raise SitrobotError(f"duplicate or reserved state name {spec.name!r}")
            self.specs[spec.name] = spec
        if initial not in self.specs:
            raise SitrobotError(f"unknown initial state {initial!r}; known: {', '.join(self.specs)}")
        self.name = name
        self.state = initial
        self.entered_s = start_time_s
        self.allowed_until_s = -float("inf")  # a later deadline for the current state (`allow_until`)
        self.transitions: list[Transition] = []
        self.success: bool | None = None  # None while running
        self.failure_reason: str = ""
        LOG.debug("%s: start in %s at t=%.3f", name, initial, start_time_s)

    @property
    def done(self) -> bool:
        return self.state == DONE

    def time_in_state(self, now_s: float) -> float:
        """Simulated seconds since the current state was entered."""
        return now_s - self.entered_s

    def timed_out(self, now_s: float) -> bool:
        """Whether the current state has lasted longer than its timeout (never true once done)."""
        if self.done:
            return False
        if now_s <= self.allowed_until_s:
            return False
        return self.time_in_state(now_s) > self.specs[self.state].timeout_s

    def allow_until(self, until_s: float) -> None:
        """Let the current state last until `until_s` [s] at least, past its timeout if need be (e.g. a
        transport whose planned path takes longer than the timeout). A deadline is never moved earlier;
        it ends with the state."""
        self.allowed_until_s = max(self.allowed_until_s, until_s)

    def transition(self, target: str, now_s: float, reason: str = "") -> None:
        """Enter `target` (a known state or `DONE`) at time `now_s`, logging `reason`."""
        if self.done:
            raise SitrobotError(f"{self.name}: the machine is done; cannot enter {target!r}")
        if target != DONE and target not in self.specs:
            raise SitrobotError(f"{self.name}: unknown state {target!r}; known: {', '.join(self.specs)}")
        record = Transition(now_s, self.state, target, reason)
        self.transitions.append(record)
        LOG.info("%s: %s -> %s at t=%.3f s (%s)", self.name, self.state, target, now_s, reason or "-")
        self.state = target
        self.entered_s = now_s
        self.allowed_until_s = -float("inf")

    def fail(self, reason: str) -> None:
        """Record why the behaviour failed (the first reason wins; the machine may go on, e.g. to return)."""
        if not self.failure_reason:
            self.failure_reason = reason
            LOG.info("%s: failure in %s: %s", self.name, self.state, reason)

    def finish(self, now_s: float, reason: str = "") -> None:
        """Enter `DONE`; success is True exactly when no failure was recorded."""
        self.success = not self.failure_reason
        self.transition(DONE, now_s, reason or ("success" if self.success else self.failure_reason))

    def log(self) -> list[dict[str, object]]:
        """The transitions so far as JSON-ready dicts."""
        return [t.to_dict() for t in self.transitions]
