"""The two orientations of the analysis: `kelley` (default) and `paper`.

kelley
    Kelley & Thibaut's reading: the robot's actor control (BC_R, its BAC matrix) is the main effect of
    the robot's OWN choice (the rows) on its outcomes, its partner control (PC_R) the main effect of the
    human's choice (the columns); for the human the roles are mirrored. max_diff maximises own - other.
paper
    The orientation under which the published Table 3 of Wagner & Arkin is reproduced (all 27 means
    within sampling error, see docs and `sitrobot experiment table3 --convention paper`): the analysis
    treats the robot as the COLUMN chooser while it acts as the row chooser, i.e. it analyses the
    transposed matrices, so BC and PC trade places for both persons; and max_diff maximises the
    absolute difference |own - other|. The best transformation per area is the same under both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Convention:
    """How outcome matrices are oriented for the analysis and how max_diff is read."""

    name: str
    transposed: bool  # analyse robot.T / human.T (the robot seen as the column chooser)
    absolute_max_diff: bool  # max_diff maximises |own - other| instead of own - other
    summary: str

    def orient(self, robot: np.ndarray, human: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The (..., n, m) outcome arrays as the analysis reads them (views, no copy)."""
        if self.transposed:
            return np.swapaxes(robot, -1, -2), np.swapaxes(human, -1, -2)
        return robot, human


KELLEY = Convention("kelley", False, False,
                    "robot's actor control = main effect of its own choice (Kelley & Thibaut)")
PAPER = Convention("paper", True, True,
                   "orientation that reproduces the published Table 3; max_diff = |own - other|")
CONVENTIONS: dict[str, Convention] = {"kelley": KELLEY, "paper": PAPER}


def get_convention(convention: str | Convention) -> Convention:
    """The Convention of that name (or the object itself); ValueError listing the known names."""
    if isinstance(convention, Convention):
        return convention
    try:
        return CONVENTIONS[convention]
    except (KeyError, TypeError):
        raise ValueError(f"unknown convention {convention!r}; known: {', '.join(CONVENTIONS)}") from None
