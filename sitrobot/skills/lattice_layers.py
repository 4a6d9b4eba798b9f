"""The lattice planner's occupancy, filled a tile at a time as its compiled search reaches it.

The dense layers (`LatticePlanner`'s reference: per angle, every cell's answer to whether the
footprint placed there touches a prop, another robot's disc or the bounds) cost some 10^5 overlap
tests per prop, while a carrier's search reaches a few hundred to some 17,000 of the 32 x 12,000
(angle, cell) states. `LazyLayers` holds what the tests need and the layers as far as they are
filled: a tile (`TILE` x `TILE` cells, every angle) is filled, by the same compiled tests on the
same numbers (`sitrobot.skills.footprint_kernels.fill_tile`), the first time the search or the
planner reads a cell of it, so each cell comes out as the dense layers have it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sitrobot.skills.planner import Disc, GridPlanner, Rect

TILE = 12  # cells per side of a tile: 0.8 m on the arena's 0.1 m grid, about a carrier's turning room


@dataclass
class PlacedFootprint:
    """The footprint's parts placed at every angle (`GridPlanner.placed_stack`): each part's centre
    offset from the cell's, its yaw's cosine and sine (P, A), its half extents (P, 2) and half
    diagonal [m] (P,)."""

    ox: np.ndarray
    oy: np.ndarray
    ca: np.ndarray
    sa: np.ndarray
    halves: np.ndarray
    radii: tuple[float, ...]

    @classmethod
    def of(cls, grid: GridPlanner, parts: Sequence[Rect], angles: Sequence[float]) -> PlacedFootprint:
        ox, oy, ca, sa, halves, radii = grid.placed_stack(parts, angles)
        return cls(ox, oy, ca, sa, halves, tuple(radii))


def _obstacle_rows(grid: GridPlanner, obstacles: Sequence[tuple[Rect | Disc, PlacedFootprint]], angles: int,
                   width: int) -> tuple[np.ndarray, ...]:
    """The compiled fill's arrays for `obstacles` (each with the footprint placed for it): their rows
    (G, width), the placed footprints stacked (G, P, A) x 4 and (G, P, 2), and the windows (G, P, 4)."""
    from sitrobot.skills import footprint_kernels as kernels

    parts = obstacles[0][1].ox.shape[0] if obstacles else 0
    if not obstacles:
        empty = np.zeros((0, parts, angles))
        return (np.zeros((0, width)), empty, empty, empty, empty, np.zeros((0, parts, 2)),
                np.zeros((0, parts, 4), dtype=np.int64))
    is_rect = isinstance(obstacles[0][0], Rect)
    rows = kernels.rects_array([o for o, _ in obstacles]) if is_rect else kernels.discs_array(
        [o for o, _ in obstacles])
    x_min, _, y_min, _ = grid.bounds
    windows = []
    for obstacle, placed in obstacles:
        # how near an obstacle's centre may come to a part's: as `GridPlanner.obstacle_blocks` adds them
        own = math.hypot(obstacle.half_x, obstacle.half_y) if isinstance(obstacle, Rect) else obstacle.radius
        reaches = np.array([own + radius for radius in placed.radii])
        windows.append(kernels.union_windows(grid.nx, grid.ny, float(x_min), float(y_min),
                                             float(grid.resolution), placed.ox, placed.oy, reaches,
                                             float(obstacle.x), float(obstacle.y)))
    stacked = tuple(np.ascontiguousarray(np.stack([getattr(placed, name) for _, placed in obstacles]))
                    for name in ("ox", "oy", "ca", "sa", "halves"))
    return (np.ascontiguousarray(rows), *stacked, np.ascontiguousarray(np.stack(windows)))


class LazyLayers:
    """The (angles, nx * ny) occupancy of one plan, filled tile by tile.

    Args:
        grid: the planner's grid.
        angles: how many angles the layers hold (the lattice's headings, then its turns' halfway ones).
        bounds_lines: where the footprint crosses the bounds, per angle and row (A, nx) and per angle
            and column (A, ny) (`GridPlanner.bounds_lines`).
        rects: the props, each with the footprint placed for it (a prop keeps the footprint its
            occupancy was first computed for: `LatticePlanner`'s kept occupancy).
        discs: the other robots' discs, with the footprint placed for them.
    """

    def __init__(self, grid: GridPlanner, angles: int, bounds_lines: tuple[np.ndarray, np.ndarray],
                 rects: Sequence[tuple[Rect, PlacedFootprint]],
                 discs: Sequence[tuple[Disc, PlacedFootprint]]) -> None:
        self.nx, self.ny = grid.nx, grid.ny
        self.tile = TILE
        self.tiles_y = -(-self.ny // TILE)
        self.occupied = np.zeros((angles, self.nx * self.ny), dtype=bool)
        self.done = np.zeros(-(-self.nx // TILE) * self.tiles_y, dtype=bool)
        xs, ys = grid.centre_arrays()
        rows, columns = (np.ascontiguousarray(lines) for lines in bounds_lines)
        self.scene = (xs, ys, rows, columns, *_obstacle_rows(grid, rects, angles, 6),
                      *_obstacle_rows(grid, discs, angles, 3))

    def fill(self, cells: Sequence[int] | np.ndarray) -> None:
        """Fill every tile that holds one of the flat cells `cells` (i * ny + j)."""
        from sitrobot.skills import footprint_kernels as kernels

        flat = np.asarray(cells, dtype=np.int64).reshape(-1)
        done, scene, tile, tiles_y = self.kernel_args
        kernels.fill_cells(flat, self.occupied, done, scene, tile, tiles_y, self.nx, self.ny)

    def dense(self) -> np.ndarray:
        """Every tile filled: the whole (angles, nx * ny) occupancy."""
        self.fill(np.arange(self.nx * self.ny))
        return self.occupied

    @property
    def kernel_args(self) -> tuple[np.ndarray, tuple, int, int]:
        """What the compiled search fills tiles with: (done, scene, tile, tiles_y)."""
        return self.done, self.scene, self.tile, self.tiles_y
