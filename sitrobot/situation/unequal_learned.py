"""What two unequal robots can do, learned from experience: a Beta posterior per doer, class and weight.

`sitrobot.situation.unequal` builds the matrices of robots that differ from what each can take alone
and what the two carry together. Here that is not given: for each doer (the robot alone, the partner's
robot alone, or both together) and each object class and weight ("light": one robot lifts it, "heavy":
it takes two) the model holds

    theta ~ Beta(a, b),  theta = P(an object of this class and weight that this doer went for arrives),

from Jeffreys' prior Beta(1/2, 1/2) (as `sitrobot.situation.learned`, which says why), updated by every
object a doer went for. The expected capabilities of a scene with n[weight][class] objects are

    alone[p][c] = sum_w theta[p, c, w] n[w][c]        joint[c] = theta[joint, c, heavy] n[heavy][c]

(a pair forms a joint carry only for a heavy object), and the expected matrix is
`unequal.capability_matrix` of them: a posterior sure of every rate gives the built matrix exactly.

    >>> model = CapabilityPosterior()
    >>> for _ in range(20):
    ...     model.update("human", "victim", "light", True)
    ...     model.update("robot", "victim", "light", False)
    >>> theta = model.mean()  # (doer, class, weight): human = 1, victim = 1, light = 0
    >>> round(float(theta[1, 1, 0]), 3), round(float(theta[0, 1, 0]), 3)
    (0.976, 0.024)
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sitrobot.situation.figure1 import OBJECT_CLASSES
from sitrobot.situation.learned import DEFAULT_PRIOR, PRIORS
from sitrobot.situation.matrix import OutcomeMatrix
from sitrobot.situation.unequal import PERSONS, capability_matrix

DOERS: tuple[str, ...] = (*PERSONS, "joint")
WEIGHTS: tuple[str, str] = ("light", "heavy")


def _index(value: str, names: tuple[str, ...], what: str) -> int:
    if value not in names:
        raise ValueError(f"unknown {what} {value!r}; known: {', '.join(names)}")
    return names.index(value)


class CapabilityPosterior:
    """Beta posteriors of P(arrives | doer, class, weight); `a`, `b` are (doers, classes, weights)."""

    def __init__(self, prior: tuple[float, float] = PRIORS[DEFAULT_PRIOR]) -> None:
        a, b = (float(x) for x in prior)
        if not (a > 0 and b > 0):
            raise ValueError(f"a Beta prior needs two numbers > 0, got {prior!r}")
        shape = (len(DOERS), len(OBJECT_CLASSES), len(WEIGHTS))
        self.prior = (a, b)
        self.a, self.b = np.full(shape, a), np.full(shape, b)

    def update(self, doer: str, category: str, weight: str, delivered: bool) -> None:
        """Count one object `doer` went for: a success or a failure of its (doer, class, weight)."""
        key = (_index(doer, DOERS, "doer"), _index(category, OBJECT_CLASSES, "object class"),
               _index(weight, WEIGHTS, "weight"))
        if delivered:
            self.a[key] += 1
        else:
            self.b[key] += 1

    def observations(self) -> int:
        """Objects counted so far."""
        return int(round(float((self.a + self.b).sum() - self.a.size * sum(self.prior))))

    def mean(self) -> np.ndarray:
        return self.a / (self.a + self.b)

    def capabilities(self, counts: Mapping[str, Mapping[str, float]]) -> dict[str, dict]:
        """The expected {"alone": {person: {class: n}}, "joint": {class: n}} of a scene holding
        counts[weight][class] objects."""
        theta = self.mean()
        n = {w: {c: float(counts[w][c]) for c in OBJECT_CLASSES} for w in WEIGHTS}
        alone = {p: {c: float(sum(theta[d, k, w] * n[WEIGHTS[w]][c] for w in range(len(WEIGHTS))))
                     for k, c in enumerate(OBJECT_CLASSES)} for d, p in enumerate(PERSONS)}
        joint_row = DOERS.index("joint")
        joint = {c: float(theta[joint_row, k, WEIGHTS.index("heavy")] * n["heavy"][c])
                 for k, c in enumerate(OBJECT_CLASSES)}
        return {"alone": alone, "joint": joint}

    def matrix(self, counts: Mapping[str, Mapping[str, float]]) -> OutcomeMatrix:
        """The expected outcome matrix of that scene."""
        able = self.capabilities(counts)
        return capability_matrix(able["alone"], able["joint"])


__all__ = ["DOERS", "WEIGHTS", "CapabilityPosterior"]
