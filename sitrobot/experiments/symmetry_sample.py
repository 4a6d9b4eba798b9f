"""Random matrices stratified by area and by symmetry (delta, eq. 4), for the symmetry experiment.

Section 3.4's random matrices (sitrobot.experiments.numerical.random_matrices) are drawn in blocks and
each is put in its cell -- its area of the paper's mapping and its delta bin, i.e. its area of a
`DeltaMapping` -- and kept, in draw order, while the cell holds fewer than `per_cell`. Every cell thus
holds matrices from the paper's distribution conditioned on the cell (rejection sampling), however
rare the cell. The share of ALL draws that fell in each cell estimates how often random matrices lie
there: it weighs the bins when an area's bins are pooled back into the whole area.

With 24 outcome values and 8 equal bins the rarest cell (l_l, delta < -0.75) holds about 1.4 % of
random matrices, and l_hh / l_hl lean to negative delta (the partner's control) while l_l leans to
positive delta: alpha_R >= 0.75 means the partner's choice moves most of the robot's outcomes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.experiments.numerical import MAX_MATRICES, random_matrices
from sitrobot.situation import DeltaMapping, analyze_batch

BLOCK = 65_536  # matrices drawn (and analysed) at a time; fixed, so a seed gives the same sample


@dataclass(frozen=True)
class Strata:
    """The kept matrices of every cell: cell c = area * bins + delta bin, as DeltaMapping codes it.

    robot, human: (cells, per_cell, 2, 2) outcomes; drawn: matrices drawn in all; natural: (cells,) how
    many of the drawn matrices fell in each cell (kept or not).
    """

    cells: DeltaMapping
    robot: np.ndarray
    human: np.ndarray
    drawn: int
    natural: np.ndarray

    @property
    def per_cell(self) -> int:
        return int(self.robot.shape[1])

    def share(self) -> np.ndarray:
        """(cells,) the share of random matrices that lie in each cell (an estimate from `natural`)."""
        return self.natural / self.drawn


def cell_label(cells: DeltaMapping, code: int) -> str:
    """``l_hh delta [-1.00, -0.75)``: how messages and tables name a cell."""
    area, k = cells.split(cells.area_names[code])
    lo, hi = cells.bin_range(k)
    return f"{area} delta [{lo:+.2f}, {hi:+.2f}{']' if k == cells.bins - 1 else ')'}"


def draw_stratified(rng: np.random.Generator, per_cell: int, cells: DeltaMapping, convention: str,
                    limit: int = MAX_MATRICES, block: int = BLOCK) -> Strata:
    """Random matrices kept in draw order until every cell of `cells` holds per_cell.

    UsageError naming the cells still short when `limit` matrices have been drawn (a bin too narrow,
    or one random matrices almost never reach).
    """
    n_cells = len(cells.area_names)
    robot = np.empty((n_cells, per_cell, 2, 2))
    human = np.empty((n_cells, per_cell, 2, 2))
    counts = np.zeros(n_cells, dtype=np.int64)
    natural = np.zeros(n_cells, dtype=np.int64)
    drawn = 0
    while counts.min() < per_cell:
        if drawn >= limit:
            short = [f"{cell_label(cells, int(c))} holds {counts[c]:,}"
                     for c in np.flatnonzero(counts < per_cell)]
            raise UsageError(f"after {drawn:,} random matrices some cells still hold fewer than the "
                             f"{per_cell:,} asked: {'; '.join(short)}; ask fewer per cell or fewer bins")
        r, h = random_matrices(rng, block)
        codes = analyze_batch(r, h, convention, mapping=cells).areas
        drawn += block
        natural += np.bincount(codes, minlength=n_cells)
        for c in np.flatnonzero(counts < per_cell):
            chosen = np.flatnonzero(codes == c)[:per_cell - counts[c]]
            robot[c, counts[c]:counts[c] + len(chosen)] = r[chosen]
            human[c, counts[c]:counts[c] + len(chosen)] = h[chosen]
            counts[c] += len(chosen)
    return Strata(cells, robot, human, drawn, natural)
