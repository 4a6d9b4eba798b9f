"""The outcome matrices of the paper's Figure 1: the cleanup-and-rescue situation.

The figure itself is not in the text we have; this is a RECONSTRUCTION from what section 3.3 says:
the functions "give the autonomous robot a preference for cleanups and the teleoperated robot a
preference for victims"; in the independent situation "if the robot chooses to cleanup a hazard and the
human chooses to rescue a victim, then the human obtains an outcome equal to the number of victims and
the robot obtains an outcome equal to the number of hazards"; in the dependent one "positive outcome is
only obtained if both the robot and the human select the same action".

Actions of both: 0 = cleanup, 1 = rescue; V victims and H hazards perceived.

    independent   robot  [[H, H], [V/2, V/2]]     (its own choice alone decides)
                  human  [[H/2, V], [H/2, V]]
    dependent     robot  [[H, 0], [0, V/2]]       (outcome only when both choose the same)
                  human  [[H/2, 0], [0, V]]
"""

from __future__ import annotations

import numbers

from sitrobot.situation.matrix import OutcomeMatrix

ACTIONS: tuple[str, str] = ("cleanup", "rescue")
CONDITIONS: tuple[str, str] = ("independent", "dependent")


def _count(value: object, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or value != value or value < 0:
        raise ValueError(f"{what} must be a non-negative number, got {value!r}")
    if value == float("inf"):
        raise ValueError(f"{what} must be finite, got {value!r}")
    return float(value)


def figure1(condition: str, victims: float, hazards: float) -> OutcomeMatrix:
    """The Figure 1 matrix of `condition` ("independent" | "dependent") for V victims and H hazards."""
    v = _count(victims, "victims")
    h = _count(hazards, "hazards")
    if condition == "independent":
        robot = [[h, h], [v / 2, v / 2]]
        human = [[h / 2, v], [h / 2, v]]
    elif condition == "dependent":
        robot = [[h, 0.0], [0.0, v / 2]]
        human = [[h / 2, 0.0], [0.0, v]]
    else:
        raise ValueError(f"unknown condition {condition!r}; known: {', '.join(CONDITIONS)}")
    return OutcomeMatrix(robot, human, ACTIONS, ACTIONS)
