"""Outcome matrices of two unequal robots: Figure 1's rule, with each robot's counts set by what it can do.

Figure 1 (`sitrobot.situation.figure1`) gives a person the value of the class its own action targets
times that class's count, when the action pair delivers. Between two robots that differ in what they
can take (one reaches a raised platform, the other does not), the count that matters is not how many
objects of the class there are but how many of them the action pair can deliver for this person:

    alone[p][c]   objects of class c robot p can take by itself (light, within its reach)
    joint[c]      objects of class c the two can carry only together (heavy, within both reaches)

and the rule for a person p whose action targets class c, in the action pair (i, j):

    both chose c and joint[c] > 0   ->  joint[c]    (the pair carries a heavy object together)
    otherwise                       ->  alone[p][c] (p goes alone: what it can take by itself)

Each person's outcome is VALUES[p][c] x that count; as delivery probabilities for
`figure1.outcomes` (count / N_c per person), so that Figure 1 is the special case of equal robots:
alone = N, joint = 0 is the independent matrix, alone = 0, joint = N the dependent one.

    >>> m = capability_matrix(alone={"robot": {"victim": 0, "hazard": 0},
    ...                              "human": {"victim": 2, "hazard": 1}},
    ...                       joint={"victim": 3, "hazard": 2})
    >>> m.robot.tolist(), m.human.tolist()   # the long-armed partner has a light victim of its own
    ([[2.0, 0.0], [0.0, 1.5]], [[1.0, 2.0], [0.5, 3.0]])

Persons are the situation module's: "robot" (rows) and "human" (columns, the partner).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sitrobot.situation.figure1 import ACTIONS, OBJECT_CLASSES, TARGET_CLASS, _count, outcomes
from sitrobot.situation.matrix import OutcomeMatrix

PERSONS: tuple[str, str] = ("robot", "human")


def _counts(values: Mapping[str, float], what: str) -> dict[str, float]:
    if not isinstance(values, Mapping) or set(values) != set(OBJECT_CLASSES):
        raise ValueError(f"{what} must give a count for each of {', '.join(OBJECT_CLASSES)}, got {values!r}")
    return {c: _count(values[c], f"{what}[{c!r}]") for c in OBJECT_CLASSES}


def delivered_arrays(alone: np.ndarray, joint: np.ndarray,
                     joint_possible: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The module's rule on arrays: per person (robot, human), (..., 2, 2, classes) objects of each class
    the action pair (i, j) delivers for that person when its action targets that class.

    alone: (..., 2, classes) what each person can take by itself (persons in PERSONS' order); joint:
    (..., classes) what the two carry together; joint_possible: (..., classes) whether the pair forms a
    joint carry for a class when both choose it (there is a heavy object of it). Classes in
    OBJECT_CLASSES' order."""
    alone, joint = np.asarray(alone, dtype=np.float64), np.asarray(joint, dtype=np.float64)
    possible = np.asarray(joint_possible, dtype=bool)
    lead = np.broadcast_shapes(alone.shape[:-2], joint.shape[:-1], possible.shape[:-1])
    out = [np.zeros((*lead, len(ACTIONS), len(ACTIONS), len(OBJECT_CLASSES))) for _ in PERSONS]
    for i, a in enumerate(ACTIONS):
        for j, b in enumerate(ACTIONS):
            for p, own in enumerate((a, b)):
                k = OBJECT_CLASSES.index(TARGET_CLASS[own])
                together = possible[..., k] if a == b else np.zeros(lead, dtype=bool)
                out[p][..., i, j, k] = np.where(together, joint[..., k], alone[..., p, k])
    return out[0], out[1]


def capability_outcomes(alone: np.ndarray, joint: np.ndarray,
                        joint_possible: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """robot, human outcomes (..., 2, 2) of `delivered_arrays`' counts: VALUES x count, exactly
    (`figure1.outcomes` with one object per class and the counts as its "probabilities")."""
    robot_counts, human_counts = delivered_arrays(alone, joint, joint_possible)
    return outcomes(robot_counts, 1.0, 1.0)[0], outcomes(human_counts, 1.0, 1.0)[1]


def delivered_counts(alone: Mapping[str, Mapping[str, float]],
                     joint: Mapping[str, float]) -> dict[str, np.ndarray]:
    """Per person, (2, 2, classes): how many objects of each class the action pair (i, j) delivers for
    that person when its action targets that class (the module's rule; a joint carry where joint > 0)."""
    if not isinstance(alone, Mapping) or set(alone) != set(PERSONS):
        raise ValueError(f"alone must map each of {', '.join(PERSONS)} to its counts, got {alone!r}")
    each = {p: _counts(alone[p], f"alone[{p!r}]") for p in PERSONS}
    together = _counts(joint, "joint")
    alone_array = np.array([[each[p][c] for c in OBJECT_CLASSES] for p in PERSONS])
    joint_array = np.array([together[c] for c in OBJECT_CLASSES])
    robot, human = delivered_arrays(alone_array, joint_array, joint_array > 0)
    return {"robot": robot, "human": human}


def capability_matrix(alone: Mapping[str, Mapping[str, float]], joint: Mapping[str, float],
                      totals: Mapping[str, float] | None = None) -> OutcomeMatrix:
    """The outcome matrix of two unequal robots (the module's rule).

    alone: {"robot": {"victim": n, "hazard": n}, "human": {...}}: what each can take by itself.
    joint: {"victim": n, "hazard": n}: what only the two together can carry.
    totals: objects of each class in play, when known: a delivered count above its total is refused
        (the delivery probability of `figure1.outcomes` is the delivered count over the total).
    """
    counts = delivered_counts(alone, joint)
    if totals is not None:
        n = _counts(totals, "totals")
        for k, c in enumerate(OBJECT_CLASSES):
            most = max(float(counts[p][..., k].max()) for p in PERSONS)
            if most > n[c]:
                raise ValueError(f"{most:g} {c}s delivered but only {n[c]:g} in play")
    # value x count exactly: figure1.outcomes with one object per class and the counts as "probabilities"
    robot, human = outcomes(counts["robot"], 1.0, 1.0)[0], outcomes(counts["human"], 1.0, 1.0)[1]
    return OutcomeMatrix(robot, human, ACTIONS, ACTIONS)


__all__ = ["PERSONS", "capability_matrix", "capability_outcomes", "delivered_arrays", "delivered_counts"]
