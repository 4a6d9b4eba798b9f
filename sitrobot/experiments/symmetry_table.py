"""Table 3 with a symmetry axis: the robot's mean outcome per (area, delta bin, partner type, transformation).

For every stratified matrix (sitrobot.experiments.symmetry_sample) the robot acts by each of the nine
transformations on the matrix and its partner acts by each of the nine on the original matrix, seen
from its side (Table 3's procedure with the partner's max_own generalised to every type); the robot's
outcome of each of the 81 pairs is recorded. Per cell and partner type:

    best       the transformation of greatest mean in the cell (ties to the first in the paper's order)
    area_best  the transformation of greatest mean over the whole area, its bins weighed by how often
               random matrices lie in them: what Table 3 would pick for that partner, blind to delta
    gain       mean(best) - mean(area_best) in the cell, with the 95% interval and the p-value of the
               per-matrix paired differences: what reading delta is worth there (in-sample: the best
               of nine is chosen on the same matrices, so the held-out test is the honest measure)

`fit_mappings` turns the table into mappings: f_delta per partner type (area and delta bin -> best)
and the three-area f per partner type (area -> area_best).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sitrobot.experiments.numerical import outcome
from sitrobot.experiments.stats import mean_ci95, means_ci95, paired_p
from sitrobot.experiments.symmetry_sample import Strata
from sitrobot.situation import (
    DEFAULT_MAPPING,
    TRANSFORMATION_NAMES,
    DeltaMapping,
    Mapping,
    decide_batch,
    partner_actions,
)

PARTNER_TYPES = TRANSFORMATION_NAMES  # a partner of type t acts by transformation t


def robot_actions(robot: np.ndarray, human: np.ndarray, convention: str) -> np.ndarray:
    """(robot transformations, N) the robot's action under each transformation, matrices (N, 2, 2);
    ties to the first action (as Table 3's), so no random draw is made."""
    return np.stack([decide_batch(robot, human, convention, transformation=t).actions
                     for t in TRANSFORMATION_NAMES])


def outcomes_against(robot: np.ndarray, mine: np.ndarray, theirs: np.ndarray) -> np.ndarray:
    """(robot transformations, N) the robot's outcome of its actions `mine` (as robot_actions gives)
    against the partner's actions `theirs` (N,); float32 holds the integer outcomes exactly."""
    return np.stack([outcome(robot, actions, theirs) for actions in mine]).astype(np.float32)


def pair_outcomes(robot: np.ndarray, human: np.ndarray, convention: str) -> np.ndarray:
    """(partner types, robot transformations, N) the robot's outcome of each of the 81 pairs."""
    mine = robot_actions(robot, human, convention)
    return np.stack([outcomes_against(robot, mine, partner_actions(robot, human, p, convention=convention))
                     for p in PARTNER_TYPES])


def _first_best(means: np.ndarray) -> np.ndarray:
    """Index of the greatest mean along the last axis; np.argmax gives ties to the first."""
    return np.argmax(means, axis=-1)


def table(strata: Strata, convention: str) -> dict[str, Any]:
    """The table as arrays: means, ci95 (partners, transformations, cells), best, area_best (partners,
    cells) as transformation indices, and the paired gain of best over area_best (partners, cells, 3:
    mean, ci95, p). One partner type at a time, so memory holds 9 outcomes per matrix, not 81."""
    cells = strata.cells
    n_cells, per_cell = strata.robot.shape[:2]
    robot, human = strata.robot.reshape(-1, 2, 2), strata.human.reshape(-1, 2, 2)
    mine = robot_actions(robot, human, convention)
    # an area's bins pooled, each weighed by its share of random matrices within the area
    share = strata.share().reshape(len(cells.base.area_names), cells.bins)
    weights = share / share.sum(axis=1, keepdims=True)
    shape = (len(PARTNER_TYPES), len(TRANSFORMATION_NAMES), n_cells)
    means, ci95 = np.empty(shape), np.empty(shape)
    best = np.empty((len(PARTNER_TYPES), n_cells), dtype=np.int64)
    area_best = np.empty_like(best)
    gain = np.zeros((len(PARTNER_TYPES), n_cells, 3))
    for p, partner in enumerate(PARTNER_TYPES):
        theirs = partner_actions(robot, human, partner, convention=convention)
        values = outcomes_against(robot, mine, theirs).reshape(len(TRANSFORMATION_NAMES), n_cells, per_cell)
        means[p], ci95[p] = means_ci95(values, axis=-1)
        best[p] = _first_best(means[p].T)
        pooled = (means[p].reshape(len(TRANSFORMATION_NAMES), -1, cells.bins) * weights).sum(axis=-1)
        area_best[p] = np.repeat(_first_best(pooled.T), cells.bins)
        for c in range(n_cells):
            a, b = values[best[p, c], c], values[area_best[p, c], c]
            mean, ci, _ = mean_ci95(a - b)
            gain[p, c] = (mean, 0.0 if best[p, c] == area_best[p, c] else ci, paired_p(a, b))
    return {"means": means, "ci95": ci95, "best": best, "area_best": area_best, "gain": gain}


def fit_mappings(cells: DeltaMapping, best: np.ndarray, area_best: np.ndarray
                 ) -> tuple[dict[str, DeltaMapping], dict[str, Mapping]]:
    """(f_delta, f_area) per partner type from the table's best and area_best (partners, cells).

    f_delta names only the cells whose best differs from the paper's f (its base); f_area is the
    paper's partition with f refitted to that partner.
    """
    f_delta, f_area = {}, {}
    base = DEFAULT_MAPPING
    for p, partner in enumerate(PARTNER_TYPES):
        overrides = {}
        for c, area in enumerate(cells.area_names):
            name = TRANSFORMATION_NAMES[int(best[p, c])]
            if name != base.transformation(cells.split(area)[0]):
                overrides[area] = name
        f_delta[partner] = DeltaMapping(base, cells.delta_edges, overrides)
        f_area[partner] = Mapping(f={a: TRANSFORMATION_NAMES[int(area_best[p, i * cells.bins])]
                                     for i, a in enumerate(base.area_names)})
    return f_delta, f_area
