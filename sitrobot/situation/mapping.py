"""The mapping f from a location in interdependence space to a transformation (section 3.4, Figure 4).

The paper's three areas:
    l_l   low interdependence                          alpha_R <  0.75
    l_hh  high interdependence, high correspondence    alpha_R >= 0.75 and beta >  0
    l_hl  high interdependence, low correspondence     alpha_R >= 0.75 and beta <= 0
and f: l_l -> max_own, l_hh -> max_joint, l_hl -> min_risk.

Undefined values: alpha_R is undefined only when the robot's outcomes never vary, i.e. nothing anyone
does changes them -- the least interdependent case there is -- so the situation is in l_l (and the robot,
acting max_own on a constant matrix, takes its first action). beta can only be undefined when the whole
situation is constant, which makes alpha_R undefined too, so the rule above covers it.

Thresholds and f are data: build `Mapping(alpha_threshold=.., beta_threshold=.., f={...})`, or any
object with `area(location) -> str`, `areas(alpha_robot, beta, ...) -> int codes`, `area_names` and
`transformation(area) -> str` can stand in its place (e.g. the finer learned mappings of
sitrobot.experiments.mapping).
"""

from __future__ import annotations

from collections.abc import Mapping as MappingABC
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from sitrobot.situation import formulas
from sitrobot.situation.location import Location, LocationArrays
from sitrobot.situation.transformations import get_transformation

AREA_NAMES: tuple[str, ...] = ("l_l", "l_hh", "l_hl")


def _frozen(f: MappingABC[str, str]) -> MappingProxyType:
    return MappingProxyType(dict(f))


@dataclass(frozen=True)
class Mapping:
    """The paper's partition of interdependence space into three areas, and f on them.

    alpha_threshold: alpha_R at or above which the robot counts as highly interdependent (0.75).
    beta_threshold: beta above which correspondence counts as high (0).
    f: area name -> transformation name, for each of l_l, l_hh, l_hl.
    """

    alpha_threshold: float = 0.75
    beta_threshold: float = 0.0
    f: MappingABC[str, str] = field(
        default_factory=lambda: _frozen({"l_l": "max_own", "l_hh": "max_joint", "l_hl": "min_risk"})
    )
    area_names: tuple[str, ...] = AREA_NAMES

    def __post_init__(self) -> None:
        object.__setattr__(self, "f", _frozen(self.f))
        missing = [a for a in self.area_names if a not in self.f]
        if missing:
            raise ValueError(f"mapping f lacks area(s) {', '.join(missing)}; "
                             f"areas: {', '.join(self.area_names)}")
        unknown = [a for a in self.f if a not in self.area_names]
        if unknown:
            raise ValueError(f"mapping f names unknown area(s) {', '.join(unknown)}; "
                             f"areas: {', '.join(self.area_names)}")
        for name in self.f.values():
            get_transformation(name)  # fails naming the known ones
        if not (0.0 <= self.alpha_threshold <= 1.0):
            raise ValueError(f"alpha_threshold must lie in [0, 1], got {self.alpha_threshold}")
        if not (-1.0 <= self.beta_threshold <= 1.0):
            raise ValueError(f"beta_threshold must lie in [-1, 1], got {self.beta_threshold}")

    def areas(self, location: LocationArrays, out: np.ndarray | None = None) -> np.ndarray:
        """Area codes (indices into area_names: 0 l_l, 1 l_hh, 2 l_hl) of a batch, int8."""
        codes = formulas.area_code(np.asarray(location.alpha_robot), np.asarray(location.beta),
                                   self.alpha_threshold, self.beta_threshold)
        if out is None:
            return np.asarray(codes, dtype=np.int8)
        out[...] = codes
        return out

    def area(self, location: Location) -> str:
        """The area name of one location."""
        if location.alpha_robot is None or location.alpha_robot < self.alpha_threshold:
            return self.area_names[0]
        beta = location.beta
        return self.area_names[1] if (beta is not None and beta > self.beta_threshold) else self.area_names[2]

    def transformation(self, area: str) -> str:
        try:
            return self.f[area]
        except KeyError:
            raise ValueError(f"unknown area {area!r}; areas: {', '.join(self.area_names)}") from None

    def to_dict(self) -> dict:
        return {"alpha_threshold": self.alpha_threshold, "beta_threshold": self.beta_threshold,
                "f": dict(self.f)}


DEFAULT_MAPPING = Mapping()
