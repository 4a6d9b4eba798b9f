"""A mapping f that reads symmetry: the paper's areas cut further by delta (eq. 4).

The paper's future work (section 6) asks what a situation's symmetry -- the balance of control the
robot and its partner hold over each other -- should change. delta (eq. 4) is +1 when only the robot's
choice moves anyone's outcomes and -1 when only the partner's does. A `DeltaMapping` takes a base
`Mapping` (its thresholds, its three areas and its f) and cuts every area at `delta_edges` into
len(delta_edges) + 1 bins, named ``AREA:dK`` (K = 0 for the lowest delta). Its own `f` names the fine
areas whose transformation differs from the base area's; every other bin keeps the base's f::

    >>> from sitrobot.situation import DeltaMapping, Location
    >>> m = DeltaMapping(delta_edges=(0.0,), f={"l_hh:d0": "max_other"})
    >>> m.area_names
    ('l_l:d0', 'l_l:d1', 'l_hh:d0', 'l_hh:d1', 'l_hl:d0', 'l_hl:d1')
    >>> here = Location(alpha_robot=0.9, alpha_human=0.8, beta=0.3, gamma=None, gamma_star=0.1, delta=-0.4)
    >>> m.area(here), m.transformation(m.area(here)), m.transformation("l_hh:d1")
    ('l_hh:d0', 'max_other', 'max_joint')

It stands wherever a `Mapping` does (decide, decide_batch, analyze_batch, the plug-in's controller):
`area_names`, `area(Location)`, `areas(LocationArrays)`, `transformation(area)`. Bin K holds
edges[K-1] <= delta < edges[K] (the outer bounds are -1 and +1, both included). An undefined delta
(0/0: a constant situation, which is in l_l) counts as 0.
"""

from __future__ import annotations

from collections.abc import Mapping as MappingABC
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from sitrobot.situation.location import Location, LocationArrays
from sitrobot.situation.mapping import DEFAULT_MAPPING, Mapping
from sitrobot.situation.transformations import get_transformation

SEPARATOR = ":d"
UNDEFINED_DELTA = 0.0
# area codes are int8 (as the kernel writes them): 3 areas x 42 bins = 126 codes at most
MAX_BINS = 42


def equal_bins(bins: int) -> tuple[float, ...]:
    """The interior edges of `bins` equal bins over [-1, 1]: equal_bins(4) = (-0.5, 0.0, 0.5)."""
    if isinstance(bins, bool) or not isinstance(bins, int) or not 1 <= bins <= MAX_BINS:
        raise ValueError(f"bins must be an integer 1..{MAX_BINS}, got {bins!r}")
    return tuple(float(e) for e in np.linspace(-1.0, 1.0, bins + 1)[1:-1])


def delta_bins(delta: np.ndarray, edges: tuple[float, ...]) -> np.ndarray:
    """The bin (0 .. len(edges)) of each delta: edges[K-1] <= delta < edges[K]; NaN counts as 0."""
    delta = np.where(np.isnan(delta), UNDEFINED_DELTA, np.asarray(delta, dtype=np.float64))
    return np.searchsorted(np.asarray(edges, dtype=np.float64), delta, side="right")


def _check_edges(edges: Any) -> tuple[float, ...]:
    try:
        values = tuple(float(e) for e in edges)
    except (TypeError, ValueError):
        raise ValueError(f"delta_edges must be a sequence of numbers, got {edges!r}") from None
    if len(values) + 1 > MAX_BINS:
        raise ValueError(f"delta_edges make {len(values) + 1} bins, more than {MAX_BINS}")
    if not all(-1.0 < e < 1.0 for e in values):
        raise ValueError(f"delta_edges must lie strictly inside (-1, 1), got {values}")
    if any(b <= a for a, b in zip(values, values[1:], strict=False)):
        raise ValueError(f"delta_edges must increase strictly, got {values}")
    return values


@dataclass(frozen=True)
class DeltaMapping:
    """The base mapping's areas, each cut into delta bins; f per fine area (default: the base's f).

    base: the paper's partition and f (or any `Mapping`): thresholds, base area names, fallback f.
    delta_edges: interior bin edges of delta, strictly increasing inside (-1, 1); () keeps one bin.
    f: fine area name (``l_hh:d0``) -> transformation name, for the bins that differ from the base.
    """

    base: Mapping = DEFAULT_MAPPING
    delta_edges: tuple[float, ...] = (0.0,)
    f: MappingABC[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.base, Mapping):
            raise ValueError(f"base must be a sitrobot.situation.Mapping, got {type(self.base).__name__}")
        object.__setattr__(self, "delta_edges", _check_edges(self.delta_edges))
        object.__setattr__(self, "f", MappingProxyType(dict(self.f)))
        names = set(self.area_names)
        unknown = [a for a in self.f if a not in names]
        if unknown:
            raise ValueError(f"DeltaMapping f names unknown area(s) {', '.join(map(str, unknown))}; "
                             f"areas: {', '.join(self.area_names)}")
        for name in self.f.values():
            get_transformation(name)  # fails naming the known ones

    @property
    def bins(self) -> int:
        return len(self.delta_edges) + 1

    @property
    def area_names(self) -> tuple[str, ...]:
        """``AREA:dK`` for every base area, then every bin: the code of (area a, bin k) is a * bins + k."""
        return tuple(f"{a}{SEPARATOR}{k}" for a in self.base.area_names for k in range(self.bins))

    def split(self, area: str) -> tuple[str, int]:
        """(base area, delta bin) of a fine area name; ValueError naming the areas otherwise."""
        if area not in self.area_names:
            raise ValueError(f"unknown area {area!r}; areas: {', '.join(self.area_names)}")
        base, _, k = area.rpartition(SEPARATOR)
        return base, int(k)

    def bin_range(self, k: int) -> tuple[float, float]:
        """(lowest, highest) delta of bin k: [-1, 1] at the outside."""
        bounds = (-1.0, *self.delta_edges, 1.0)
        return bounds[k], bounds[k + 1]

    def refine(self, base_codes: np.ndarray, delta: np.ndarray) -> np.ndarray:
        """Fine area codes (int8) from the base mapping's area codes and delta of a batch."""
        codes = np.asarray(base_codes, dtype=np.int64) * self.bins + delta_bins(delta, self.delta_edges)
        return codes.astype(np.int8)

    def areas(self, location: LocationArrays, out: np.ndarray | None = None) -> np.ndarray:
        """Area codes (indices into area_names) of a batch, int8."""
        codes = self.refine(self.base.areas(location), np.asarray(location.delta))
        if out is None:
            return codes
        out[...] = codes
        return out

    def area(self, location: Location) -> str:
        """The fine area name of one location."""
        delta = UNDEFINED_DELTA if location.delta is None else location.delta
        k = int(delta_bins(np.array([delta]), self.delta_edges)[0])
        return f"{self.base.area(location)}{SEPARATOR}{k}"

    def transformation(self, area: str) -> str:
        base, _ = self.split(area)
        return self.f.get(area) or self.base.transformation(base)

    def to_dict(self) -> dict[str, Any]:
        return {"base": self.base.to_dict(), "delta_edges": list(self.delta_edges), "f": dict(self.f)}

    @classmethod
    def from_dict(cls, data: MappingABC[str, Any]) -> DeltaMapping:
        """The inverse of to_dict (a base without area names gets the paper's); ValueError if malformed."""
        try:
            base = data.get("base", {})
            return cls(Mapping(alpha_threshold=float(base.get("alpha_threshold", 0.75)),
                               beta_threshold=float(base.get("beta_threshold", 0.0)),
                               f=base.get("f", DEFAULT_MAPPING.f)),
                       tuple(data.get("delta_edges", (0.0,))), data.get("f", {}))
        except (AttributeError, TypeError) as error:
            raise ValueError(f"not a DeltaMapping dict: {error}") from None
