"""A grid path planner (A*) for the differential-drive base among rectangular and disc obstacles.

The disaster area is cluttered (objects 0.3 m apart), where a purely reactive controller stalls in
local minima; so a behaviour plans a path on an occupancy grid whose obstacles are grown by the robot's
half-width (configuration space of a disc robot), shortens it by line-of-sight, and follows it with the
unicycle controller. The search and the shortening are compiled (`sitrobot.skills.grid_search`); the
same in numpy and heapq is kept as the reference they match (`GridPlanner(search="reference")`). A plan
on the 12 m x 10 m arena at 0.1 m takes well under a millisecond.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

# "compiled": the A* and the shortcut in numba (`sitrobot.skills.grid_search`); "reference": the same
# in Python and numpy, which the compiled one must match cell for cell
GRID_SEARCHES = ("compiled", "reference")
RECT_BLOCKS_KEPT = 512  # `GridPlanner.occupancy`'s kept obstacle masks, before it starts afresh
WALL_RADII_KEPT = 16  # inflate radii whose wall cells a planner keeps (a carry asks for one per prop)
# weighted A* (x1.5): a few percent longer paths at most, far fewer expansions in clutter
HEURISTIC_WEIGHT = 1.5
# the compiled search's heuristic is exact up to this many cells a side (`grid_search`); past it the
# reference searches
MAX_COMPILED_CELLS = 400


@dataclass(frozen=True)
class Rect:
    """An obstacle rectangle: centre (x, y) [m], yaw [rad], half extents along its own x and y [m]."""

    x: float
    y: float
    yaw: float
    half_x: float
    half_y: float


@dataclass(frozen=True)
class Disc:
    """A disc obstacle: centre (x, y) [m] and radius [m]."""

    x: float
    y: float
    radius: float


class GridPlanner:
    """8-connected A* on a grid over the rectangle `bounds` = (x_min, x_max, y_min, y_max) [m].

    Args:
        bounds: the free floor (inside the walls) [m].
        resolution: cell size [m].
    """

    def __init__(self, bounds: tuple[float, float, float, float], resolution: float = 0.1,
                 search: str = "compiled"):
        if search not in GRID_SEARCHES:
            raise ValueError(f"grid search must be one of {', '.join(GRID_SEARCHES)}, got {search!r}")
        self.search = search
        self.bounds = bounds
        self.resolution = resolution
        x_min, x_max, y_min, y_max = bounds
        self.nx = int(math.ceil((x_max - x_min) / resolution))
        self.ny = int(math.ceil((y_max - y_min) / resolution))
        xs = x_min + (np.arange(self.nx) + 0.5) * resolution
        ys = y_min + (np.arange(self.ny) + 0.5) * resolution
        self._cx, self._cy = np.meshgrid(xs, ys, indexing="ij")  # cell centres, shape (nx, ny)
        self._xs, self._ys = xs, ys  # the same centres per row and per column: _cx[i, j] is xs[i]
        self._xs_list, self._ys_list = xs.tolist(), ys.tolist()
        self._wall_cache: dict[float, np.ndarray] = {}
        self._placed_cache: tuple[tuple, list] | None = None  # `_placed`'s last answer
        self._stack_cache: tuple[tuple, tuple] | None = None  # `placed_stack`'s last answer
        # (rect, inflate) -> (window, cells it blocks there) of `occupancy`: a prop at rest comes back
        # with the same floats at every replan, of every robot (one planner serves a scene)
        self._rect_blocks: dict[tuple[Rect, float], tuple[tuple[slice, slice], np.ndarray] | None] = {}

    def cell(self, point: Sequence[float] | np.ndarray) -> tuple[int, int]:
        """The grid cell (i, j) holding `point`, clipped into the grid."""
        i = int((point[0] - self.bounds[0]) / self.resolution)
        j = int((point[1] - self.bounds[2]) / self.resolution)
        return min(max(i, 0), self.nx - 1), min(max(j, 0), self.ny - 1)

    def centre(self, cell: tuple[int, int]) -> tuple[float, float]:
        return float(self._cx[cell]), float(self._cy[cell])

    def centre_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """The cells' centres per row (x [m], by i) and per column (y [m], by j) as arrays (not to be
        written)."""
        return self._xs, self._ys

    def centre_lists(self) -> tuple[list[float], list[float]]:
        """The cells' centres per row (x [m], by i) and per column (y [m], by j) as Python floats:
        `centre((i, j))` is (xs[i], ys[j]), for loops that would call it cell by cell."""
        return self._xs_list, self._ys_list

    def occupancy(self, rects: Sequence[Rect], discs: Sequence[Disc], inflate: float) -> np.ndarray:
        """Boolean grid: True where a disc robot of radius `inflate` [m] would touch an obstacle or wall.

        Each obstacle is tested only on the cells of its bounding square (grown by `inflate` and a cell):
        a plan replans every couple of seconds among a dozen props, and testing all 12 000 cells for each
        of them cost more than the search itself. Cells outside the square cannot touch the obstacle, so
        the grid is the same as testing every cell. Each obstacle's cells are kept: a prop at rest is
        the same rectangle at the next replan."""
        occupied = self._walls(inflate).copy()
        for r in rects:
            key = (r, inflate)
            if key in self._rect_blocks:
                found = self._rect_blocks[key]
            else:
                found = self._rect_block(r, inflate)
                if len(self._rect_blocks) >= RECT_BLOCKS_KEPT:  # props that moved leave stale entries
                    self._rect_blocks.clear()
                self._rect_blocks[key] = found
            if found is not None:
                occupied[found[0]] |= found[1]
        for d in discs:
            reach = d.radius + inflate
            window = self._window(d.x, d.y, reach)
            if window is None:
                continue
            occupied[window] |= (self._cx[window] - d.x) ** 2 + (self._cy[window] - d.y) ** 2 < reach * reach
        return occupied

    def occupied_cells(self, cells: Sequence[tuple[int, int]], rects: Sequence[Rect], discs: Sequence[Disc],
                       inflate: float) -> list[bool]:
        """``occupancy(rects, discs, inflate)[cell]`` for each cell (i, j) of `cells`, without building the
        grid: each obstacle's window and test, and the walls', on that cell's centre, on floats (the
        same numbers as the grid's arithmetic). For a few cells (is a park pose free? how far back is
        there room to turn?) the grid's ~12 000 cells cost ~0.5 ms; these cost microseconds."""
        x_min, x_max, y_min, y_max = self.bounds
        xs, ys = self._xs_list, self._ys_list
        inflate_sq = inflate * inflate
        near_rects = []
        for r in rects:
            window = self._window(r.x, r.y, math.hypot(r.half_x, r.half_y) + inflate)
            if window is not None:
                near_rects.append((window, r, math.cos(r.yaw), math.sin(r.yaw)))
        near_discs = []
        for d in discs:
            reach = d.radius + inflate
            window = self._window(d.x, d.y, reach)
            if window is not None:
                near_discs.append((window, d, reach * reach))
        out = []
        for i, j in cells:
            cx, cy = xs[i], ys[j]
            hit = cx < x_min + inflate or cx > x_max - inflate or cy < y_min + inflate or cy > y_max - inflate
            for (rows, columns), r, c, s in near_rects:
                if hit:
                    break
                if rows.start <= i < rows.stop and columns.start <= j < columns.stop:
                    dx, dy = cx - r.x, cy - r.y
                    lx = max(abs(c * dx + s * dy) - r.half_x, 0.0)
                    ly = max(abs(-s * dx + c * dy) - r.half_y, 0.0)
                    hit = lx * lx + ly * ly < inflate_sq
            for (rows, columns), d, reach_sq in near_discs:
                if hit:
                    break
                if rows.start <= i < rows.stop and columns.start <= j < columns.stop:
                    dx, dy = cx - d.x, cy - d.y
                    hit = dx * dx + dy * dy < reach_sq
            out.append(hit)
        return out

    def _rect_block(self, r: Rect, inflate: float) -> tuple[tuple[slice, slice], np.ndarray] | None:
        """(window, mask): the cells of `occupancy`'s window around `r` that a disc of radius `inflate`
        [m] there would touch it from; None when the window misses the grid. (Read-only: it is kept.)"""
        window = self._window(r.x, r.y, math.hypot(r.half_x, r.half_y) + inflate)
        if window is None:
            return None
        c, s = math.cos(r.yaw), math.sin(r.yaw)
        dx, dy = self._cx[window] - r.x, self._cy[window] - r.y
        lx = np.maximum(np.abs(c * dx + s * dy) - r.half_x, 0.0)
        ly = np.maximum(np.abs(-s * dx + c * dy) - r.half_y, 0.0)
        mask = lx * lx + ly * ly < inflate * inflate
        mask.flags.writeable = False
        return window, mask

    def footprint_occupancy(self, rects: Sequence[Rect], discs: Sequence[Disc], parts: Sequence[Rect],
                            heading: float, bounds: bool = True) -> np.ndarray:
        """Boolean grid: True where a rigid footprint placed with its origin on the cell centre and its x
        axis at `heading` [rad] would overlap an obstacle or (with `bounds`) cross the bounds.

        parts: the footprint as rectangles in its own frame (x forward, y left, origin at the planned
        point) [m]; e.g. a pair of robots and the prop between them. Unlike `occupancy`'s disc, which
        bounds the footprint at every heading, this is the footprint's true shape at one heading."""
        occupied = np.zeros((self.nx, self.ny), dtype=bool)
        ch, sh = math.cos(heading), math.sin(heading)
        for part in parts:
            ox, oy = ch * part.x - sh * part.y, sh * part.x + ch * part.y  # the part's centre off the cell
            if bounds:
                occupied |= self._off_bounds(self._cx + ox, self._cy + oy, heading + part.yaw, part)
            part_radius = math.hypot(part.half_x, part.half_y)
            for r in rects:
                window = self._window(r.x - ox, r.y - oy, math.hypot(r.half_x, r.half_y) + part_radius)
                if window is not None:
                    occupied[window] |= _rects_overlap(self._cx[window] + ox, self._cy[window] + oy,
                                                       heading + part.yaw, part, r)
            for d in discs:
                window = self._window(d.x - ox, d.y - oy, d.radius + part_radius)
                if window is not None:
                    occupied[window] |= _disc_overlaps(self._cx[window] + ox, self._cy[window] + oy,
                                                       heading + part.yaw, part, d)
        return occupied

    def footprint_layers(self, rects: Sequence[Rect], discs: Sequence[Disc], parts: Sequence[Rect],
                         headings: Sequence[float], bounds: bool = True, compiled: bool = True) -> np.ndarray:
        """`footprint_occupancy` at each of `headings` [rad] at once: a boolean array of shape
        (len(headings), nx, ny), cell for cell the same. One array operation per part and obstacle over
        every heading (the lattice wants 32 angles per plan), not one per heading as well."""
        occupied = self.bounds_layers(parts, headings) if bounds else np.zeros(
            (len(headings), self.nx, self.ny), dtype=bool)
        obstacles: list[Rect | Disc] = [*rects, *discs]
        for obstacle in obstacles:
            for window, block in self.obstacle_blocks(obstacle, parts, headings, compiled):
                occupied[(slice(None), *window)] |= block
        return occupied

    def bounds_layers(self, parts: Sequence[Rect], headings: Sequence[float],
                      margin_m: float = 0.0) -> np.ndarray:
        """Where the footprint `parts` crosses the bounds at each of `headings`, or comes within
        `margin_m` [m] of them: (len(headings), nx, ny)."""
        rows, columns = self.bounds_lines(parts, headings, margin_m)
        return rows[:, :, None] | columns[:, None, :]

    def bounds_lines(self, parts: Sequence[Rect], headings: Sequence[float],
                     margin_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """`bounds_layers` as the rows (len(headings), nx) and columns (len(headings), ny) it ORs: a
        cell is blocked where its row or its column is."""
        # a part crosses them by a cell's row (x) or its column (y): OR the rows of all the parts and
        # their columns, then the two into the grid once (the same cells as part by part)
        rows = np.zeros((len(headings), self.nx, 1), dtype=bool)
        columns = np.zeros((len(headings), 1, self.ny), dtype=bool)
        for part, ox, oy, ca, sa in self._placed(parts, headings):
            off_rows, off_columns = self._off_bounds_lines(ox, oy, ca, sa, part, margin_m)
            rows |= off_rows
            columns |= off_columns
        return rows[:, :, 0], columns[:, 0, :]

    def _off_bounds_lines(self, ox, oy, cos_yaw, sin_yaw, part: Rect,
                          margin_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """`_off_bounds_cs` on every cell centre offset by (ox, oy) (arrays (headings, 1, 1)): a cell's
        x decides the x bounds and its y the y bounds, so they are tested per row (headings, nx, 1)
        and per column (headings, 1, ny), the same numbers as cell by cell; OR-ed they are the grid."""
        ca, sa = np.abs(cos_yaw), np.abs(sin_yaw)
        reach_x = part.half_x * ca + part.half_y * sa
        reach_y = part.half_x * sa + part.half_y * ca
        x_min, x_max, y_min, y_max = self.inner_bounds(margin_m)
        px, py = self._xs[:, None] + ox, self._ys[None, :] + oy
        off_rows = (px - reach_x < x_min) | (px + reach_x > x_max)
        return off_rows, (py - reach_y < y_min) | (py + reach_y > y_max)

    def obstacle_blocks(self, obstacle: Rect | Disc, parts: Sequence[Rect], headings: Sequence[float],
                        compiled: bool = True) -> list[tuple[tuple[slice, slice], np.ndarray]]:
        """Where the footprint `parts` overlaps one obstacle at each of `headings`, as (window, block)
        per part: `block` (len(headings), window's cells) is True where it overlaps. OR-ed into a
        (len(headings), nx, ny) array at their windows they make `footprint_layers`.

        Compiled (`sitrobot.skills.footprint_kernels`: the numpy tests' arithmetic cell by cell, the
        same numbers); `compiled` False: the numpy tests (`_rects_overlap_cs`, `_disc_overlaps_cs`)."""
        if compiled:
            return self._obstacle_blocks_compiled(obstacle, parts, headings)
        blocks = []
        for part, ox, oy, ca, sa in self._placed(parts, headings):
            part_radius = math.hypot(part.half_x, part.half_y)
            flat_x, flat_y = ox[:, 0, 0], oy[:, 0, 0]
            if isinstance(obstacle, Rect):
                reach = math.hypot(obstacle.half_x, obstacle.half_y) + part_radius
            else:
                reach = obstacle.radius + part_radius
            window = self._union_window(obstacle.x - flat_x, obstacle.y - flat_y, reach)
            if window is None:
                continue
            px, py = self._cx[window] + ox, self._cy[window] + oy
            blocks.append((window, _rects_overlap_cs(px, py, ca, sa, part, obstacle) if isinstance(
                obstacle, Rect) else _disc_overlaps_cs(px, py, ca, sa, part, obstacle)))
        return blocks

    def _obstacle_blocks_compiled(self, obstacle: Rect | Disc, parts: Sequence[Rect],
                                  headings: Sequence[float]) -> list[tuple[tuple[slice, slice], np.ndarray]]:
        """`obstacle_blocks` in one compiled call for all the parts (`footprint_kernels.obstacle_blocks`:
        the windows' and the tests' arithmetic as numpy's, the same cells); the blocks are views of
        one array."""
        from sitrobot.skills import footprint_kernels as kernels

        ox, oy, ca, sa, halves, radii = self.placed_stack(parts, headings)
        if isinstance(obstacle, Rect):
            row = kernels.rects_array([obstacle])[0]
            own = math.hypot(obstacle.half_x, obstacle.half_y)
        else:
            row = kernels.discs_array([obstacle])[0]
            own = obstacle.radius
        reaches = np.array([own + radius for radius in radii])  # as the numpy path adds them
        x_min, _, y_min, _ = self.bounds
        windows, flat = kernels.obstacle_blocks(self._xs, self._ys, float(x_min), float(y_min),
                                                float(self.resolution), ox, oy, ca, sa, halves, reaches,
                                                row, isinstance(obstacle, Rect))
        blocks = []
        start, count = 0, len(headings)
        for i0, i1, j0, j1 in windows.tolist():
            if i0 < 0:
                continue
            size = count * (i1 - i0) * (j1 - j0)
            blocks.append(((slice(i0, i1), slice(j0, j1)), flat[start:start + size].reshape(count, i1 - i0,
                                                                                          j1 - j0)))
            start += size
        return blocks

    def placed_stack(self, parts: Sequence[Rect], headings: Sequence[float]):
        """`_placed` as arrays over the parts: the offsets and the cosines and sines (P, len(headings)),
        the half extents (P, 2) and each part's half diagonal (`math.hypot`) as a list. Kept like it."""
        key = (tuple(parts), tuple(headings))
        if self._stack_cache is not None and self._stack_cache[0] == key:
            return self._stack_cache[1]
        placed = self._placed(parts, headings)
        stack = tuple(np.ascontiguousarray(np.stack([entry[k].ravel() for entry in placed]))
                      for k in range(1, 5))
        halves = np.array([(part.half_x, part.half_y) for part in parts], dtype=float).reshape(-1, 2)
        radii = [math.hypot(part.half_x, part.half_y) for part in parts]
        self._stack_cache = (key, (*stack, halves, radii))
        return self._stack_cache[1]

    def _placed(self, parts: Sequence[Rect], headings: Sequence[float]):
        """Per part: the part, its centre's offset from the cell centre (x, y) and the cosine and sine of
        its yaw at each heading, as (len(headings), 1, 1) arrays (read-only). The same scalar
        trigonometry as `footprint_occupancy` (math.cos, np.cos of each float), so the cells on a
        boundary come out the same. Kept for the last parts and headings asked (a plan asks for
        them once per obstacle)."""
        key = (tuple(parts), tuple(headings))
        if self._placed_cache is not None and self._placed_cache[0] == key:
            return self._placed_cache[1]
        ch = np.array([math.cos(h) for h in headings])
        sh = np.array([math.sin(h) for h in headings])
        placed = []
        for part in parts:
            ox, oy = ch * part.x - sh * part.y, sh * part.x + ch * part.y
            yaws = [h + part.yaw for h in headings]
            ca = np.array([np.cos(a) for a in yaws])[:, None, None]
            sa = np.array([np.sin(a) for a in yaws])[:, None, None]
            arrays = (ox[:, None, None], oy[:, None, None], ca, sa)
            for array in arrays:
                array.flags.writeable = False
            placed.append((part, *arrays))
        self._placed_cache = (key, placed)
        return placed

    def _union_window(self, xs: np.ndarray, ys: np.ndarray, radius: float) -> tuple[slice, slice] | None:
        """The smallest index slices that hold `_window` of every point (xs[k], ys[k]); None when all miss.
        (`_window`'s arithmetic on the arrays at once: the same floats, floors and ceilings.)"""
        x_min, _, y_min, _ = self.bounds
        res = self.resolution
        i0 = np.maximum(np.floor((xs - radius - x_min) / res).astype(int) - 1, 0)
        i1 = np.minimum(np.ceil((xs + radius - x_min) / res).astype(int) + 1, self.nx)
        j0 = np.maximum(np.floor((ys - radius - y_min) / res).astype(int) - 1, 0)
        j1 = np.minimum(np.ceil((ys + radius - y_min) / res).astype(int) + 1, self.ny)
        hit = (i0 < i1) & (j0 < j1)
        if not hit.any():
            return None
        return (slice(int(i0[hit].min()), int(i1[hit].max())), slice(int(j0[hit].min()), int(j1[hit].max())))

    def footprint_hits(self, rects: Sequence[Rect], discs: Sequence[Disc], parts: Sequence[Rect],
                       poses: np.ndarray, bounds: bool = True, compiled: bool = True,
                       bounds_margin_m: float = 0.0) -> np.ndarray:
        """For each pose (x [m], y [m], heading [rad]) of `poses` (shape (n, 3)), whether the footprint
        `parts` (as for `footprint_occupancy`) placed there overlaps an obstacle or (with `bounds`)
        crosses the bounds or comes within `bounds_margin_m` [m] of them. The overlaps compiled
        (`sitrobot.skills.footprint_kernels`, the same numbers), or with `compiled` False by the numpy
        tests."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        x, y, heading = poses[:, 0], poses[:, 1], poses[:, 2]
        ch, sh = np.cos(heading), np.sin(heading)
        hits = np.zeros(len(poses), dtype=bool)
        if compiled:
            from sitrobot.skills import footprint_kernels as kernels

            rect_rows, disc_rows = kernels.rects_array(rects), kernels.discs_array(discs)
            box = np.array(self.inner_bounds(bounds_margin_m) if bounds else (), dtype=float)
        for part in parts:
            px, py = x + ch * part.x - sh * part.y, y + sh * part.x + ch * part.y
            a = heading + part.yaw
            if compiled:
                kernels.pose_hits(px, py, np.cos(a), np.sin(a), part.half_x, part.half_y, rect_rows,
                                  disc_rows, box, hits)
                continue
            if bounds:
                hits |= self._off_bounds(px, py, a, part, bounds_margin_m)
            for r in rects:
                hits |= _rects_overlap(px, py, a, part, r)
            for d in discs:
                hits |= _disc_overlaps(px, py, a, part, d)
        return hits

    def placed_parts(self, parts: Sequence[Rect], poses: np.ndarray) -> list[tuple]:
        """The footprint `parts` placed at each pose of `poses` (n, 3), part by part: (centres x, y [m]
        (n,), the cosine and sine of the part's yaw (n,), half extents [m]), as `footprint_hits`
        computes them; for asking `placed_hits` about many obstacles at the same poses."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        x, y, heading = poses[:, 0], poses[:, 1], poses[:, 2]
        ch, sh = np.cos(heading), np.sin(heading)
        placed = []
        for part in parts:
            px, py = x + ch * part.x - sh * part.y, y + sh * part.x + ch * part.y
            a = heading + part.yaw
            placed.append((px, py, np.cos(a), np.sin(a), part.half_x, part.half_y))
        return placed

    def placed_hits(self, placed: list[tuple], rects: Sequence[Rect], discs: Sequence[Disc]) -> bool:
        """Whether the footprint placed by `placed_parts` overlaps one of `rects` or `discs` at any of
        its poses (the bounds not asked): `footprint_hits(rects, discs, parts, poses, bounds=False)
        .any()`, the same compiled tests on the same numbers."""
        from sitrobot.skills import footprint_kernels as kernels

        if not placed:
            return False
        rect_rows, disc_rows = kernels.rects_array(rects), kernels.discs_array(discs)
        box = np.zeros(0)
        hits = np.zeros(len(placed[0][0]), dtype=bool)
        for px, py, ca, sa, half_x, half_y in placed:
            kernels.pose_hits(px, py, ca, sa, half_x, half_y, rect_rows, disc_rows, box, hits)
        return bool(hits.any())

    def inner_bounds(self, margin_m: float = 0.0) -> tuple[float, float, float, float]:
        """The bounds (x_min, x_max, y_min, y_max) [m] moved `margin_m` [m] inward (the walls, kept clear
        of by that much)."""
        x_min, x_max, y_min, y_max = self.bounds
        if margin_m == 0.0:
            return x_min, x_max, y_min, y_max
        return x_min + margin_m, x_max - margin_m, y_min + margin_m, y_max - margin_m

    def _off_bounds(self, px, py, yaw, part: Rect, margin_m: float = 0.0) -> np.ndarray:
        """Whether the rectangle `part`'s half extents, centred at (px, py) at `yaw`, cross the bounds
        (moved `margin_m` [m] inward)."""
        return self._off_bounds_cs(px, py, np.cos(yaw), np.sin(yaw), part, margin_m)

    def _off_bounds_cs(self, px, py, cos_yaw, sin_yaw, part: Rect, margin_m: float = 0.0) -> np.ndarray:
        """`_off_bounds` given the cosine and sine of the part's yaw."""
        ca, sa = np.abs(cos_yaw), np.abs(sin_yaw)
        reach_x = part.half_x * ca + part.half_y * sa
        reach_y = part.half_x * sa + part.half_y * ca
        x_min, x_max, y_min, y_max = self.inner_bounds(margin_m)
        return ((px - reach_x < x_min) | (px + reach_x > x_max)
                | (py - reach_y < y_min) | (py + reach_y > y_max))

    def _walls(self, inflate: float) -> np.ndarray:
        """The cells within `inflate` [m] of the bounds (cached per radius, since the walls never move:
        the last `WALL_RADII_KEPT` radii computed)."""
        walls = self._wall_cache.get(inflate)
        if walls is None:
            if len(self._wall_cache) >= WALL_RADII_KEPT:
                del self._wall_cache[next(iter(self._wall_cache))]  # the oldest radius
            x_min, x_max, y_min, y_max = self.bounds
            walls = (
                (self._cx < x_min + inflate)
                | (self._cx > x_max - inflate)
                | (self._cy < y_min + inflate)
                | (self._cy > y_max - inflate)
            )
            walls.flags.writeable = False
            self._wall_cache[inflate] = walls
        return walls

    def _window(self, x: float, y: float, radius: float) -> tuple[slice, slice] | None:
        """Index slices of the cells whose centres may lie within `radius` [m] of (x, y), one cell of
        margin included; None when that square misses the grid."""
        x_min, _, y_min, _ = self.bounds
        i0 = max(int(math.floor((x - radius - x_min) / self.resolution)) - 1, 0)
        i1 = min(int(math.ceil((x + radius - x_min) / self.resolution)) + 1, self.nx)
        j0 = max(int(math.floor((y - radius - y_min) / self.resolution)) - 1, 0)
        j1 = min(int(math.ceil((y + radius - y_min) / self.resolution)) + 1, self.ny)
        if i0 >= i1 or j0 >= j1:
            return None
        return slice(i0, i1), slice(j0, j1)

    def plan(
        self, start: Sequence[float] | np.ndarray, goal: Sequence[float] | np.ndarray, occupied: np.ndarray,
        start_clearance_m: float = 0.1,
    ) -> list[tuple[float, float]] | None:
        """Waypoints from `start` to `goal` (both [m]) avoiding `occupied` cells, or None if none exists.

        Cells within `start_clearance_m` of the start count as free (the robot is there already, perhaps
        close to what it just put down, or pressed against a neighbour); an occupied goal is moved to the
        nearest free cell. The path is shortened by line of sight and ends exactly at `goal` when the
        goal cell is free.
        """
        occupied = occupied.copy()
        si, sj = self.cell(start)
        window = self._window(float(start[0]), float(start[1]), start_clearance_m)
        if window is not None:  # (no cell outside it lies within the clearance)
            dx, dy = self._cx[window] - start[0], self._cy[window] - start[1]
            occupied[window][dx**2 + dy**2 <= start_clearance_m**2] = False
        occupied[max(si - 1, 0) : si + 2, max(sj - 1, 0) : sj + 2] = False
        goal_cell = self.cell(goal)
        exact_goal = not occupied[goal_cell]
        if not exact_goal:
            free = np.argwhere(~occupied)
            if len(free) == 0:
                return None
            k = int(np.argmin(np.sum((free - np.array(goal_cell)) ** 2, axis=1)))
            goal_cell = (int(free[k][0]), int(free[k][1]))
        if self.search == "compiled" and max(self.nx, self.ny) <= MAX_COMPILED_CELLS:
            from sitrobot.skills import grid_search

            cells = grid_search.astar(occupied, self.nx, self.ny, (si, sj), goal_cell, HEURISTIC_WEIGHT)
            if cells is None:
                return None
            cells = grid_search.shortcut(cells, occupied)
        else:
            cells = self._astar((si, sj), goal_cell, occupied)
            if cells is None:
                return None
            cells = self._shortcut(cells, occupied)
        points = [self.centre(c) for c in cells[1:]]
        if exact_goal:
            points[-1:] = [(float(goal[0]), float(goal[1]))]
        return points or [(float(goal[0]), float(goal[1]))]

    def _astar(self, start, goal, occupied) -> list[tuple[int, int]] | None:
        """Cells from `start` to `goal` (both (i, j)) through free cells, or None.

        Weighted A* on flat cell indices k = i * ny + j (which order like the (i, j) pairs, so ties
        break as they would on the pairs), with costs and parents in flat lists: the reference search
        in pure Python (`grid_search` compiles it), where tuples and dicts per cell cost it about half
        its time."""
        nx, ny = self.nx, self.ny
        diagonal = math.sqrt(2)
        steps = [(1, 0, 1.0), (-1, 0, 1.0), (0, 1, 1.0), (0, -1, 1.0),
                 (1, 1, diagonal), (1, -1, diagonal), (-1, 1, diagonal), (-1, -1, diagonal)]
        blocked = occupied.ravel().tolist()  # a Python list indexes faster than numpy in this loop
        gi, gj = goal
        goal_k = gi * ny + gj
        hypot = math.hypot

        def h(i: int, j: int) -> float:
            return HEURISTIC_WEIGHT * hypot(i - gi, j - gj)

        inf = math.inf
        best = [inf] * (nx * ny)
        parent = [-1] * (nx * ny)
        start_k = start[0] * ny + start[1]
        best[start_k] = 0.0
        frontier = [(h(*start), 0.0, start_k)]
        pop, push = heapq.heappop, heapq.heappush
        while frontier:
            _, cost, k = pop(frontier)
            if k == goal_k:
                path = [k]
                while parent[k] >= 0:
                    k = parent[k]
                    path.append(k)
                return [divmod(k, ny) for k in reversed(path)]
            if cost > best[k]:
                continue
            i, j = divmod(k, ny)
            for di, dj, step in steps:
                a, b = i + di, j + dj
                if not (0 <= a < nx and 0 <= b < ny):
                    continue
                n = a * ny + b
                if blocked[n]:
                    continue
                if di and dj and (blocked[i * ny + b] or blocked[a * ny + j]):
                    continue  # no corner cutting
                new = cost + step
                if new < best[n]:
                    best[n] = new
                    parent[n] = k
                    push(frontier, (new + h(a, b), new, n))
        return None

    @staticmethod
    def _visible_from(
        a: tuple[int, int], ends: Sequence[tuple[int, int]], occupied: np.ndarray
    ) -> np.ndarray:
        """For each cell in `ends`, whether the segment from `a` to it crosses only free cells: each
        segment sampled twice per cell it spans, at numpy linspace's points (computed as linspace does,
        for all segments in one pass)."""
        start = np.array(a, dtype=float)
        stops = np.array(ends, dtype=float).reshape(-1, 2)
        counts = (np.abs(stops - start).max(axis=1) * 2).astype(int) + 1  # samples - 1 per segment
        steps = (stops - start) / counts[:, None]
        segment = np.repeat(np.arange(len(stops)), counts + 1)
        first = np.concatenate(([0], np.cumsum(counts + 1)[:-1]))
        index = np.arange(len(segment)) - first[segment]  # 0..count within each segment
        samples = index[:, None].astype(float) * steps[segment] + start
        last = first + counts
        samples[last] = stops  # linspace ends exactly at the stop
        cells = np.rint(samples).astype(int)
        blocked = occupied[cells[:, 0], cells[:, 1]]
        return ~np.logical_or.reduceat(blocked, first)

    def _shortcut(self, cells: list[tuple[int, int]], occupied: np.ndarray) -> list[tuple[int, int]]:
        """Greedy line-of-sight shortening: from each kept cell jump to the farthest cell of the path
        it sees (the next cell when it sees none farther)."""
        out = [cells[0]]
        k = 0
        while k < len(cells) - 1:
            seen: np.ndarray | list[bool] = (
                self._visible_from(cells[k], cells[k + 2:], occupied) if k + 2 < len(cells) else [])
            farther = np.flatnonzero(seen)
            far = k + 2 + int(farther[-1]) if len(farther) else k + 1
            out.append(cells[far])
            k = far
        return out


def _rects_overlap(px, py, yaw, part: Rect, rect: Rect) -> np.ndarray:
    """Whether `part`'s half extents centred at (px, py) [m] at `yaw` [rad] (arrays or scalars) overlap
    `rect`: the separating axis test, projections overlapping on each of the four edge normals."""
    return _rects_overlap_cs(px, py, np.cos(yaw), np.sin(yaw), part, rect)


def _rects_overlap_cs(px, py, ca, sa, part: Rect, rect: Rect) -> np.ndarray:
    """`_rects_overlap` given the cosine `ca` and sine `sa` of the part's yaw."""
    cb, sb = math.cos(rect.yaw), math.sin(rect.yaw)
    dx, dy = px - rect.x, py - rect.y
    overlap = np.ones(np.broadcast(dx, dy, ca).shape, dtype=bool)
    for ux, uy in ((ca, sa), (-sa, ca), (cb, sb), (-sb, cb)):
        reach = (part.half_x * np.abs(ca * ux + sa * uy) + part.half_y * np.abs(-sa * ux + ca * uy)
                 + rect.half_x * np.abs(cb * ux + sb * uy) + rect.half_y * np.abs(-sb * ux + cb * uy))
        overlap &= np.abs(dx * ux + dy * uy) <= reach
    return overlap


def _disc_overlaps(px, py, yaw, part: Rect, disc: Disc) -> np.ndarray:
    """Whether `part`'s half extents centred at (px, py) [m] at `yaw` [rad] overlap `disc`: its centre
    within its radius of the rectangle."""
    return _disc_overlaps_cs(px, py, np.cos(yaw), np.sin(yaw), part, disc)


def _disc_overlaps_cs(px, py, ca, sa, part: Rect, disc: Disc) -> np.ndarray:
    """`_disc_overlaps` given the cosine `ca` and sine `sa` of the part's yaw."""
    dx, dy = disc.x - px, disc.y - py
    lx = np.maximum(np.abs(ca * dx + sa * dy) - part.half_x, 0.0)
    ly = np.maximum(np.abs(-sa * dx + ca * dy) - part.half_y, 0.0)
    return lx * lx + ly * ly < disc.radius * disc.radius
