"""The rounds of a repeated interaction: what each round perceived, chose and set going.

A trial of N rounds: the autonomous robot perceives the disaster area, both robots choose, their
behaviours run physically until both robots are back at staging; then the next round starts from what
is left in the area. The trial ends after N rounds, when the area is empty, or at its time limit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from sitrobot.interaction.choosers import RoundChoice
from sitrobot.interaction.view import RoundView

# Why a trial's rounds ended (the result's "ended").
ENDED_ROUNDS, ENDED_EMPTY, ENDED_TIME = "rounds", "area empty", "time limit"


@dataclass
class RoundState:
    """One round of an episode.

    number: 1 for the first round.
    started_s: simulated time at the decision point [s].
    perceived: {"victim": V, "hazard": H} as the autonomous robot perceived the disaster area.
    in_zones: {"victims": ..., "hazards": ...} lying in their goal zones when the round began.
    view: the decision point both deciders saw (None only for the empty round of an episode stopped
        before its first decision).
    chosen: both robots' choice (None while an outside agent has not chosen yet).
    behaviours: robot name -> its behaviour (one shared object for a joint carry).
    record: the round's JSON, frozen when the round ended (None while it runs).
    """

    number: int
    started_s: float
    perceived: dict[str, int]
    in_zones: dict[str, int]
    view: RoundView | None
    chosen: RoundChoice | None = None
    behaviours: dict[str, Any] = field(default_factory=dict)
    record: dict[str, Any] | None = None

    @property
    def choice(self):
        """The round's `sitrobot.interaction.choice.Choice`, or None before both robots chose."""
        return None if self.chosen is None else self.chosen.choice

    @property
    def done(self) -> bool:
        """Whether both robots' behaviours finished (both back at staging, or given up)."""
        if not self.behaviours:
            return False
        for behaviour in self.behaviours.values():  # (a loop: asked every control step)
            if not behaviour.done:
                return False
        return True

    @property
    def joint_carry(self) -> bool:
        """Whether one behaviour drives more than one robot (they carry one object together)."""
        return len(self.unique_behaviours()) < len(self.behaviours)

    def unique_behaviours(self) -> list[Any]:
        """The behaviour objects, each once (a joint carry drives both robots), autonomous first."""
        unique: list[Any] = []
        seen: set[int] = set()
        for behaviour in self.behaviours.values():
            if id(behaviour) not in seen:
                seen.add(id(behaviour))
                unique.append(behaviour)
        return unique


def area_empty(perceived: dict[str, int]) -> bool:
    """Whether nothing is left to do: no victim and no hazard perceived."""
    return not any(perceived.values())


def history(rounds: list[RoundState]) -> tuple[tuple[str, str], ...]:
    """(robot action, operator action) of each round that was chosen."""
    return tuple((r.choice.robot_action, r.choice.operator_action) for r in rounds if r.choice is not None)
