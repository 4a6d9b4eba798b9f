"""A situation's location in interdependence space (the paper's Table 1), from the second moments.

With S_R = BC_R^2 + PC_R^2 + JC_R^2, S_H likewise and S = S_R + S_H:

    alpha_R    = (PC_R^2 + JC_R^2) / S_R                                     (eq. 1)
    alpha_H    = (PC_H^2 + JC_H^2) / S_H
    beta       = 2 (BC_R PC_H + BC_H PC_R + JC_R JC_H) / S                   (eq. 2)
    gamma      = 4 (sigma - nu) / Sum(sit)^2                                 (eq. 3, as printed)
    gamma_star = (sigma - nu) / (2 S)
    delta      = ((BC_R^2 + PC_H^2 + JC_R^2) - (BC_H^2 + PC_R^2 + JC_H^2)) / S   (eq. 4)

    sigma = (JC_R + JC_H)^2 + (JC_R - JC_H)^2 = 2 (JC_R^2 + JC_H^2)
    nu    = (BC_R + PC_H)^2 + (BC_H + PC_R)^2 + (BC_R - PC_H)^2 + (BC_H - PC_R)^2
          = 2 (BC_R^2 + PC_H^2 + BC_H^2 + PC_R^2)         (the cross terms cancel), so
    sigma - nu = 4 (JC_R^2 + JC_H^2) - 2 S.

Why gamma_star: eq. 3 divides by the squared sum of ALL cells, not by the variance. It is therefore
undefined for every zero-sum situation (matching pennies: robot [[1, -1], [-1, 1]], human the negative:
Sum(sit) = 0); it shrinks toward 0 when a constant is added to every outcome (pure joint control, robot
and human [[1, 0], [0, 1]], has gamma = 1; the same with 100 added to every cell has gamma = 2.5e-5);
and it leaves [-1, 1] whenever the cells nearly cancel (robot [[1, -1], [-1, 1]], human
[[1, -1], [-1, 1.2]]: gamma = 1678), which happens for ~80% of matrices with standard-normal cells.
gamma_star = (sigma - nu) / (2 S) normalises by the variance instead: bounded in [-1, 1], unchanged by
shifts and by scaling, +1 for pure joint control and -1 for pure actor/partner control -- the landmarks
eq. 3 is meant to have (all three examples above get gamma_star = 1, 1 and 0.995).

Undefined values (0/0) are NaN in arrays and None in `Location`: alpha of a person whose outcomes never
vary (S_R = 0), beta, delta and gamma_star of a constant situation (S = 0), and gamma when Sum(sit) = 0.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import NamedTuple

import numpy as np

from sitrobot.situation import formulas
from sitrobot.situation.decomposition import Moments

LOCATION_FIELDS = ("alpha_robot", "alpha_human", "beta", "gamma", "gamma_star", "delta")


class LocationArrays(NamedTuple):
    """The location of a batch: float arrays, NaN where a value is 0/0."""

    alpha_robot: np.ndarray
    alpha_human: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    gamma_star: np.ndarray
    delta: np.ndarray


def location_arrays(mo: Moments) -> LocationArrays:
    """Table 1 for a batch of moments (formulas.location); NaN where a value is 0/0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        values = formulas.location(*(np.asarray(x, dtype=np.float64) for x in mo))
    return LocationArrays(*(np.asarray(v, dtype=np.float64) for v in values))


def _defined(value: float) -> float | None:
    return None if math.isnan(value) else value


@dataclass(frozen=True)
class Location:
    """One situation's place in interdependence space; None where the value is 0/0 (undefined).

    alpha_robot, alpha_human in [0, 1]; beta, gamma_star, delta in [-1, 1]; gamma as eq. 3 prints it
    (unbounded). All dimensionless.
    """

    alpha_robot: float | None
    alpha_human: float | None
    beta: float | None
    gamma: float | None
    gamma_star: float | None
    delta: float | None

    @classmethod
    def from_arrays(cls, arrays: LocationArrays, k: int = 0) -> Location:
        return cls(*(_defined(float(np.ravel(a)[k])) for a in arrays))

    def as_tuple(self) -> tuple[float | None, ...]:
        return tuple(getattr(self, name) for name in LOCATION_FIELDS)

    def to_dict(self) -> dict[str, float | None]:
        return asdict(self)
