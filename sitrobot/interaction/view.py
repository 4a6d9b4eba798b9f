"""What both deciders know at a round's decision point: the perceived counts and the Figure 1 matrix."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sitrobot.situation import ACTIONS, OutcomeMatrix, figure1


@dataclass(frozen=True)
class RoundView:
    """One round's decision point of a repeated cleanup-and-rescue interaction.

    round: the round's number, 1 for the first.
    condition: "independent" | "dependent".
    victims, hazards: the counts the autonomous robot perceived in the disaster area.
    matrix: the Figure 1 outcome matrix of those counts (rows: autonomous robot, columns: operator).
    convention: the situation module's convention both deciders analyse the matrix under.
    history: (autonomous robot's action, operator's action) of each earlier round, in order.
    capabilities: for robots that differ, what each can do: {"alone": {"robot": {class: n}, "human":
        {...}}, "joint": {class: n}} (`sitrobot.situation.unequal`), from which `matrix` is built instead
        of Figure 1; None for the paper's equal robots.
    """

    round: int
    condition: str
    victims: int
    hazards: int
    matrix: OutcomeMatrix
    convention: str = "kelley"
    history: tuple[tuple[str, str], ...] = ()
    capabilities: dict[str, Any] | None = None


def round_view(round: int, condition: str, victims: int, hazards: int, convention: str = "kelley",
               history: tuple[tuple[str, str], ...] = (), capabilities: dict[str, Any] | None = None
               ) -> RoundView:
    """The RoundView of perceived counts: builds their Figure 1 matrix, or with `capabilities` (see
    RoundView) the matrix of robots that differ (`sitrobot.situation.unequal.capability_matrix`)."""
    if capabilities is None:
        matrix = figure1(condition, victims=victims, hazards=hazards)
    else:
        from sitrobot.situation.unequal import capability_matrix

        matrix = capability_matrix(capabilities["alone"], capabilities["joint"],
                                   totals={"victim": victims, "hazard": hazards})
    return RoundView(int(round), condition, int(victims), int(hazards), matrix, convention, tuple(history),
                     capabilities)


def action_index(action: str) -> int:
    """0 for "cleanup", 1 for "rescue"."""
    return ACTIONS.index(action)
