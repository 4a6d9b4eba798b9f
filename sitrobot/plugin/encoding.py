"""A decision as observation arrays: what the wrapper and the composer observables both publish.

Four entries, named with a prefix (default ``"situation"``):

* ``<prefix>_location``: float64 (6,), (alpha_robot, alpha_human, beta, gamma, gamma_star, delta),
  NaN where a value is 0/0 (and all NaN before the episode's first decision);
* ``<prefix>_area``: int64 (), the area's index in the mapping's ``area_names`` (-1 before the first
  decision); for the paper's mapping 0 l_l, 1 l_hh, 2 l_hl;
* ``<prefix>_transformation``: int64 (), the transformation's index in
  `sitrobot.situation.known_transformations()` (the paper's nine first, registered ones after; -1 ...);
* ``<prefix>_action``: int64 (), the chosen robot action (a row of the matrix; -1 ...).

Names rather than indices are in `DecisionRecord` (hooks) and in `SituationController.totals`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from dm_env import specs

from sitrobot.situation import DEFAULT_MAPPING, LOCATION_FIELDS, known_transformations

from .controller import DecisionRecord

KEYS = ("location", "area", "transformation", "action")


def area_names(mapping: Any = None) -> tuple[str, ...]:
    """The areas of interdependence space the mapping tells apart, in its order (the index's meaning)."""
    return tuple((mapping or DEFAULT_MAPPING).area_names)


def transformation_names() -> tuple[str, ...]:
    """Every transformation's name, registered ones appended, in the situation module's order."""
    return known_transformations()


def _index(name: str, names: tuple[str, ...]) -> int:
    return names.index(name) if name in names else -1


def decision_arrays(record: DecisionRecord | None, mapping: Any = None,
                    prefix: str = "situation") -> dict[str, np.ndarray | np.int64]:
    """The observation entries for `record` (None: no decision yet)."""
    if record is None:
        location = np.full(len(LOCATION_FIELDS), np.nan)
        area = transformation = action = -1
    else:
        location = np.array([np.nan if v is None else v for v in record.location_tuple()], dtype=np.float64)
        area = _index(record.area, area_names(mapping))
        transformation = _index(record.transformation, transformation_names())
        action = record.action_index
    return {f"{prefix}_location": location, f"{prefix}_area": np.int64(area),
            f"{prefix}_transformation": np.int64(transformation), f"{prefix}_action": np.int64(action)}


def decision_specs(prefix: str = "situation") -> dict[str, specs.Array]:
    """dm_env specs of the entries `decision_arrays` returns."""
    return {
        f"{prefix}_location": specs.Array((len(LOCATION_FIELDS),), np.float64, f"{prefix}_location"),
        f"{prefix}_area": specs.Array((), np.int64, f"{prefix}_area"),
        f"{prefix}_transformation": specs.Array((), np.int64, f"{prefix}_transformation"),
        f"{prefix}_action": specs.Array((), np.int64, f"{prefix}_action"),
    }
