"""A decision as observation arrays: what the wrapper and the composer observables both publish.

Four entries, named with a prefix (default ``"situation"``):

* ``<prefix>_location``: float64 (5,), `LOCATION_KEYS` = (alpha_robot, alpha_human, beta, gamma_star,
  delta): alpha in [0, 1], the others in [-1, 1]; NaN where a value is 0/0 (and all NaN before the
  episode's first decision). gamma_star stands for eq. 3's gamma, which is unbounded (it divides by the
  squared sum of all cells; see sitrobot.situation.location) and would make a poor observation;
  the printed gamma is still in `DecisionRecord.location`;
* ``<prefix>_area``: int64 (), the area's index in the mapping's ``area_names`` (-1 before the first
  decision); for the paper's mapping 0 l_l, 1 l_hh, 2 l_hl (`area_name(code)`);
* ``<prefix>_transformation``: int64 (), the transformation's index in
  `sitrobot.situation.known_transformations()` (the paper's nine first, then max_abs_diff, then those
  registered by the user; -1 ...) (`transformation_name(code)`);
* ``<prefix>_action``: int64 (), the chosen robot action (a row of the matrix; -1 ...).

Names rather than indices are in `DecisionRecord` (hooks) and in `SituationController.totals`. The codes
are listed for users in docs/plugin.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from dm_env import specs

from sitrobot.situation import DEFAULT_MAPPING, known_transformations

from .controller import DecisionRecord

KEYS = ("location", "area", "transformation", "action")
# the location's entries in the observation: every one bounded (gamma_star rather than eq. 3's gamma)
LOCATION_KEYS = ("alpha_robot", "alpha_human", "beta", "gamma_star", "delta")


def area_names(mapping: Any = None) -> tuple[str, ...]:
    """The areas of interdependence space the mapping tells apart, in its order (the index's meaning)."""
    return tuple((mapping or DEFAULT_MAPPING).area_names)


def transformation_names() -> tuple[str, ...]:
    """Every transformation's name, registered ones appended, in the situation module's order."""
    return known_transformations()


def _index(name: str, names: tuple[str, ...]) -> int:
    return names.index(name) if name in names else -1


def _decoded(code: Any, names: tuple[str, ...], what: str) -> str | None:
    value = int(code)
    if value == -1:
        return None
    if not 0 <= value < len(names):
        raise ValueError(f"{what} code {value} is not one of -1 (no decision yet) and 0..{len(names) - 1}")
    return names[value]


def area_name(code: Any, mapping: Any = None) -> str | None:
    """The area an observation's ``<prefix>_area`` code stands for (None for -1: no decision yet)."""
    return _decoded(code, area_names(mapping), "area")


def transformation_name(code: Any) -> str | None:
    """The transformation a ``<prefix>_transformation`` code stands for (None for -1)."""
    return _decoded(code, transformation_names(), "transformation")


def decision_arrays(record: DecisionRecord | None, mapping: Any = None,
                    prefix: str = "situation") -> dict[str, np.ndarray | np.int64]:
    """The observation entries for `record` (None: no decision yet)."""
    if record is None:
        location = np.full(len(LOCATION_KEYS), np.nan)
        area = transformation = action = -1
    else:
        values = record.location.to_dict()
        location = np.array([np.nan if values[k] is None else values[k] for k in LOCATION_KEYS],
                            dtype=np.float64)
        area = _index(record.area, area_names(mapping))
        transformation = _index(record.transformation, transformation_names())
        action = record.action_index
    return {f"{prefix}_location": location, f"{prefix}_area": np.int64(area),
            f"{prefix}_transformation": np.int64(transformation), f"{prefix}_action": np.int64(action)}


def decision_specs(prefix: str = "situation") -> dict[str, specs.Array]:
    """dm_env specs of the entries `decision_arrays` returns."""
    return {
        f"{prefix}_location": specs.Array((len(LOCATION_KEYS),), np.float64, f"{prefix}_location"),
        f"{prefix}_area": specs.Array((), np.int64, f"{prefix}_area"),
        f"{prefix}_transformation": specs.Array((), np.int64, f"{prefix}_transformation"),
        f"{prefix}_action": specs.Array((), np.int64, f"{prefix}_action"),
    }
