"""The nine transformations of the paper's section 3.4 (Table 2) and action selection.

A transformation maps the situation (robot's and human's outcomes, arrays (..., n, m), robot = rows) to
the robot's EFFECTIVE matrix (..., n, m); the robot then takes the action (row) of the cell with the
greatest effective outcome. Every function works on a whole batch at once.

    max_own    R               egoism: no change
    min_own    -R
    max_other  H               altruism: the partner's outcomes replace one's own
    min_other  -H
    max_joint  R + H           cooperation
    min_joint  -(R + H)
    max_diff   R - H           competition: relative gain (|R - H| under the `paper` convention)
    min_diff   -|R - H|        fairness: least disparity
    min_risk   min_j R[i, j]   risk aversion: every cell of row i holds that action's guaranteed outcome

Users add their own with `register_transformation(name, function)`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Transformation = Callable[[np.ndarray, np.ndarray], np.ndarray]


def max_own(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    return np.array(robot, dtype=np.float64)


def min_own(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    return -np.asarray(robot, dtype=np.float64)


def max_other(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    return np.array(human, dtype=np.float64)


def min_other(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    return -np.asarray(human, dtype=np.float64)


def max_joint(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    return np.add(robot, human, dtype=np.float64)


def min_joint(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    return -np.add(robot, human, dtype=np.float64)


def max_diff(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    return np.subtract(robot, human, dtype=np.float64)


def max_abs_diff(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    """max_diff as the paper's numbers read it: the greatest absolute difference |own - other|."""
    return np.abs(np.subtract(robot, human, dtype=np.float64))


def min_diff(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    return -np.abs(np.subtract(robot, human, dtype=np.float64))


def min_risk(robot: np.ndarray, human: np.ndarray) -> np.ndarray:
    robot = np.asarray(robot, dtype=np.float64)
    return np.broadcast_to(robot.min(axis=-1, keepdims=True), robot.shape).copy()


# The nine transformations of the paper, in its order.
TRANSFORMATION_NAMES: tuple[str, ...] = (
    "max_own", "min_own", "max_other", "min_other", "max_joint", "min_joint", "max_diff", "min_diff",
    "min_risk",
)

_REGISTRY: dict[str, Transformation] = {
    "max_own": max_own, "min_own": min_own, "max_other": max_other, "min_other": min_other,
    "max_joint": max_joint, "min_joint": min_joint, "max_diff": max_diff, "min_diff": min_diff,
    "min_risk": min_risk, "max_abs_diff": max_abs_diff,
}


def register_transformation(name: str, function: Transformation, *, replace: bool = False) -> None:
    """Make `function(robot, human) -> effective` (arrays (..., n, m)) available under `name`."""
    if not isinstance(name, str) or not name.isidentifier():
        raise ValueError(f"a transformation name must be an identifier, got {name!r}")
    if not callable(function):
        raise ValueError(f"transformation {name!r} must be callable")
    if name in _REGISTRY and not replace:
        raise ValueError(f"transformation {name!r} already exists (pass replace=True to replace it)")
    _REGISTRY[name] = function


def known_transformations() -> tuple[str, ...]:
    return tuple(_REGISTRY)


def get_transformation(name: str) -> Transformation:
    """The function registered as `name`; ValueError listing the known names otherwise."""
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown transformation {name!r}; known: {', '.join(_REGISTRY)}") from None


def resolve_name(name: str, absolute_max_diff: bool) -> str:
    """The registered function a convention uses for `name` (max_diff -> max_abs_diff under `paper`)."""
    return "max_abs_diff" if (absolute_max_diff and name == "max_diff") else name


def apply(name: str, robot: np.ndarray, human: np.ndarray, absolute_max_diff: bool = False) -> np.ndarray:
    """The effective matrices (..., n, m) of transformation `name`, checked for shape."""
    function = get_transformation(resolve_name(name, absolute_max_diff))
    effective = np.asarray(function(robot, human), dtype=np.float64)
    if effective.shape != np.shape(robot):
        raise ValueError(f"transformation {name!r} returned shape {effective.shape}, "
                         f"expected {np.shape(robot)}")
    return effective


def select_actions(effective: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
    """Robot action (row) of the greatest effective cell of each (..., n, m) matrix -> int array (...).

    Ties go to the lowest row index, or, with `rng`, uniformly at random among the tied rows.
    """
    effective = np.asarray(effective, dtype=np.float64)
    if effective.ndim < 2:
        raise ValueError(f"an effective matrix must be at least 2-D, got shape {effective.shape}")
    n, m = effective.shape[-2:]
    if rng is None:
        flat = effective.reshape(*effective.shape[:-2], n * m)
        return np.argmax(flat, axis=-1) // m  # first maximal cell in row-major order: lowest row
    row_best = effective.max(axis=-1)
    tied = row_best == row_best.max(axis=-1, keepdims=True)
    keys = np.where(tied, rng.random(tied.shape), -1.0)
    return np.argmax(keys, axis=-1)


def select_action(effective: np.ndarray, rng: np.random.Generator | None = None) -> int:
    """The robot action (row index) of the greatest cell of one effective matrix (n, m)."""
    effective = np.asarray(effective, dtype=np.float64)
    if effective.ndim != 2:
        raise ValueError(f"select_action takes one (n, m) matrix, got shape {effective.shape}")
    return int(select_actions(effective, rng))
