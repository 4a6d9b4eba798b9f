"""What both deciders know at a round's decision point: the perceived counts and the Figure 1 matrix."""

from __future__ import annotations

from dataclasses import dataclass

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
    """

    round: int
    condition: str
    victims: int
    hazards: int
    matrix: OutcomeMatrix
    convention: str = "kelley"
    history: tuple[tuple[str, str], ...] = ()


def round_view(round: int, condition: str, victims: int, hazards: int, convention: str = "kelley",
               history: tuple[tuple[str, str], ...] = ()) -> RoundView:
    """The RoundView of perceived counts: builds their Figure 1 matrix."""
    matrix = figure1(condition, victims=victims, hazards=hazards)
    return RoundView(int(round), condition, int(victims), int(hazards), matrix, convention, tuple(history))


def action_index(action: str) -> int:
    """0 for "cleanup", 1 for "rescue"."""
    return ACTIONS.index(action)
