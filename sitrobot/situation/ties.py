"""Step 6 of Figure 5 when several robot actions are equally good: the tie rules, and the partner model.

The robot takes the row of the effective matrix's greatest cell. When several rows hold that greatest
value, the tie rule decides:

    first     the lowest row index (the rule the paper's numbers need: its Table 3 is reproduced with
              "ties to the first", see sitrobot.situation.conventions)
    partner   among the tied rows, the one whose effective outcome is greatest in the column the partner
              is predicted to take -- its max_own action on the ORIGINAL matrix (the greatest cell of
              its own outcomes; `partner_actions`); rows still tied after that go to the first

With an `rng`, rows still tied at the end are broken uniformly at random instead of to the first.

Why `partner`: in the dependent Figure 1 situation with as many victims as hazards (V = H), max_joint
gives [[1.5 H, 0], [0, 1.5 V]]; "first" sends the robot to clean up while its partner, acting max_own,
rescues, and both lone lifts fail. The predicted partner column separates the tied rows: the robot joins the
partner's action, which is what max_joint's preference for the pair's outcome asks for.
"""

from __future__ import annotations

import numpy as np

from sitrobot.situation.transformations import apply, select_actions

TIE_RULES: tuple[str, ...] = ("first", "partner")


def check_tie(tie: str) -> str:
    """`tie` itself when it is a known rule; ValueError naming the known rules otherwise."""
    if not isinstance(tie, str) or tie not in TIE_RULES:
        raise ValueError(f"unknown tie rule {tie!r}; known: {', '.join(TIE_RULES)}")
    return tie


def partner_actions(
    robot: np.ndarray,
    human: np.ndarray,
    transformation: str = "max_own",
    rng: np.random.Generator | None = None,
    absolute_max_diff: bool = False,
) -> np.ndarray:
    """The human's action (column) of (..., n, m) matrices when it acts by a fixed transformation on the
    original matrix, seen from its side (as decide(m.swapped(), transformation=...)); int array (...)."""
    robot = np.asarray(robot, dtype=np.float64)
    human = np.asarray(human, dtype=np.float64)
    # swapped(): the human becomes the row chooser of the transposed matrices
    effective = apply(transformation, np.swapaxes(human, -1, -2), np.swapaxes(robot, -1, -2),
                      absolute_max_diff)
    return select_actions(effective, rng)


def select_actions_tied(
    effective: np.ndarray,
    robot: np.ndarray,
    human: np.ndarray,
    tie: str = "first",
    rng: np.random.Generator | None = None,
) -> np.ndarray:
    """The robot's action (row) of each (..., n, m) effective matrix under tie rule `tie`; int (...).

    `robot` and `human` are the original outcomes (same shape): the `partner` rule predicts the partner
    from them. Draws from `rng` exactly as `select_actions` does (one uniform per row), so a seeded
    controller consumes its stream the same way under either rule.
    """
    check_tie(tie)
    if tie == "first":
        return select_actions(effective, rng)
    effective = np.asarray(effective, dtype=np.float64)
    if effective.ndim < 2 or np.shape(robot) != effective.shape or np.shape(human) != effective.shape:
        raise ValueError(f"effective {effective.shape}, robot {np.shape(robot)} and human "
                         f"{np.shape(human)} outcomes must have one shape (..., n, m)")
    column = partner_actions(robot, human)  # (...,)
    row_best = effective.max(axis=-1)  # (..., n)
    tied = row_best == row_best.max(axis=-1, keepdims=True)
    index = np.broadcast_to(column[..., None, None], (*effective.shape[:-1], 1))
    against = np.take_along_axis(effective, index, axis=-1)[..., 0]  # (..., n): in the partner's column
    against = np.where(tied, against, -np.inf)
    best = against == against.max(axis=-1, keepdims=True)
    if rng is None:
        return np.argmax(best, axis=-1)  # the first of the rows still tied
    keys = np.where(best, rng.random(best.shape), -1.0)
    return np.argmax(keys, axis=-1)
