"""The outcome matrices of the paper's Figure 1: the cleanup-and-rescue situation.

The figure itself is not in the text we have; this is a RECONSTRUCTION from what section 3.3 says:
the functions "give the autonomous robot a preference for cleanups and the teleoperated robot a
preference for victims"; in the independent situation "if the robot chooses to cleanup a hazard and the
human chooses to rescue a victim, then the human obtains an outcome equal to the number of victims and
the robot obtains an outcome equal to the number of hazards"; in the dependent one "positive outcome is
only obtained if both the robot and the human select the same action".

Actions of both: 0 = cleanup (goes for hazards), 1 = rescue (goes for victims); V victims and H hazards
perceived. Both follow one rule (`outcomes`): a person's outcome is the value it gives the class its own
action targets (robot: hazard 1, victim 1/2; human: hazard 1/2, victim 1) times that class's count, when
the action pair delivers -- always in the independent situation, only for matching actions in the
dependent one:

    independent   robot  [[H, H], [V/2, V/2]]     (its own choice alone decides)
                  human  [[H/2, V], [H/2, V]]
    dependent     robot  [[H, 0], [0, V/2]]       (outcome only when both choose the same)
                  human  [[H/2, 0], [0, V]]
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np

from sitrobot.situation.matrix import OutcomeMatrix

ACTIONS: tuple[str, str] = ("cleanup", "rescue")
CONDITIONS: tuple[str, str] = ("independent", "dependent")
OBJECT_CLASSES: tuple[str, str] = ("hazard", "victim")
# what each action sends a robot for
TARGET_CLASS: dict[str, str] = {"cleanup": "hazard", "rescue": "victim"}
# what a delivered object of each class is worth to each person (the robot prefers cleanups, the
# teleoperated robot's operator victims): Figure 1's outcomes are these values times the counts
VALUES: dict[str, dict[str, float]] = {"robot": {"hazard": 1.0, "victim": 0.5},
                                       "human": {"hazard": 0.5, "victim": 1.0}}
# Figure 1's delivery pattern, (robot action, human action, object class) -> 1 delivered / 0 not: every
# pair delivers in the independent situation, only matching actions in the dependent one. Only figure1()
# uses it; the learned matrices (sitrobot.situation.learned) must find it out.
_DELIVERS = {"independent": np.ones((2, 2, 2)),
             "dependent": np.broadcast_to(np.eye(2)[:, :, None], (2, 2, 2)).copy()}
for _pattern in _DELIVERS.values():
    _pattern.setflags(write=False)


def _count(value: object, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or value != value or value < 0:
        raise ValueError(f"{what} must be a non-negative number, got {value!r}")
    if value == float("inf"):
        raise ValueError(f"{what} must be finite, got {value!r}")
    return float(value)


def outcomes(delivery: Any, victims: float, hazards: float) -> tuple[np.ndarray, np.ndarray]:
    """Both persons' outcomes from delivery probabilities: arrays (..., 2, 2, len(OBJECT_CLASSES)) ->
    robot, human (..., 2, 2).

    delivery[..., i, j, k]: the probability that an object of class k that a robot was sent for is
    delivered when the robot takes action i and the human action j. Each person's outcome in cell (i, j)
    is the value of the class its own action targets times that class's count (V victims, H hazards)
    times that probability: robot[i, j] = VALUES robot[c_i] * N[c_i] * delivery[i, j, c_i], c_i =
    TARGET_CLASS[ACTIONS[i]]; human[i, j] likewise with the human's action j.
    """
    delivery = np.asarray(delivery, dtype=np.float64)
    if delivery.shape[-3:] != (len(ACTIONS), len(ACTIONS), len(OBJECT_CLASSES)):
        raise ValueError(f"delivery probabilities must be (..., {len(ACTIONS)}, {len(ACTIONS)}, "
                         f"{len(OBJECT_CLASSES)}), got {delivery.shape}")
    count = {"victim": _count(victims, "victims"), "hazard": _count(hazards, "hazards")}
    targets = np.array([OBJECT_CLASSES.index(TARGET_CLASS[a]) for a in ACTIONS])
    rows, cols = np.arange(len(ACTIONS))[:, None], np.arange(len(ACTIONS))[None, :]
    scale = {who: np.array([VALUES[who][TARGET_CLASS[a]] * count[TARGET_CLASS[a]] for a in ACTIONS])
             for who in VALUES}
    robot = scale["robot"][:, None] * delivery[..., rows, cols, targets[:, None]]
    human = scale["human"][None, :] * delivery[..., rows, cols, targets[None, :]]
    return robot, human


def figure1(condition: str, victims: float, hazards: float) -> OutcomeMatrix:
    """The Figure 1 matrix of `condition` ("independent" | "dependent") for V victims and H hazards."""
    v, h = _count(victims, "victims"), _count(hazards, "hazards")
    if condition not in CONDITIONS:
        raise ValueError(f"unknown condition {condition!r}; known: {', '.join(CONDITIONS)}")
    robot, human = outcomes(_DELIVERS[condition], v, h)
    return OutcomeMatrix(robot, human, ACTIONS, ACTIONS)
