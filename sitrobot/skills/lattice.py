"""A lattice planner in (x, y, heading) for a rigid footprint that drives like one differential-drive base.

Two robots carrying a prop between them are a footprint 2 m wide: the disc that bounds it at every heading
is wider than most gaps between the props of the disaster area, while the footprint itself fits through
them at the right heading. So the pair plans over the grid's cells and 16 headings: a state moves one
lattice step forward or back along its heading, or turns in place to the next heading; a state is free
where the footprint's true shape at that heading touches nothing (`GridPlanner.footprint_occupancy`,
one grid per heading and one per half-step of turning). Weighted A*, compiled by numba
(`sitrobot.skills.lattice_search`); the same search in pure Python is kept as the reference it must
match path for path (`LatticePlanner(search="reference")`). A lone robot with a prop, which rides
0.7-1.2 m ahead of its base and swings wide in a turn, plans on it too.
"""

from __future__ import annotations

import functools
import heapq
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from sitrobot.errors import SitrobotError
from sitrobot.skills.lattice_layers import LazyLayers, PlacedFootprint
from sitrobot.skills.planner import Disc, GridPlanner, Rect

# one step of each of the 16 headings, in cells: every move ends on a cell centre
STEPS = ((1, 0), (2, 1), (1, 1), (1, 2), (0, 1), (-1, 2), (-1, 1), (-2, 1),
         (-1, 0), (-2, -1), (-1, -1), (-1, -2), (0, -1), (1, -2), (1, -1), (2, -1))
HEADINGS = tuple(math.atan2(dj, di) for di, dj in STEPS)  # [rad]
K = len(STEPS)
# the step's middle cell (a two-cell step passes one between), and the step arrays of the compiled search
MIDDLES = tuple((int(round(0.5 * di)), int(round(0.5 * dj))) for di, dj in STEPS)
_STEPS_ARRAY = np.array(STEPS, dtype=np.int64)
_MIDDLES_ARRAY = np.array(MIDDLES, dtype=np.int64)
_LENGTHS_ARRAY = np.array([math.hypot(*step) for step in STEPS])
# "compiled": numba (`sitrobot.skills.lattice_search`); "reference": the same search in pure Python
SEARCHES = ("compiled", "reference")
MAX_TURN_PIECE_RAD = 0.5 * math.pi  # [rad] the longest turn in place between two corners of a path
# what the footprint touches at its start is shrunk about its centre by these factors, until it does not
SHRINK_SCALES = tuple(1.0 - 0.05 * k for k in range(20))
# Rectangles that moved or changed size less than KEEP_M [m] and turned less than KEEP_RAD [rad] keep
# the occupancy computed for them: a carrier's formation and grip shift by 2-20 mm between plans, a
# fifth of the clearance the props are grown by; the kept occupancy is the first one's, so the error
# never adds up.
KEEP_M = 0.02
KEEP_RAD = 0.02


@dataclass(frozen=True)
class LatticeCosts:
    """Costs of the moves, in cells of travel: a turn in place of one heading step (about 25 deg) costs
    `turn`; a step backward `reverse` times its length (the pair backs up only where it must)."""

    turn: float = 3.0
    reverse: float = 3.0
    weight: float = 1.5  # weighted A*: paths a few percent longer at most, far fewer expansions
    max_expansions: int = 40000


@dataclass
class PlanClock:
    """What every `LatticePlanner` of this process has planned: plans, and their CPU time [s] (the
    process's, `time.process_time`); `sitrobot bench physics` reports them per trial."""

    plans: int = 0
    cpu_s: float = 0.0


CLOCK = PlanClock()
# the lists `sitrobot.skills.lattice_queries.recording` gathers each plan's query into (empty: none)
RECORDERS: list[list[dict[str, Any]]] = []


def nearest_heading(angle: float) -> int:
    """The index of the lattice heading nearest `angle` [rad]."""
    return min(range(K), key=lambda k: abs(math.remainder(angle - HEADINGS[k], math.tau)))


class LatticePlanner:
    """Plans a rigid footprint's pose (x, y, heading) on the grid of `planner` [m, rad].

    Args:
        planner: the grid (bounds, resolution) and its footprint occupancy.
        costs: move costs and search limits.
        wall_clearance_m: how far [m] the footprint keeps from the bounds (the arena's walls): as much
            as the props are grown by, since a carrier strays from its path by that much whichever it
            passes.
    """

    def __init__(self, planner: GridPlanner, costs: LatticeCosts = LatticeCosts(), search: str = "compiled",
                 wall_clearance_m: float = 0.0):
        if search not in SEARCHES:
            raise SitrobotError(f"lattice search must be one of {', '.join(SEARCHES)}, got {search!r}")
        self.grid = planner
        self.costs = costs
        self.search = search
        self.wall_clearance_m = float(wall_clearance_m)
        # the occupancy per angle of the last plan, kept while the footprint stays put (a carrier
        # replans every few seconds with the same prop in hand): the bounds', and each prop's, kept for
        # as long as that prop stays put (another robot's carried prop moves; the rest lie still)
        # (a prop's occupancy: the reference's blocks, the compiled search's footprint placed for it)
        self._kept_parts: tuple[Rect, ...] | None = None
        self._kept_bounds: tuple[np.ndarray, np.ndarray] | None = None  # `GridPlanner.bounds_lines`
        self._kept_rects: list[tuple[Rect, Any]] = []
        # the compiled search's last layers: (bounds, discs and parts, props kept, layers)
        self._kept_layers: tuple[Any, tuple, list[tuple[Rect, Any]], LazyLayers] | None = None
        # the distance of every cell to the last goal, in cells (a carrier replans to the same goal)
        self._kept_distances: tuple[tuple[float, float], np.ndarray] | None = None

    def plan(self, rects: Sequence[Rect], discs: Sequence[Disc], parts: Sequence[Rect],
             start: Sequence[float], goal: Sequence[float], carried: Sequence[float],
             tolerance_m: float, escape_m: float = 0.15, near_start_rects: Sequence[Rect] | None = None,
             goal_headings: Sequence[int] | None = None) -> list[tuple[float, float, float]] | None:
        """Poses (x, y, heading) from `start` until the footprint's point `carried` (x, y in its own
        frame [m], e.g. the prop's centre) lies within `tolerance_m` of `goal` (x, y) [m]; or None.

        parts: the footprint, rectangles in its own frame (as for `GridPlanner.footprint_occupancy`).
        escape_m: states within this distance of the start are checked against `near_start_rects`
            (default `rects`; e.g. the props bare where `rects` are grown by a margin) and `discs`, and
            may touch what the footprint touches at the start or on its way onto the lattice's first
            state, no deeper than it does there (it is pressed against something and must be able to
            move away, not further in).
        goal_headings: the lattice headings (indices into `HEADINGS`) the path may end at (default:
            any), e.g. those that put a long prop down lying along its slot.
        The path begins with the start's cell at its nearest lattice heading, and each next pose is one
        move on: a turn in place (same x, y) or a step along the heading (forward or back)."""
        cpu = time.process_time()
        try:
            if RECORDERS:  # `lattice_queries.recording`: the queries of a trial, for the benchmark
                from sitrobot.skills.lattice_record import query_record

                record = query_record(self, rects, discs, parts, start, goal, carried, tolerance_m, escape_m,
                                      near_start_rects, goal_headings)
                for recorder in RECORDERS:
                    recorder.append(record)
            return self._plan(rects, discs, parts, start, goal, carried, tolerance_m, escape_m,
                              near_start_rects, goal_headings)
        finally:
            CLOCK.plans += 1
            CLOCK.cpu_s += time.process_time() - cpu

    def _plan(self, rects: Sequence[Rect], discs: Sequence[Disc], parts: Sequence[Rect],
              start: Sequence[float], goal: Sequence[float], carried: Sequence[float], tolerance_m: float,
              escape_m: float, near_start_rects: Sequence[Rect] | None, goal_headings: Sequence[int] | None,
              ) -> list[tuple[float, float, float]] | None:
        grid = self.grid
        nx, ny = grid.nx, grid.ny
        layers, near_cells, near_hits = self._layers(
            rects, discs, parts, start, rects if near_start_rects is None else near_start_rects, escape_m)
        si, sj = grid.cell(start)
        sk = nearest_heading(float(start[2]))
        res = grid.resolution
        # goal cells per heading: where the carried point lands within the tolerance of the goal
        goal_cells: list[set[int]] = []
        xs, ys = grid.centre_lists()
        for k, a in enumerate(HEADINGS):
            if goal_headings is not None and k not in goal_headings:
                goal_cells.append(set())
                continue
            c, s = math.cos(a), math.sin(a)
            gx = goal[0] - (c * carried[0] - s * carried[1])
            gy = goal[1] - (s * carried[0] + c * carried[1])
            gi, gj = grid.cell((gx, gy))
            span = int(math.ceil(tolerance_m / res))
            cells = set()
            for i in range(max(gi - span, 0), min(gi + span + 1, nx)):
                for j in range(max(gj - span, 0), min(gj + span + 1, ny)):
                    cx, cy = xs[i], ys[j]  # `grid.centre((i, j))`
                    if math.hypot(cx - gx, cy - gy) <= tolerance_m:
                        cells.add(i * ny + j)
            goal_cells.append(cells)
        carried_reach = math.hypot(*carried[:2]) / res
        gx0, gy0 = (goal[0] - grid.bounds[0]) / res - 0.5, (goal[1] - grid.bounds[2]) / res - 0.5
        heuristic = (self.costs.weight, gx0, gy0, carried_reach, tolerance_m / res)
        if isinstance(layers, np.ndarray):  # the reference search's dense layers
            found, parent = self._search_reference(layers, near_cells, near_hits, goal_cells, heuristic,
                                                   si, sj, sk)
            return None if found is None else self._poses(found, parent, nx * ny, ny)
        return self._search_compiled(layers, near_cells, near_hits, goal_cells, heuristic, si, sj, sk)

    def _search_reference(self, layers_array: np.ndarray, near_cells: list[int], near_hits: np.ndarray,
                          goal_cells: list[set[int]], heuristic: tuple[float, ...], si: int, sj: int,
                          sk: int) -> tuple[int | None, dict[int, int]]:
        """The search in pure Python over flat lists and dicts (the reference `lattice_search` must
        match): (the goal state reached or None, each reached state's predecessor)."""
        grid = self.grid
        nx, ny = grid.nx, grid.ny
        layers = layers_array.tolist()
        # only the cells near the start are read: the search tells them by these keys
        escape = [dict(zip(near_cells, row, strict=True)) for row in near_hits.tolist()]
        weight, gx0, gy0, carried_reach, tolerance_cells = heuristic
        hypot = math.hypot

        def h(i: int, j: int) -> float:
            return weight * max(0.0, hypot(i - gx0, j - gy0) - carried_reach - tolerance_cells)

        near = escape[0]  # keyed by the cells within `escape_m` of the start (`_layers`)
        start_cell = si * ny + sj
        parent: dict[int, int] = {}
        # a search only ever steps onto free states: where every goal state is blocked (and the start is
        # not one), none can end there, and the search would spend its whole budget finding that out
        if start_cell not in goal_cells[sk] and all(
                (escape if c in near else layers)[k][c] for k in range(K) for c in goal_cells[k]):
            return None, parent

        n = nx * ny
        start_s = sk * n + si * ny + sj
        best = {start_s: 0.0}
        frontier = [(h(si, sj), 0.0, start_s)]
        pop, push = heapq.heappop, heapq.heappush
        expansions = 0
        lengths = [math.hypot(*step) for step in STEPS]
        while frontier:
            _, cost, s = pop(frontier)
            if cost > best.get(s, math.inf):
                continue
            k, cell = divmod(s, n)
            i, j = divmod(cell, ny)
            if cell in goal_cells[k]:
                return s, parent
            expansions += 1
            if expansions > self.costs.max_expansions:
                return None, parent
            moves = []
            di, dj = STEPS[k]
            for sign, factor in ((1, 1.0), (-1, self.costs.reverse)):
                a, b = i + sign * di, j + sign * dj
                if not (0 <= a < nx and 0 <= b < ny):
                    continue
                # the move's end and its middle (a two-cell step passes a cell between)
                ma, mb = i + sign * int(round(0.5 * di)), j + sign * int(round(0.5 * dj))
                end, middle = a * ny + b, ma * ny + mb
                if ((escape if end in near else layers)[k][end]
                        or (escape if middle in near else layers)[k][middle]):
                    continue
                moves.append((k * n + a * ny + b, factor * lengths[k]))
            for turn in (1, -1):
                k2 = (k + turn) % K
                t = k if turn == 1 else k2  # the turn from heading t to t + 1, either way
                if cell in near:
                    # near the start the props are bare (no margin for the sweep between two checks):
                    # the turn is checked at a quarter, half and three quarters of the way
                    if (escape[k2][cell] or escape[K + t][cell] or escape[2 * K + t][cell]
                            or escape[3 * K + t][cell]):
                        continue
                elif layers[k2][cell] or layers[K + t][cell]:
                    continue
                moves.append((k2 * n + cell, self.costs.turn))
            for s2, step in moves:
                new = cost + step
                if new < best.get(s2, math.inf):
                    best[s2] = new
                    parent[s2] = s
                    c2 = s2 % n
                    push(frontier, (new + h(*divmod(c2, ny)), new, s2))
        return None, parent

    def _search_compiled(self, layers: LazyLayers, near_cells: list[int], near_hits: np.ndarray,
                         goal_cells: list[set[int]], heuristic: tuple[float, ...], si: int, sj: int,
                         sk: int) -> list[tuple[float, float, float]] | None:
        """`_search_reference` compiled (`sitrobot.skills.lattice_search`), on arrays filled a tile at
        a time (`LazyLayers`): the same path."""
        from sitrobot.skills import lattice_search

        grid = self.grid
        nx, ny = grid.nx, grid.ny
        n = nx * ny
        goal = np.zeros((K, n), dtype=bool)
        goal_lists = [sorted(cells) for cells in goal_cells]
        for k, cells_k in enumerate(goal_lists):
            goal[k, cells_k] = True
        # the cells near the start read the escape occupancy (as the reference reads its dicts)
        near = np.full(n, -1, dtype=np.int64)
        near[near_cells] = np.arange(len(near_cells))
        escape = np.ascontiguousarray(near_hits)
        goal_flat = np.array([c for cells_k in goal_lists for c in cells_k], dtype=np.int64)
        goal_k = np.repeat(np.arange(K), [len(cells_k) for cells_k in goal_lists])
        layers.fill(goal_flat)
        start_cell = si * ny + sj
        column = near[goal_flat]
        if not goal[sk, start_cell] and np.where(column >= 0, escape[goal_k, np.maximum(column, 0)],
                                                 layers.occupied[goal_k, goal_flat]).all():
            return None  # every goal state is blocked (see `_search_reference`)
        found, parent = lattice_search.search(
            layers.occupied, near, escape, goal, self._heuristic_table(heuristic), _STEPS_ARRAY,
            _MIDDLES_ARRAY, _LENGTHS_ARRAY, nx, ny, sk * n + start_cell, self.costs.turn, self.costs.reverse,
            self.costs.max_expansions, layers.kernel_args, lattice_search.workspace())
        if found < 0:
            return None
        states = [found]
        while parent[states[-1]] >= 0:
            states.append(int(parent[states[-1]]))
        return self._poses(states[0], dict(zip(states, states[1:], strict=False)), n, ny)

    def _heuristic_table(self, heuristic: tuple[float, ...]) -> np.ndarray:
        """The reference's heuristic at every cell (i * ny + j). The distances to the goal are CPython's
        `math.hypot` (numpy's and numba's may round differently in the last bit), kept while the goal
        stays (a carrier replans to the same goal) and per goal by `_goal_distances`; the rest is
        elementwise IEEE arithmetic in the reference's order, so numpy computes it bit for bit the same."""
        weight, gx0, gy0, carried_reach, tolerance_cells = heuristic
        if self._kept_distances is None or self._kept_distances[0] != (gx0, gy0):
            self._kept_distances = ((gx0, gy0), _goal_distances(self.grid.nx, self.grid.ny, gx0, gy0))
        return weight * np.maximum(0.0, self._kept_distances[1] - carried_reach - tolerance_cells)

    def _layers(self, rects: Sequence[Rect], discs: Sequence[Disc], parts: Sequence[Rect],
                start: Sequence[float], near_rects: Sequence[Rect], escape_m: float,
                ) -> tuple[np.ndarray | LazyLayers, list[int], np.ndarray]:
        """Occupancy per lattice heading, then per turn's halfway heading (from heading k to k + 1), over
        the flat cells i * ny + j: what blocks the footprint (`rects`, `discs`, the bounds), a dense
        (2K, nx * ny) array for the reference search, `LazyLayers` (the same cells, filled a tile at
        a time) for the compiled one; then the flat cells near the start and (4K, those cells) what blocks it
        there (with the turns at a quarter, then three quarters of the way, too): `near_rects` and
        `discs`, those it touches at the start pose or on its way onto the lattice shrunk about their
        centres until it does not (`SHRINK_SCALES`), and the bounds unless it crosses them there.
        The footprint's overlap tests are compiled, or numpy's for the reference search (as before
        the compiled search: the reference is the planner as it was)."""
        grid = self.grid
        compiled = self.search == "compiled"
        # the start, and the way from it onto the lattice: its cell's centre at the nearest heading
        # (the snap moves a 2 m wide footprint's ends by up to 0.2 m)
        x, y, yaw = (float(v) for v in start)
        cx, cy = grid.centre(grid.cell((x, y)))
        turn = math.remainder(HEADINGS[nearest_heading(yaw)] - yaw, math.tau)
        fractions = np.linspace(0.0, 1.0, 5)
        pose = np.stack([x + fractions * (cx - x), y + fractions * (cy - y), yaw + fractions * turn], axis=1)

        placed = grid.placed_parts(parts, pose) if compiled else []

        def touched(r: Sequence[Rect], d: Sequence[Disc]) -> bool:
            if compiled:  # the footprint placed once for the many shrunk obstacles asked about
                return grid.placed_hits(placed, r, d)
            return bool(grid.footprint_hits(r, d, parts, pose, bounds=False, compiled=False).any())

        # near the start only what lies within the footprint's reach of it matters; what the footprint
        # touches there it may touch, but no deeper: it is shrunk until the start no longer touches it
        reach = max(math.hypot(abs(p.x) + p.half_x, abs(p.y) + p.half_y) for p in parts) + escape_m
        near_r: list[Rect] = []
        for r in near_rects:
            if math.hypot(r.x - x, r.y - y) < reach + math.hypot(r.half_x, r.half_y):
                for scale in SHRINK_SCALES:
                    smaller = Rect(r.x, r.y, r.yaw, scale * r.half_x, scale * r.half_y)
                    if not touched([smaller], []):
                        near_r.append(smaller)
                        break
        near_d: list[Disc] = []
        for d in discs:
            if math.hypot(d.x - x, d.y - y) < reach + d.radius:
                for scale in SHRINK_SCALES:
                    smaller_disc = Disc(d.x, d.y, scale * d.radius)
                    if not touched([], [smaller_disc]):
                        near_d.append(smaller_disc)
                        break
        near = (near_r, near_d)
        walls = self.wall_clearance_m
        off_bounds_at_start = bool(grid.footprint_hits([], [], parts, pose, bounds_margin_m=walls).any())
        angles = list(HEADINGS) + [HEADINGS[k] + 0.5 * _turn(k) for k in range(K)]
        layers: np.ndarray | LazyLayers
        if compiled:  # filled a tile at a time as the search reaches it
            # the footprint placed at every angle, once, if a new prop or a disc needs it
            footprint = functools.cache(lambda: PlacedFootprint.of(grid, parts, angles))
            kept = self._kept_props(rects, parts, angles, footprint)
            layers = self._lazy_layers(kept, discs, parts, footprint, len(angles))
        else:
            layers = self._props_layers(rects, parts, angles)
            if discs:
                robots = grid.footprint_layers([], discs, parts, angles, bounds=False, compiled=False)
                layers |= robots.reshape(len(angles), -1)
        # near the start, the few cells within `escape_m` at every angle at once (not the whole grid)
        si, sj = grid.cell((x, y))
        span = int(math.ceil(escape_m / grid.resolution))
        cells = [(i, j) for i in range(max(si - span, 0), min(si + span + 1, grid.nx))
                 for j in range(max(sj - span, 0), min(sj + span + 1, grid.ny))
                 if math.hypot(i - si, j - sj) <= escape_m / grid.resolution]
        centres = np.array([grid.centre(c) for c in cells])
        near_angles = angles + [HEADINGS[k] + f * _turn(k) for f in (0.25, 0.75) for k in range(K)]
        n_angles = len(near_angles)
        poses = np.column_stack([np.tile(centres[:, 0], n_angles), np.tile(centres[:, 1], n_angles),
                                 np.repeat(np.array(near_angles), len(centres))])
        hits = grid.footprint_hits(*near, parts, poses, bounds=not off_bounds_at_start, compiled=compiled,
                                   bounds_margin_m=walls)
        hits = hits.reshape(len(near_angles), -1)
        flat = [i * grid.ny + j for i, j in cells]
        return layers, flat, hits

    def _lazy_layers(self, kept: list[tuple[Rect, Any]], discs: Sequence[Disc], parts: Sequence[Rect],
                     placed: Callable[[], PlacedFootprint], angles: int) -> LazyLayers:
        """The compiled search's layers among the props `kept` (`_kept_props`) and `discs` (with the
        footprint `parts`, placed as `placed()` gives it): the last plan's, with the tiles it filled,
        where they are the same (a pair replans among props lying still, with no other robot about)."""
        assert self._kept_bounds is not None
        last = self._kept_layers
        discs_key = (tuple(discs), tuple(parts) if discs else ())
        if (last is not None and last[0] is self._kept_bounds and last[1] == discs_key
                and len(last[2]) == len(kept) and all(a is b for a, b in zip(last[2], kept, strict=True))):
            return last[3]
        layers = LazyLayers(self.grid, angles, self._kept_bounds, kept, [(d, placed()) for d in discs])
        self._kept_layers = (self._kept_bounds, discs_key, list(kept), layers)
        return layers

    def _kept_props(self, rects: Sequence[Rect], parts: Sequence[Rect], angles: list[float],
                    compute: Callable[[], Any]) -> list[tuple[Rect, Any]]:
        """Each of `rects` with its occupancy: the one computed last time (and the prop as it was then)
        while it lies within `KEEP_M` and `KEEP_RAD` of where it was then and the footprint's parts
        within the same of theirs, else `compute()`'s; the bounds' lines kept likewise."""
        if self._kept_parts is None or not _alike(self._kept_parts, parts):
            self._kept_parts = tuple(parts)
            self._kept_bounds = self.grid.bounds_lines(parts, angles, self.wall_clearance_m)
            self._kept_rects = []
        kept, used = self._kept_rects, []
        for rect in rects:
            entry = next((e for e in kept if _alike((e[0],), (rect,))), None)
            used.append(entry if entry is not None else (rect, compute()))
        self._kept_rects = used
        return used

    def _props_layers(self, rects: Sequence[Rect], parts: Sequence[Rect], angles: list[float]) -> np.ndarray:
        """(angles, cells) occupancy of the footprint `parts` among `rects` and the bounds (a new
        array), dense: the reference search's (`_kept_props`)."""
        grid = self.grid
        used = self._kept_props(rects, parts, angles, lambda: None)
        assert self._kept_bounds is not None
        rows, columns = self._kept_bounds
        layers = rows[:, :, None] | columns[:, None, :]
        for index, (rect, blocks) in enumerate(used):
            if blocks is None:
                blocks = grid.obstacle_blocks(rect, parts, angles, compiled=False)
                used[index] = (rect, blocks)
            for window, block in blocks:
                layers[(slice(None), *window)] |= block
        return layers.reshape(len(angles), -1)

    def _poses(self, s: int, parent: dict[int, int], n: int, ny: int) -> list[tuple[float, float, float]]:
        states = [s]
        while states[-1] in parent:
            states.append(parent[states[-1]])
        poses = []
        for state in reversed(states):
            k, cell = divmod(state, n)
            x, y = self.grid.centre(divmod(cell, ny))
            poses.append((x, y, HEADINGS[k]))
        return poses



@functools.lru_cache(maxsize=64)
def _goal_distances(nx: int, ny: int, gx0: float, gy0: float) -> np.ndarray:
    """`math.hypot` of every cell's (i - gx0, j - gy0) on an (nx, ny) grid, flat (i * ny + j), read-only:
    ~1 ms of Python per goal, and a process's carriers head for a handful of drop points."""
    dx = np.repeat(np.arange(nx) - gx0, ny).tolist()
    dy = np.tile(np.arange(ny) - gy0, nx).tolist()
    distances = np.array(list(map(math.hypot, dx, dy)))
    distances.flags.writeable = False
    return distances


def _alike(a: Sequence[Rect], b: Sequence[Rect]) -> bool:
    """Whether two lists of rectangles are the same but for moves and size changes within `KEEP_M` and
    turns within `KEEP_RAD`."""
    return len(a) == len(b) and all(
        abs(p.x - q.x) < KEEP_M and abs(p.y - q.y) < KEEP_M
        and abs(math.remainder(p.yaw - q.yaw, math.tau)) < KEEP_RAD
        and abs(p.half_x - q.half_x) < KEEP_M and abs(p.half_y - q.half_y) < KEEP_M
        for p, q in zip(a, b, strict=True))


def _turn(k: int) -> float:
    """The angle [rad] from lattice heading k to heading k + 1."""
    return math.remainder(HEADINGS[(k + 1) % K] - HEADINGS[k], math.tau)


def simplify(poses: Sequence[tuple[float, float, float]]) -> list[tuple[float, float, float]]:
    """The path's corners: the poses where it turns in place or changes heading or direction; the
    straight runs between them are kept as their two ends. A turn in place is kept in pieces of at most
    `MAX_TURN_PIECE_RAD`, so that turning each piece the shorter way round is the way the path turns
    (a path may turn 270 deg one way to keep a prop clear of what lies the other way)."""
    if len(poses) <= 2:
        return list(poses)
    out = [poses[0]]
    sweep = 0.0  # [rad] turned in place since the last corner kept
    for before, here, after in zip(poses, poses[1:], poses[2:], strict=False):
        move = _move(before, here)
        if move != _move(here, after):
            out.append(here)
            sweep = 0.0
        elif move[0] == "turn":
            sweep += math.remainder(here[2] - before[2], math.tau)
            if abs(sweep + math.remainder(after[2] - here[2], math.tau)) > MAX_TURN_PIECE_RAD:
                out.append(here)
                sweep = 0.0
    out.append(poses[-1])
    return out



def _move(a, b) -> tuple:
    """What kind of move leads from pose a to pose b: a turn, or a step (direction of travel, forward?)."""
    if math.isclose(a[0], b[0]) and math.isclose(a[1], b[1]):
        return ("turn",)
    bearing = math.atan2(b[1] - a[1], b[0] - a[0])
    forward = abs(math.remainder(bearing - a[2], math.tau)) < 0.5 * math.pi
    return ("step", round(b[2], 6), forward)


class LatticeFollower:
    """Drives a base along a lattice path: turns in place where the path does, and pursues each straight
    run (forward or back) at `speed_m_s`, slowing into its end; the twist is (v [m/s], omega [rad/s]).

    Args:
        path: the poses of `LatticePlanner.plan`; speed_m_s: cruise speed; lookahead_m: pursuit distance
        along the run; max_turn_rad_s: turn rate limit; heading_tolerance_rad: a turn is done within it;
        slow_m: the speed ramps down over this distance before a corner where it stops (a turn in
        place of `blend_rad` [rad] or more, a change of direction, the end); reach_m: a run is done
        this near its end. A smaller turn between two runs is driven through, not stopped for: the
        base's heading blends from one run to the next under pursuit.
    """

    def __init__(self, path: Sequence[tuple[float, float, float]], speed_m_s: float, lookahead_m: float = 0.4,
                 max_turn_rad_s: float = 0.3, heading_tolerance_rad: float = 0.06, slow_m: float = 0.4,
                 turn_gain: float = 1.5, reach_m: float = 0.05, blend_rad: float = 0.5):
        self.corners = simplify(path)
        # per run between two corners, computed once (a leg asks for them every control step): the kind
        # of move (`_move`), the turn's angle [rad] and the run's length [m]
        runs = list(zip(self.corners, self.corners[1:], strict=False))
        self._moves = [_move(a, b) for a, b in runs]
        self._turns = [abs(math.remainder(b[2] - a[2], math.tau)) for a, b in runs]
        self._lengths = [math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in runs]
        # the pursuit's numbers per run: its start, length (numpy's hypot) and unit direction, as `step`
        # computed them at every control step before (the same floats)
        self._pursuit: list[tuple[np.ndarray, float, np.ndarray, float, float] | None] = [
            None for _ in runs]
        self.speed_m_s = speed_m_s
        self.lookahead_m = lookahead_m
        self.max_turn_rad_s = max_turn_rad_s
        self.heading_tolerance_rad = heading_tolerance_rad
        self.slow_m = slow_m
        self.turn_gain = turn_gain
        self.reach_m = reach_m
        self.blend_rad = blend_rad
        self.index = 0  # the path runs from corner `index` to the next one now

    @property
    def done(self) -> bool:
        return self.index >= len(self.corners) - 1

    def off_path_m(self, pose: Sequence[float]) -> float:
        """How far [m] the base's (x, y) is from the run it follows now (0 when done)."""
        if self.done:
            return 0.0
        (ax, ay), (bx, by) = self.corners[self.index][:2], self.corners[self.index + 1][:2]
        px, py = float(pose[0]), float(pose[1])
        sx, sy = bx - ax, by - ay
        length = math.hypot(sx, sy)
        if length < 1e-9:
            return math.hypot(px - ax, py - ay)
        t = min(max(((px - ax) * sx + (py - ay) * sy) / length**2, 0.0), 1.0)
        return math.hypot(px - (ax + t * sx), py - (ay + t * sy))

    def turn_left_rad(self, pose: Sequence[float]) -> float | None:
        """What is left [rad] of the turn in place the base is making now at a corner of the path
        (None while it drives a straight run, or once done)."""
        if self.done:
            return None
        if self._moves[self.index][0] != "turn":
            return None
        return abs(math.remainder(self.corners[self.index + 1][2] - float(pose[2]), math.tau))

    def time_left_s(self, pose: Sequence[float]) -> float:
        """How long [s] following the rest of the path from `pose` takes at full speed: its straight runs
        at `speed_m_s`, its turns in place at `max_turn_rad_s` (the slow-downs into corners come on top;
        small turns driven through save some)."""
        if self.done:
            return 0.0
        turns = self.remaining_m(pose, turn_m_per_rad=1.0) - self.remaining_m(pose, turn_m_per_rad=0.0)
        return self.remaining_m(pose, turn_m_per_rad=0.0) / self.speed_m_s + turns / self.max_turn_rad_s

    def remaining_m(self, pose: Sequence[float], turn_m_per_rad: float = 0.5) -> float:
        """What is left of the path from `pose` [m]: the straight runs' lengths, the turns in place
        counted at `turn_m_per_rad` [m/rad] (the measure of progress along a path that may lead away
        from its goal to get round something)."""
        left = 0.0
        for k in range(self.index, len(self.corners) - 1):
            if self._moves[k][0] == "turn":
                if k == self.index:
                    left += turn_m_per_rad * abs(math.remainder(self.corners[k + 1][2] - pose[2], math.tau))
                else:
                    left += turn_m_per_rad * self._turns[k]
                continue
            length = self._lengths[k]
            if k == self.index:
                a, b = self.corners[k], self.corners[k + 1]
                u = ((b[0] - a[0]) / length, (b[1] - a[1]) / length)
                along = (pose[0] - a[0]) * u[0] + (pose[1] - a[1]) * u[1]
                length -= min(max(along, 0.0), length)
            left += length
        return left

    def _stops_after(self, k: int) -> bool:
        """Whether the base stops at corner k: the end, a reversal, or a turn too large to drive through."""
        if k + 1 >= len(self.corners):
            return True
        move = self._moves[k]
        if move[0] == "turn":
            if self._turns[k] >= self.blend_rad or k + 2 >= len(self.corners):
                return True
            move = self._moves[k + 1]
        before = self._moves[k - 1] if k > 0 else move
        return move[0] == "step" and before[0] == "step" and move[2] != before[2]

    def _run_pursuit(self, k: int) -> tuple[np.ndarray, float, np.ndarray, float, float]:
        """Run k's start (x, y) as an array, its length [m] (numpy's hypot) and its unit direction, as an
        array and as two floats; computed when first asked."""
        kept = self._pursuit[k]
        if kept is None:
            a, b = self.corners[k], self.corners[k + 1]
            start = np.array(a[:2], dtype=float)
            seg = np.array(b[:2], dtype=float) - start
            length = float(np.hypot(*seg))
            u = seg / length
            kept = self._pursuit[k] = (start, length, u, float(u[0]), float(u[1]))
        return kept

    def _turn(self, error: float) -> float:
        return min(max(self.turn_gain * error, -self.max_turn_rad_s), self.max_turn_rad_s)

    def step(self, pose: Sequence[float]) -> tuple[float, float]:
        """The twist (v, omega) for the base at `pose` (x, y, heading) [m, rad]; (0, 0) once done."""
        x, y, heading = (float(v) for v in pose)
        while not self.done:
            a, b = self.corners[self.index], self.corners[self.index + 1]
            move = self._moves[self.index]
            if move[0] == "turn":
                if (self._turns[self.index] < self.blend_rad and 0 < self.index
                        and self.index + 2 < len(self.corners)):
                    self.index += 1  # a small turn between two runs: driven through
                    continue
                error = math.remainder(b[2] - heading, math.tau)
                if abs(error) < self.heading_tolerance_rad:
                    self.index += 1
                    continue
                return 0.0, self._turn(error)
            start, length, u, ux, uy = self._run_pursuit(self.index)
            along = float(np.dot(np.array([x, y]) - start, u))  # (numpy's dot: its rounding)
            if along >= length - self.reach_m:
                self.index += 1
                continue
            forward = bool(move[2])
            ahead = min(length, max(along, 0.0) + self.lookahead_m)
            target_x, target_y = a[0] + ux * ahead, a[1] + uy * ahead  # (numpy's elementwise arithmetic)
            bearing = math.atan2(target_y - y, target_x - x) + (0.0 if forward else math.pi)
            alpha = math.remainder(bearing - heading, math.tau)
            if abs(alpha) > 0.6:  # far off the run's direction: face it first
                return 0.0, self._turn(alpha)
            speed = self.speed_m_s
            if self._stops_after(self.index + 1):
                speed *= min(1.0, max((length - along) / self.slow_m, 0.15))
            omega = 2.0 * speed * math.sin(alpha) / self.lookahead_m
            return (speed if forward else -speed), min(max(omega, -self.max_turn_rad_s), self.max_turn_rad_s)
        return 0.0, 0.0
