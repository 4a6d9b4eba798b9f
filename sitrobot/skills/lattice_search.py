"""The lattice planner's weighted A*, compiled by numba: the same search as
`LatticePlanner._search_reference` (pure Python over lists and dicts), on flat numpy arrays.

The two return the same path: the same moves in the same order, the same float arithmetic (IEEE
double, no fastmath: `cost + step` and `new + h` round the same), the heuristic read from a table the
caller fills with CPython's `math.hypot` (numba's hypot may round differently in the last bit), and a
frontier ordered by the same keys (f, g, state). Every key in the frontier is distinct (a state is
pushed again only at a strictly lower cost), so any correct priority queue pops them in the one order
`heapq` does. tests/skills/test_lattice_search.py checks the equality on random and recorded queries.

Imported lazily by `sitrobot.skills.lattice` (numba's import costs ~0.3 s), compiled once and cached
on disk (`cache=True`) like `sitrobot.situation.kernel`. Single-threaded.
"""

from __future__ import annotations

import threading

import numba
import numpy as np

from sitrobot.skills.footprint_kernels import fill_tile, tile_of

_jit = numba.njit(cache=True, error_model="numpy", nogil=True)


@_jit
def _before(f1, g1, s1, f2, g2, s2):  # pragma: no cover (compiled)
    """Whether the entry (f1, g1, s1) orders before (f2, g2, s2), as Python compares tuples."""
    if f1 != f2:
        return f1 < f2
    if g1 != g2:
        return g1 < g2
    return s1 < s2


@_jit
def _push(hf, hg, hs, size, f, g, s):  # pragma: no cover (compiled)
    """Push (f, g, s) onto the binary heap of `size` entries in hf, hg, hs; the new size."""
    i = size
    while i > 0:
        up = (i - 1) >> 1
        if not _before(f, g, s, hf[up], hg[up], hs[up]):
            break
        hf[i], hg[i], hs[i] = hf[up], hg[up], hs[up]
        i = up
    hf[i], hg[i], hs[i] = f, g, s
    return size + 1


@_jit
def _pop(hf, hg, hs, size):  # pragma: no cover (compiled)
    """Remove the heap's least entry (read it at index 0 first); the new size."""
    last = size - 1
    f, g, s = hf[last], hg[last], hs[last]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= last:
            break
        if child + 1 < last and _before(hf[child + 1], hg[child + 1], hs[child + 1],
                                        hf[child], hg[child], hs[child]):
            child += 1
        if not _before(hf[child], hg[child], hs[child], f, g, s):
            break
        hf[i], hg[i], hs[i] = hf[child], hg[child], hs[child]
        i = child
    hf[i], hg[i], hs[i] = f, g, s
    return last


@_jit
def _search(occupied, near, escape, goal, h, steps, middles, lengths, nx, ny, start_s,
            turn_cost, reverse, max_expansions, best, parent, f, g, s, reached, done, scene, tile,
            tiles_y):  # pragma: no cover
    """The goal state reached, or -1 (none, or more than `max_expansions` states expanded); `parent`
    (K * nx * ny,) is filled with each reached state's predecessor (-1: none). best and parent
    (K * nx * ny,) come filled with inf and -1; f, g, s (at least 4 * max_expansions + 1) are the
    frontier's room; reached[0] is set to the number of states reached, listed in reached[1:] (so
    the next search resets only those).

    occupied (2K, n): per heading, then per turn's halfway heading, whether the footprint is blocked
    in each cell, filled a tile at a time as the search reads it (`done` per tile, `scene`, `tile`
    and `tiles_y` as `footprint_kernels.fill_tile` takes them); near (n,): each cell's column in
    `escape`, -1 for the cells not near the start; escape (4K, cells near the start): what blocks the
    footprint there instead, per heading, per turn's halfway heading, then the turns at a quarter and
    at three quarters of the way; goal
    (K, n): the goal states; h (n,): the heuristic per cell; steps, middles (K, 2): a step's end and
    middle offsets in cells; lengths (K,): a step's length in cells."""
    k_count = steps.shape[0]
    n = nx * ny
    start_cell = start_s % n
    best[start_s] = 0.0
    reached[0] = 1
    reached[1] = start_s
    size = _push(f, g, s, 0, h[start_cell], 0.0, start_s)
    expansions = 0
    moves = np.empty(4, dtype=np.int64)
    costs = np.empty(4)
    while size > 0:
        cost, state = g[0], s[0]
        size = _pop(f, g, s, size)
        if cost > best[state]:
            continue
        k = state // n
        cell = state - k * n
        i = cell // ny
        j = cell - i * ny
        if goal[k, cell]:
            return state
        expansions += 1
        held = tile_of(cell, tile, tiles_y, ny)
        if not done[held]:  # (the scene is passed only to fill: passing it costs more than the test)
            fill_tile(held, occupied, done, scene, tile, tiles_y, nx, ny)
        if expansions > max_expansions:
            return -1
        count = 0
        di, dj = steps[k, 0], steps[k, 1]
        mi, mj = middles[k, 0], middles[k, 1]
        for sign in (1, -1):
            a, b = i + sign * di, j + sign * dj
            if not (0 <= a < nx and 0 <= b < ny):
                continue
            end, middle = a * ny + b, (i + sign * mi) * ny + (j + sign * mj)
            for c in (end, middle):
                held = tile_of(c, tile, tiles_y, ny)
                if not done[held]:
                    fill_tile(held, occupied, done, scene, tile, tiles_y, nx, ny)
            # (near the start the escape occupancy; written out: a call passing the arrays costs more)
            m, m2 = near[end], near[middle]
            if (escape[k, m] if m >= 0 else occupied[k, end]) or (
                    escape[k, m2] if m2 >= 0 else occupied[k, middle]):
                continue
            moves[count] = k * n + end
            costs[count] = (1.0 if sign == 1 else reverse) * lengths[k]
            count += 1
        for turn in (1, -1):
            k2 = (k + turn) % k_count
            t = k if turn == 1 else k2  # the turn from heading t to t + 1, either way
            m = near[cell]
            if m >= 0:
                if (escape[k2, m] or escape[k_count + t, m] or escape[2 * k_count + t, m]
                        or escape[3 * k_count + t, m]):
                    continue
            elif occupied[k2, cell] or occupied[k_count + t, cell]:
                continue
            moves[count] = k2 * n + cell
            costs[count] = turn_cost
            count += 1
        for m in range(count):
            s2 = moves[m]
            new = cost + costs[m]
            if new < best[s2]:
                if best[s2] == np.inf:
                    reached[0] += 1
                    reached[reached[0]] = s2
                best[s2] = new
                parent[s2] = state
                size = _push(f, g, s, size, new + h[s2 % n], new, s2)
    return -1


class Workspace:
    """The search's arrays, kept between the searches of one planner: fresh arrays of this size
    (~6 MB) cost more in page faults than the search itself, and of best and parent only the
    entries the last search reached are reset."""

    def __init__(self) -> None:
        self.best = np.empty(0)
        self.parent = np.empty(0, dtype=np.int64)
        self.frontier = (np.empty(0), np.empty(0), np.empty(0, dtype=np.int64))
        self.reached = np.zeros(1, dtype=np.int64)  # [count, states...] of the last search

    def ready(self, states: int, capacity: int) -> None:
        """Room for `states` states and a frontier of `capacity` entries; best inf, parent -1."""
        if self.best.size != states:
            self.best = np.full(states, np.inf)
            self.parent = np.full(states, -1, dtype=np.int64)
        else:
            last = self.reached[1:1 + self.reached[0]]
            self.best[last] = np.inf
            self.parent[last] = -1
        self.reached[0] = 0
        if self.frontier[0].size < capacity:
            self.frontier = (np.empty(capacity), np.empty(capacity), np.empty(capacity, dtype=np.int64))
            self.reached = np.zeros(capacity + 1, dtype=np.int64)

_THREADS = threading.local()


def workspace() -> Workspace:
    """This thread's workspace, shared by its planners (a search runs to its end before the next
    starts; threads that plan at once, as a Dask worker's may, each have their own)."""
    work = getattr(_THREADS, "workspace", None)
    if work is None:
        work = _THREADS.workspace = Workspace()
    return work


def search(occupied: np.ndarray, near: np.ndarray, escape: np.ndarray, goal: np.ndarray,
           h: np.ndarray, steps: np.ndarray, middles: np.ndarray, lengths: np.ndarray, nx: int, ny: int,
           start_s: int, turn_cost: float, reverse: float, max_expansions: int, lazy: tuple,
           workspace: Workspace | None = None) -> tuple[int, np.ndarray]:
    """Run the compiled search (see `_search`; arrays as it takes them: bool occupancy, float64
    costs, int64 offsets; `lazy`: `LazyLayers.kernel_args` of the occupancy): (the goal state or
    -1, the parent of every state, -1: none; the workspace's array, valid until its next search)."""
    work = workspace if workspace is not None else Workspace()
    work.ready(steps.shape[0] * nx * ny, 4 * max_expansions + 8)
    found = _search(occupied, near, escape, goal, h, steps, middles, lengths, int(nx), int(ny),
                    int(start_s), float(turn_cost), float(reverse), int(max_expansions), work.best,
                    work.parent, *work.frontier, work.reached, *lazy)
    return int(found), work.parent
