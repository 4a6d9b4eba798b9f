"""What two unequal robots can do, learned from experience: a Beta posterior per doer and weight.

`sitrobot.situation.unequal` builds the matrices of robots that differ from what each can take alone
and what the two carry together. Here that is not given: for each doer (the robot alone, the partner's
robot alone, or both together) and each object weight ("light": one robot lifts it, "heavy": it takes
two) the model holds

    theta ~ Beta(a, b),  theta = P(an object of this weight that this doer went for arrives),

from Jeffreys' prior Beta(1/2, 1/2) (as `sitrobot.situation.learned`, which says why), updated by every
object a doer went for, whatever its class: what a robot can take is taken to depend on the object's
weight and where it stands, not on whether it is a victim or a hazard (in the platform layout both
classes' light props stand on the shelf, their handles at one height). The expected capabilities of a
scene with n[weight][class] objects are

    alone[p][c] = sum_w theta[p, w] n[w][c]        joint[c] = theta[joint, heavy] n[heavy][c]

(a pair forms a joint carry only for a heavy object), and the expected matrix is
`unequal.capability_outcomes` of them: a posterior sure of every rate gives the built matrix exactly.

    >>> model = CapabilityPosterior()
    >>> for _ in range(20):
    ...     model.update("human", "light", True)
    ...     model.update("robot", "light", False)
    >>> theta = model.mean()  # (doer, weight): robot = 0, human = 1, light = 0
    >>> round(float(theta[1, 0]), 3), round(float(theta[0, 0]), 3)
    (0.976, 0.024)
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sitrobot.situation.figure1 import ACTIONS, OBJECT_CLASSES
from sitrobot.situation.learned import DEFAULT_PRIOR, PRIORS, BetaCounts, Seed
from sitrobot.situation.matrix import OutcomeMatrix
from sitrobot.situation.unequal import PERSONS, capability_outcomes

DOERS: tuple[str, ...] = (*PERSONS, "joint")
WEIGHTS: tuple[str, str] = ("light", "heavy")


def _index(value: str, names: tuple[str, ...], what: str) -> int:
    if value not in names:
        raise ValueError(f"unknown {what} {value!r}; known: {', '.join(names)}")
    return names.index(value)


class CapabilityPosterior(BetaCounts):
    """Beta posteriors of P(arrives | doer, weight); `a`, `b` are (doers, weights)."""

    def __init__(self, prior: tuple[float, float] = PRIORS[DEFAULT_PRIOR]) -> None:
        super().__init__((len(DOERS), len(WEIGHTS)), prior)

    def update(self, doer: str, weight: str, delivered: bool) -> None:
        """Count one object `doer` went for: a success or a failure of its (doer, weight)."""
        key = (_index(doer, DOERS, "doer"), _index(weight, WEIGHTS, "weight"))
        if delivered:
            self.a[key] += 1
        else:
            self.b[key] += 1

    def observations(self) -> int:
        """Objects counted so far."""
        return int(round(float((self.a + self.b).sum() - self.a.size * sum(self.prior))))

    @staticmethod
    def _outcomes(theta: np.ndarray, light: np.ndarray, heavy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """robot, human outcomes of rates theta (..., doers, weights) in scenes light/heavy (..., classes)."""
        w_light, w_heavy = WEIGHTS.index("light"), WEIGHTS.index("heavy")
        people = theta[..., : len(PERSONS), :]
        alone = (people[..., w_light, None] * light[..., None, :]
                 + people[..., w_heavy, None] * heavy[..., None, :])
        joint = theta[..., DOERS.index("joint"), w_heavy, None] * heavy
        return capability_outcomes(alone, joint, heavy > 0)

    def sample_outcomes(self, light: np.ndarray, heavy: np.ndarray, n: int,
                        rng: Seed) -> tuple[np.ndarray, np.ndarray]:
        """robot, human outcome samples (cells, n, 2, 2) of scenes holding light[cell, class] and
        heavy[cell, class] objects (classes in OBJECT_CLASSES' order), the same n draws for every cell;
        a pair forms a joint carry of a class where the scene holds a heavy object of it."""
        theta = self.sample(n, rng)[None]
        light = np.asarray(light, dtype=np.float64)[:, None, :]
        heavy = np.asarray(heavy, dtype=np.float64)[:, None, :]
        return self._outcomes(theta, light, heavy)

    def matrix(self, counts: Mapping[str, Mapping[str, float]]) -> OutcomeMatrix:
        """The expected outcome matrix of a scene holding counts[weight][class] objects."""
        light, heavy = (np.array([float(counts[w][c]) for c in OBJECT_CLASSES]) for w in WEIGHTS)
        robot, human = self._outcomes(self.mean(), light, heavy)
        return OutcomeMatrix(robot, human, ACTIONS, ACTIONS)


__all__ = ["DOERS", "WEIGHTS", "CapabilityPosterior"]
