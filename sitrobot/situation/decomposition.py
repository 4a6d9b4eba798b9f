"""Kelley & Thibaut's deconstruction of an outcome matrix (the paper's Figure 3) and its components.

Every function works on arrays with any leading batch axes: ``robot`` and ``human`` are (..., n, m) with
the robot choosing the row and the human the column, already oriented by the convention.

For a person, the raw matrix is grand mean + BAC (main effect of the person's own choice) + MPC (main
effect of the partner's choice) + MJC (the interaction). For a 2x2 matrix the signed components are
closed forms (row chooser with cells [[a, b], [c, d]]):

    BC = ((a + b) - (c + d)) / 2,   PC = ((a + c) - (b + d)) / 2,   JC = ((a + d) - (b + c)) / 2

and for the column chooser BC and PC swap roles. For n x m matrices the location formulas only need
SECOND MOMENTS: BC_R^2 is the sum over the cells of the squared BAC matrix, BC_R * PC_H the cell-wise
inner product of the robot's BAC with the human's MPC, and so on; on a 2x2 matrix these equal the
products of the closed forms exactly (each BAC cell is +-BC/2).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from sitrobot.situation import formulas

# A sum of squares below this fraction of the raw cells' sum of squares is rounding residue of the
# mean subtractions (~machine epsilon squared), i.e. the person's outcomes never vary: exactly 0.
_RELATIVE_ZERO = 1e-24


@dataclass(frozen=True)
class PersonDecomposition:
    """One person's raw matrix split as grand_mean + bac + mpc + mjc (arrays (..., n, m))."""

    grand_mean: np.ndarray  # (...,)
    bac: np.ndarray  # bilateral actor control: main effect of the person's own choice
    mpc: np.ndarray  # mutual partner control: main effect of the partner's choice
    mjc: np.ndarray  # mutual joint control: the interaction

    def reconstruct(self) -> np.ndarray:
        return self.grand_mean[..., None, None] + self.bac + self.mpc + self.mjc


def decompose_person(values: np.ndarray, own_axis: int) -> PersonDecomposition:
    """Two-way decomposition of one person's outcomes; own_axis -2 for the row chooser, -1 for columns."""
    values = np.asarray(values, dtype=np.float64)
    grand = values.mean(axis=(-2, -1))
    row_effect = values.mean(axis=-1, keepdims=True) - grand[..., None, None]  # (..., n, 1)
    col_effect = values.mean(axis=-2, keepdims=True) - grand[..., None, None]  # (..., 1, m)
    rows = np.broadcast_to(row_effect, values.shape)
    cols = np.broadcast_to(col_effect, values.shape)
    interaction = values - grand[..., None, None] - rows - cols
    own, partner = (rows, cols) if own_axis in (-2, values.ndim - 2) else (cols, rows)
    return PersonDecomposition(grand, np.array(own), np.array(partner), interaction)


def decompose(robot: np.ndarray, human: np.ndarray) -> tuple[PersonDecomposition, PersonDecomposition]:
    """(robot's, human's) decomposition; the robot chooses rows, the human columns."""
    return decompose_person(robot, own_axis=-2), decompose_person(human, own_axis=-1)


class Components2x2(NamedTuple):
    """Signed 2x2 components of both persons, arrays of the batch shape."""

    bc_r: np.ndarray
    pc_r: np.ndarray
    jc_r: np.ndarray
    bc_h: np.ndarray
    pc_h: np.ndarray
    jc_h: np.ndarray
    total: np.ndarray  # Sum(sit): all eight cells of the situation


class Moments(NamedTuple):
    """Second moments the location formulas need, and the cell total; arrays of the batch shape."""

    bc_r2: np.ndarray  # BC_R^2 (sum of squares of the robot's BAC matrix)
    pc_r2: np.ndarray
    jc_r2: np.ndarray
    bc_h2: np.ndarray
    pc_h2: np.ndarray
    jc_h2: np.ndarray
    bc_r_pc_h: np.ndarray  # BC_R * PC_H (inner product of the robot's BAC and the human's MPC)
    bc_h_pc_r: np.ndarray  # BC_H * PC_R
    jc_r_jc_h: np.ndarray  # JC_R * JC_H
    total: np.ndarray  # Sum(sit), the cell-by-cell sum of both persons' outcomes


def components_2x2(robot: np.ndarray, human: np.ndarray) -> Components2x2:
    """The closed-form signed components of (..., 2, 2) matrices (formulas.components_2x2)."""
    robot = np.asarray(robot, dtype=np.float64)
    human = np.asarray(human, dtype=np.float64)
    if robot.shape[-2:] != (2, 2) or human.shape != robot.shape:
        raise ValueError(f"closed-form components need 2x2 matrices, got {robot.shape} and {human.shape}")
    return Components2x2(*formulas.components_2x2(
        robot[..., 0, 0], robot[..., 0, 1], robot[..., 1, 0], robot[..., 1, 1],
        human[..., 0, 0], human[..., 0, 1], human[..., 1, 0], human[..., 1, 1]))


def moments_from_components(c: Components2x2) -> Moments:
    """Squares and cross products of the signed 2x2 components (formulas.moments_2x2)."""
    return Moments(*formulas.moments_2x2(*c))


def moments_general(robot: np.ndarray, human: np.ndarray) -> Moments:
    """Second moments of (..., n, m) matrices from the full decomposition (sums over cells)."""
    robot = np.asarray(robot, dtype=np.float64)
    human = np.asarray(human, dtype=np.float64)
    r, h = decompose(robot, human)

    def ss(x: np.ndarray) -> np.ndarray:
        return np.sum(x * x, axis=(-2, -1))

    def ip(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.sum(x * y, axis=(-2, -1))

    scale_r = np.sum(robot * robot, axis=(-2, -1))
    scale_h = np.sum(human * human, axis=(-2, -1))
    squares = []
    for part, scale in ((r.bac, scale_r), (r.mpc, scale_r), (r.mjc, scale_r),
                        (h.bac, scale_h), (h.mpc, scale_h), (h.mjc, scale_h)):
        value = ss(part)
        squares.append(np.where(value <= _RELATIVE_ZERO * scale, 0.0, value))
    cross = []
    for x, y, sx, sy in ((r.bac, h.mpc, squares[0], squares[4]), (h.bac, r.mpc, squares[3], squares[1]),
                         (r.mjc, h.mjc, squares[2], squares[5])):
        # an inner product with a part that is only rounding residue is 0 as well
        cross.append(np.where((sx == 0) | (sy == 0), 0.0, ip(x, y)))
    total = np.sum(robot, axis=(-2, -1)) + np.sum(human, axis=(-2, -1))
    return Moments(*squares, *cross, total)


def components_dict_2x2(c: Components2x2, k: int = 0) -> dict[str, float]:
    """The signed components of batch element k as plain floats."""
    return {name: float(np.ravel(getattr(c, name))[k])
            for name in ("bc_r", "pc_r", "jc_r", "bc_h", "pc_h", "jc_h")}


def moments_dict(m: Moments, k: int = 0) -> dict[str, float]:
    """The second moments of batch element k as plain floats."""
    return {name: float(np.ravel(getattr(m, name))[k]) for name in Moments._fields}
