"""`BehaviourBase`: what every behaviour of the `Behaviour` protocol shares, whatever its states.

The protocol's clock (simulated time, the last control period `dt`, when it started and finished), a
state machine over the behaviour's own states with their timeouts, failing and finishing, the summary
the task reads, and `step`, which calls the method named after the current state (`_<state>(now)`).
A behaviour subclasses it, names its states and implements one method per state:

    class Wait(BehaviourBase):
        def __init__(self, context, robot, action):
            super().__init__(context, (robot,), action, [StateSpec("wait", 5.0, "waited too long")], "wait")

        def _wait(self, now):
            if now - self.started_s > 1.0:
                self.finish(now, "waited a second")

`CarryBehaviour` (pick-carry-drop-return) and `Push` are built on it; docs/extending.md has a whole one.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from sitrobot.adapters.prop_io import PropIO
from sitrobot.behaviours.context import BehaviourContext
from sitrobot.skills.state_machine import StateMachine, StateSpec
from sitrobot.world.timing import CONTROL_TIMESTEP_S


class BehaviourBase:
    """The clock, states, fail / finish and summary of a behaviour of the robots `robots`.

    Args:
        context: the shared scene view (`BehaviourContext(scene, physics)`).
        robots: the names of the robots it drives (their attachment prefixes in the scene).
        action: the action it carries out; its errand (`context.action`: the prop category it fetches and
            the zone it brings it to) is `category`, `zone`.
        states: its states with their timeouts [s] and the reasons they give when they time out.
        first: the state it starts in.
    """

    def __init__(self, context: BehaviourContext, robots: Sequence[str], action: str,
                 states: Sequence[StateSpec], first: str):
        self.context = context
        self.params = context.params
        self._robot_names = tuple(robots)
        for name in self._robot_names:
            context.robot(name)  # SitrobotError naming the scene's robots for an unknown one
        self.action = action
        self.category, self.zone = context.action(action)
        self.machine = StateMachine(states, first, name=f"{'+'.join(self._robot_names)}:{action}")
        self.prop: PropIO | None = None
        self.started_s: float | None = None
        self.finished_s: float | None = None
        self.dt = CONTROL_TIMESTEP_S  # [s] the last control period, from the physics clock
        self._last_s: float | None = None
        self._phase = ""
        self._phase_s = 0.0

    # --- what the task reads (the `Behaviour` protocol) ------------------------------------------
    @property
    def robots(self) -> tuple[str, ...]:
        return self._robot_names

    @property
    def state(self) -> str:
        return self.machine.state

    @property
    def done(self) -> bool:
        return self.machine.done

    @property
    def success(self) -> bool | None:
        return self.machine.success

    @property
    def failure_reason(self) -> str:
        return self.machine.failure_reason

    @property
    def object_name(self) -> str | None:
        return self.prop.name if self.prop is not None else None

    _summary_extra: dict[str, Any] = {}  # keys a subclass adds after "robots" (e.g. joint_carry)

    def _summary_fields(self) -> dict[str, Any]:
        """Keys a subclass adds after "failure_reason" (e.g. grasp attempts)."""
        return {}

    def summary(self) -> dict[str, Any]:
        """JSON-ready result: action, robot(s), object, success, failure reason, time, the log."""
        elapsed = None  # [s] simulated, from the first step to done (None while running)
        if self.started_s is not None and self.finished_s is not None:
            elapsed = self.finished_s - self.started_s
        return {
            "behaviour": self.action,
            "robots": list(self.robots),
            **self._summary_extra,
            "object": self.object_name,
            "success": self.success,
            "failure_reason": self.failure_reason,
            **self._summary_fields(),
            "sim_time_s": None if elapsed is None else round(elapsed, 3),
            "transitions": self.machine.log(),
        }

    # --- stepping ------------------------------------------------------------------------------
    def step(self, physics) -> None:
        """Advance one control step at simulated time physics.data.time: read, decide, write the
        robots' controls (a finished behaviour holds them still)."""
        now, first = self._advance_clock(physics)
        if first:
            self._on_first_step(now)
        if self.done:
            self._hold()
            return
        self._before_state(now)
        if self.machine.timed_out(now):
            self._on_timeout(now)
            return
        getattr(self, f"_{self.state}")(now)

    def _on_first_step(self, now: float) -> None:
        """Read what the scene's controls are at the first step (a subclass's)."""

    def _hold(self) -> None:
        """Hold the robots still once done: the wheels stopped."""
        for name in self.robots:
            self.context.robot(name).stop()

    def _before_state(self, now: float) -> None:
        """What is read every step before the state's own work (a subclass's)."""

    def _advance_clock(self, physics) -> tuple[float, bool]:
        """Read simulated time [s]; update `dt` (the last control period) and, on the first step, the
        start times. Returns (now, first step?)."""
        now = float(physics.data.time)
        if self._last_s is not None and 0 < now - self._last_s < self.params.max_control_period_s:
            self.dt = now - self._last_s
        self._last_s = now
        if self.started_s is not None:
            return now, False
        self.started_s = now
        self.machine.entered_s = now
        return now, True

    def go(self, state: str, now: float, reason: str = "") -> None:
        """Enter `state` at simulated time `now` [s], logging `reason`."""
        self._go(state, now, reason)

    def _go(self, state: str, now: float, reason: str = "", phase: str = "") -> None:
        self.machine.transition(state, now, reason)
        self._phase, self._phase_s = phase, now

    def _set_phase(self, phase: str, now: float) -> None:
        self._phase, self._phase_s = phase, now

    # --- ending --------------------------------------------------------------------------------
    def finish(self, now: float, reason: str = "") -> None:
        """End here: done, with success unless a failure was recorded (`fail`)."""
        self._hold()
        self.finished_s = now
        self.machine.finish(now, reason)

    def fail(self, now: float, reason: str) -> None:
        """Record the failure `reason` and end (a subclass that must first let go or go home overrides
        `_fail`)."""
        self._fail(now, reason)

    def _fail(self, now: float, reason: str) -> None:
        self.machine.fail(reason)
        if self.prop is not None:
            self.context.claims.pop(self.prop.name, None)
        for name in self.robots:
            self.context.carried.pop(name, None)
        self.finish(now)

    def _on_timeout(self, now: float) -> None:
        """A state ran past its timeout: fail with its reason."""
        spec = self.machine.specs[self.state]
        self._fail(now, f"{self.state}: {spec.timeout_reason}"
                   + (f" ({self.object_name})" if self.object_name else ""))


__all__ = ["BehaviourBase"]
