"""`Behaviour`: what a task needs of a behaviour, whichever robots and props it drives.

A behaviour is built for one or two robots of a scene (`robots`) and an action; the task steps it once
per control step and reads how it is doing. `PickCarry` and `JointCarry` satisfy it; so must a new
behaviour the task should run.
"""

from __future__ import annotations

from typing import Any, Protocol


class Behaviour(Protocol):
    """One behaviour of one or more robots, stepped by the task at every control step."""

    @property
    def robots(self) -> tuple[str, ...]:
        """The names of the robots it drives (it writes only their controls)."""
        ...

    @property
    def state(self) -> str:
        """The current state's name (`DONE` once finished)."""
        ...

    @property
    def done(self) -> bool:
        """Whether it has finished (its robots then stand still)."""
        ...

    @property
    def success(self) -> bool | None:
        """True when it finished without a failure, False with one, None while running."""
        ...

    @property
    def failure_reason(self) -> str:
        """Why it failed ("" when it did not, or not yet)."""
        ...

    @property
    def object_name(self) -> str | None:
        """The name of the prop it went for (None before it located one, or when none was left)."""
        ...

    def step(self, physics: Any) -> None:
        """One control step at simulated time physics.data.time: read the scene, write its robots'
        controls (a finished behaviour holds them still)."""
        ...

    def summary(self) -> dict[str, Any]:
        """Its JSON-ready account: action, robots, object, success, failure, slip, time, transitions."""
        ...
