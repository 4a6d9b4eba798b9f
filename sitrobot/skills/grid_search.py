"""The grid planner's weighted A* and line-of-sight shortcut, compiled by numba: the same search and the
same shortening as `GridPlanner._astar` and `GridPlanner._shortcut` (pure Python
and numpy), cell for cell.

The A* expands the same cells in the same order: the same moves, the same float arithmetic (IEEE
double, no fastmath), a frontier ordered by the same keys (f, g, flat cell) with every key distinct (a
cell is pushed again only at a strictly lower cost, so any correct priority queue pops them in the one
order `heapq` does; the heap is `sitrobot.skills.lattice_search`'s). The heuristic is 1.5 times the
distance to the goal in cells, `math.sqrt` of the integer sum of squares here and `math.hypot` in the
reference: for integer offsets of up to 400 cells both are the correctly rounded square root
(tests/skills/test_grid_search.py checks every one); the planner searches larger grids with the
reference (`planner.MAX_COMPILED_CELLS`).

The shortcut samples each segment at the points numpy's linspace gives (`k * step + start`, the last
point the end itself), rounds them half to even (`np.rint`) and asks the occupancy there; it looks for
the farthest visible cell from the far end back, which is the cell the reference keeps.

Imported lazily by `sitrobot.skills.planner` (numba's import costs ~0.3 s); compiled once and cached
on disk. tests/skills/test_grid_search.py checks both against the reference on random grids.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from sitrobot.skills.lattice_search import _pop, _push

_jit = numba.njit(cache=True, error_model="numpy", nogil=True)


@_jit
def _astar(blocked, nx, ny, start_k, goal_k, weight, path):  # pragma: no cover (compiled)
    """Fill `path` (nx * ny,) with the flat cells (i * ny + j) from `start_k` to `goal_k`, start first,
    through cells not `blocked` (nx * ny,), 8-connected without cutting corners; the path's length,
    0 when there is none."""
    n = nx * ny
    gi, gj = goal_k // ny, goal_k % ny
    diagonal = math.sqrt(2.0)
    di_steps = (1, -1, 0, 0, 1, 1, -1, -1)
    dj_steps = (0, 0, 1, -1, 1, -1, 1, -1)
    best = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    capacity = 8 * n + 1  # each expansion pushes at most 8 entries, and a cell is expanded once
    hf = np.empty(capacity)
    hg = np.empty(capacity)
    hs = np.empty(capacity, dtype=np.int64)
    si, sj = start_k // ny, start_k % ny
    best[start_k] = 0.0
    size = _push(hf, hg, hs, 0, weight * math.sqrt(float((si - gi) ** 2 + (sj - gj) ** 2)), 0.0, start_k)
    while size > 0:
        cost, k = hg[0], hs[0]
        size = _pop(hf, hg, hs, size)
        if k == goal_k:
            length = 0
            while k >= 0:
                path[length] = k
                length += 1
                k = parent[k]
            path[:length] = path[:length][::-1].copy()
            return length
        if cost > best[k]:
            continue
        i, j = k // ny, k % ny
        for m in range(8):
            di, dj = di_steps[m], dj_steps[m]
            a, b = i + di, j + dj
            if not (0 <= a < nx and 0 <= b < ny):
                continue
            nk = a * ny + b
            if blocked[nk]:
                continue
            if di != 0 and dj != 0 and (blocked[i * ny + b] or blocked[a * ny + j]):
                continue  # no corner cutting
            new = cost + (1.0 if m < 4 else diagonal)
            if new < best[nk]:
                best[nk] = new
                parent[nk] = k
                size = _push(hf, hg, hs, size,
                             new + weight * math.sqrt(float((a - gi) ** 2 + (b - gj) ** 2)), new, nk)
    return 0


@_jit
def _sees(occupied, ai, aj, bi, bj):  # pragma: no cover (compiled)
    """Whether the segment from cell (ai, aj) to (bi, bj) crosses only free cells of `occupied`
    (nx, ny), sampled as `GridPlanner._visible_from` samples it."""
    count = int(max(abs(float(bi - ai)), abs(float(bj - aj))) * 2.0) + 1
    step_i = float(bi - ai) / count
    step_j = float(bj - aj) / count
    for index in range(count):
        ci = int(np.rint(float(index) * step_i + float(ai)))
        cj = int(np.rint(float(index) * step_j + float(aj)))
        if occupied[ci, cj]:
            return False
    return not occupied[bi, bj]


@_jit
def _shortcut(cells, occupied, out):  # pragma: no cover (compiled)
    """Fill `out` with the indices into `cells` (m, 2) of the kept cells, the first and the last among
    them; their number."""
    last = cells.shape[0] - 1
    out[0] = 0
    kept = 1
    k = 0
    while k < last:
        far = k + 1
        for m in range(last, k + 1, -1):
            if _sees(occupied, cells[k, 0], cells[k, 1], cells[m, 0], cells[m, 1]):
                far = m
                break
        out[kept] = far
        kept += 1
        k = far
    return kept


def astar(blocked: np.ndarray, nx: int, ny: int, start: tuple[int, int], goal: tuple[int, int],
          weight: float) -> list[tuple[int, int]] | None:
    """The cells (i, j) from `start` to `goal` through cells not `blocked` ((nx, ny) bool), or None."""
    path = np.empty(nx * ny, dtype=np.int64)
    length = _astar(np.ascontiguousarray(blocked).ravel(), int(nx), int(ny), start[0] * ny + start[1],
                    goal[0] * ny + goal[1], float(weight), path)
    if length == 0:
        return None
    return [divmod(k, ny) for k in path[:length].tolist()]


def shortcut(cells: list[tuple[int, int]], occupied: np.ndarray) -> list[tuple[int, int]]:
    """`cells` shortened by line of sight: from each kept cell to the farthest cell of the path it sees."""
    array = np.array(cells, dtype=np.int64).reshape(-1, 2)
    out = np.empty(len(cells), dtype=np.int64)
    kept = _shortcut(array, np.ascontiguousarray(occupied), out)
    return [cells[k] for k in out[:kept].tolist()]
