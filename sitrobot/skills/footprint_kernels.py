"""The footprint's overlap tests of `sitrobot.skills.planner`, compiled by numba: the same arithmetic in
the same order as its numpy functions `_rects_overlap_cs` and `_disc_overlaps_cs`, one cell or pose
at a time, so each test is decided on the same rounded numbers (IEEE double, no fastmath, no fused
multiply-add); the cosines and sines come in computed by numpy and `math` as the numpy path computes
them (numba's may round differently). The lattice planner calls them some 10^5 times per plan (every
cell near a start at 64 angles, every prop's window at 32 headings), where numpy's per-call cost and
its temporary arrays cost more than the tests. tests/skills/test_footprint_kernels.py checks them
against the numpy functions cell for cell.

Imported lazily by the planner (numba's import costs ~0.3 s); compiled once and cached on disk.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_jit = numba.njit(cache=True, error_model="numpy", nogil=True)


@_jit
def _reach(ca, sa, cb, sb, phx, phy, rhx, rhy, ux, uy):  # pragma: no cover (compiled)
    """Half the extent of the part (cos ca, sin sa, half extents phx, phy) and the rectangle (cb, sb,
    rhx, rhy) together along the axis (ux, uy): `_rects_overlap_cs`'s `reach`, term by term."""
    return (phx * abs(ca * ux + sa * uy) + phy * abs(-sa * ux + ca * uy)
            + rhx * abs(cb * ux + sb * uy) + rhy * abs(-sb * ux + cb * uy))


@_jit
def _rect_overlaps(dx, dy, ca, sa, cb, sb, phx, phy, rhx, rhy):  # pragma: no cover (compiled)
    """The separating axis test of `_rects_overlap_cs` for one offset (dx, dy) of the part's centre
    from the rectangle's: overlapping along each of the four edge normals, in its order."""
    if not abs(dx * ca + dy * sa) <= _reach(ca, sa, cb, sb, phx, phy, rhx, rhy, ca, sa):
        return False
    if not abs(dx * -sa + dy * ca) <= _reach(ca, sa, cb, sb, phx, phy, rhx, rhy, -sa, ca):
        return False
    if not abs(dx * cb + dy * sb) <= _reach(ca, sa, cb, sb, phx, phy, rhx, rhy, cb, sb):
        return False
    return abs(dx * -sb + dy * cb) <= _reach(ca, sa, cb, sb, phx, phy, rhx, rhy, -sb, cb)


@_jit
def _disc_overlaps(dx, dy, ca, sa, phx, phy, radius_sq):  # pragma: no cover (compiled)
    """`_disc_overlaps_cs` for the disc's centre offset (dx, dy) from the part's."""
    lx = max(abs(ca * dx + sa * dy) - phx, 0.0)
    ly = max(abs(-sa * dx + ca * dy) - phy, 0.0)
    return lx * lx + ly * ly < radius_sq


@_jit
def pose_hits(px, py, ca, sa, phx, phy, rects, discs, bounds, hits):  # pragma: no cover (compiled)
    """OR into hits (n,) whether the part (half extents phx, phy) centred at (px, py) (n,) with the
    cosine and sine ca, sa (n,) of its yaw overlaps one of `rects` (R, 6: x, y, cos and sin of the
    yaw, half extents) or `discs` (D, 3: x, y, radius squared), or crosses `bounds` (x_min, x_max,
    y_min, y_max; none if empty) as `GridPlanner._off_bounds_cs` tests it."""
    for m in range(px.shape[0]):
        if hits[m]:
            continue
        x, y, c, s = px[m], py[m], ca[m], sa[m]
        if bounds.shape[0]:
            ac, as_ = abs(c), abs(s)
            reach_x = phx * ac + phy * as_
            reach_y = phx * as_ + phy * ac
            if (x - reach_x < bounds[0] or x + reach_x > bounds[1] or y - reach_y < bounds[2]
                    or y + reach_y > bounds[3]):
                hits[m] = True
                continue
        for r in range(rects.shape[0]):
            if _rect_overlaps(x - rects[r, 0], y - rects[r, 1], c, s, rects[r, 2], rects[r, 3], phx, phy,
                              rects[r, 4], rects[r, 5]):
                hits[m] = True
                break
        if hits[m]:
            continue
        for d in range(discs.shape[0]):
            if _disc_overlaps(discs[d, 0] - x, discs[d, 1] - y, c, s, phx, phy, discs[d, 2]):
                hits[m] = True
                break


@_jit
def rect_cells(xs, ys, ox, oy, ca, sa, phx, phy, rect, out, i_off, j_off):  # pragma: no cover (compiled)
    """OR into out[a, i_off + i, j_off + j] whether the part (half extents phx, phy; at heading a its
    centre off the cell's by (ox[a], oy[a]), its yaw's cosine and sine ca[a], sa[a]) overlaps the
    rectangle `rect` (6: as for `pose_hits`) with its centre on the cell centre (xs[i], ys[j]). The
    reaches per heading and the products dx * ux per row and dy * uy per column are the numbers
    `_rect_overlaps` computes at each cell, computed once. Rows and columns whose centre lies farther
    along x or y than the two half diagonals (and a micrometre, far beyond any rounding) cannot
    overlap, and are left untested."""
    rx, ry, cb, sb, rhx, rhy = rect[0], rect[1], rect[2], rect[3], rect[4], rect[5]
    ux = np.empty(4)
    uy = np.empty(4)
    reach = np.empty(4)
    along_x = np.empty((xs.shape[0], 4))
    along_y = np.empty((ys.shape[0], 4))
    apart = math.sqrt(phx * phx + phy * phy) + math.sqrt(rhx * rhx + rhy * rhy) + 1e-6
    for a in range(ox.shape[0]):
        c, s = ca[a], sa[a]
        ux[0], uy[0], ux[1], uy[1], ux[2], uy[2], ux[3], uy[3] = c, s, -s, c, cb, sb, -sb, cb
        for e in range(4):
            reach[e] = _reach(c, s, cb, sb, phx, phy, rhx, rhy, ux[e], uy[e])
        for i in range(xs.shape[0]):
            dx = (xs[i] + ox[a]) - rx
            for e in range(4):
                along_x[i, e] = dx * ux[e]
        # the columns near enough (ys ascend: they are one run, j0 to j1)
        j0, j1 = ys.shape[0], 0
        for j in range(ys.shape[0]):
            dy = (ys[j] + oy[a]) - ry
            if abs(dy) <= apart:
                j0, j1 = min(j0, j), j + 1
            for e in range(4):
                along_y[j, e] = dy * uy[e]
        for i in range(xs.shape[0]):
            if not abs((xs[i] + ox[a]) - rx) <= apart:
                continue
            for j in range(j0, j1):
                if (abs(along_x[i, 0] + along_y[j, 0]) <= reach[0]
                        and abs(along_x[i, 1] + along_y[j, 1]) <= reach[1]
                        and abs(along_x[i, 2] + along_y[j, 2]) <= reach[2]
                        and abs(along_x[i, 3] + along_y[j, 3]) <= reach[3]):
                    out[a, i_off + i, j_off + j] = True


@_jit
def disc_cells(xs, ys, ox, oy, ca, sa, phx, phy, disc, out, i_off, j_off):  # pragma: no cover (compiled)
    """`rect_cells` for the disc `disc` (3: x, y, radius squared)."""
    for a in range(ox.shape[0]):
        for i in range(xs.shape[0]):
            dx = disc[0] - (xs[i] + ox[a])
            for j in range(ys.shape[0]):
                dy = disc[1] - (ys[j] + oy[a])
                if _disc_overlaps(dx, dy, ca[a], sa[a], phx, phy, disc[2]):
                    out[a, i_off + i, j_off + j] = True


@_jit
def rect_block(xs, ys, ox, oy, ca, sa, phx, phy, rect, out):  # pragma: no cover (compiled)
    """out (A, len(xs), len(ys)): `rect_cells` on a block of its own (False where it does not overlap)."""
    out[:] = False
    rect_cells(xs, ys, ox, oy, ca, sa, phx, phy, rect, out, 0, 0)


@_jit
def disc_block(xs, ys, ox, oy, ca, sa, phx, phy, disc, out):  # pragma: no cover (compiled)
    """`rect_block` for the disc `disc` (3: x, y, radius squared)."""
    out[:] = False
    disc_cells(xs, ys, ox, oy, ca, sa, phx, phy, disc, out, 0, 0)


def rects_array(rects) -> np.ndarray:
    """(R, 6) rows of x, y, the cosine and sine of the yaw (`math`'s, as the numpy path's), half extents."""
    return np.array([(r.x, r.y, math.cos(r.yaw), math.sin(r.yaw), r.half_x, r.half_y) for r in rects],
                    dtype=float).reshape(-1, 6)


def discs_array(discs) -> np.ndarray:
    """(D, 3) rows of x, y and the radius squared (as the numpy path squares it)."""
    return np.array([(d.x, d.y, d.radius * d.radius) for d in discs], dtype=float).reshape(-1, 3)


@_jit
def union_windows(nx, ny, x_min, y_min, res, ox, oy, reaches, x, y):  # pragma: no cover (compiled)
    """(P, 4) per part p the window (i0, i1, j0, j1; i0 -1 where every heading misses the grid) of the
    cells whose centre the obstacle at (x, y) may come within reaches[p] [m] of the part's centre
    at any of its A headings (ox, oy (P, A): the part's centre's offset from the cell centre):
    `GridPlanner._union_window`'s arithmetic, a cell of margin on every side."""
    windows = np.full((ox.shape[0], 4), -1, dtype=np.int64)
    for p in range(ox.shape[0]):
        radius = reaches[p]
        found = False
        lo_i, hi_i, lo_j, hi_j = 0, 0, 0, 0
        for a in range(ox.shape[1]):
            px = x - ox[p, a]
            py = y - oy[p, a]
            i0 = max(int(np.floor((px - radius - x_min) / res)) - 1, 0)
            i1 = min(int(np.ceil((px + radius - x_min) / res)) + 1, nx)
            j0 = max(int(np.floor((py - radius - y_min) / res)) - 1, 0)
            j1 = min(int(np.ceil((py + radius - y_min) / res)) + 1, ny)
            if i0 < i1 and j0 < j1:
                if not found:
                    lo_i, hi_i, lo_j, hi_j = i0, i1, j0, j1
                    found = True
                else:
                    lo_i, hi_i = min(lo_i, i0), max(hi_i, i1)
                    lo_j, hi_j = min(lo_j, j0), max(hi_j, j1)
        if found:
            windows[p, 0], windows[p, 1], windows[p, 2], windows[p, 3] = lo_i, hi_i, lo_j, hi_j
    return windows


@_jit
def obstacle_blocks(xs, ys, x_min, y_min, res, ox, oy, ca, sa, halves, reaches, obstacle,
                    is_rect):  # pragma: no cover (compiled)
    """Every part's window and block of `GridPlanner.obstacle_blocks` in one call: per part p (P of
    them; ox, oy, ca, sa (P, A): its centre's offset from the cell centre and its yaw's cosine and sine
    at each of A headings; halves (P, 2) its half extents; reaches (P,) how near [m] the obstacle's
    centre may come to the part's) the window (i0, i1, j0, j1; i0 -1 when every heading misses the
    grid), `_union_window`'s arithmetic, and the block (A, i1 - i0, j1 - j0) of `rect_block` for the
    rectangle row `obstacle` (`is_rect`) or `disc_block` for the disc row. The blocks lie one after
    the other in the flat array returned with the windows."""
    headings = ox.shape[1]
    windows = union_windows(xs.shape[0], ys.shape[0], x_min, y_min, res, ox, oy, reaches, obstacle[0],
                            obstacle[1])
    total = 0
    for p in range(ox.shape[0]):
        if windows[p, 0] >= 0:
            total += headings * (windows[p, 1] - windows[p, 0]) * (windows[p, 3] - windows[p, 2])
    flat = np.empty(total, dtype=np.bool_)
    start = 0
    for p in range(ox.shape[0]):
        if windows[p, 0] < 0:
            continue
        i0, i1, j0, j1 = windows[p, 0], windows[p, 1], windows[p, 2], windows[p, 3]
        size = headings * (i1 - i0) * (j1 - j0)
        out = flat[start:start + size].reshape((headings, i1 - i0, j1 - j0))
        if is_rect:
            rect_block(xs[i0:i1], ys[j0:j1], ox[p], oy[p], ca[p], sa[p], halves[p, 0], halves[p, 1],
                       obstacle, out)
        else:
            disc_block(xs[i0:i1], ys[j0:j1], ox[p], oy[p], ca[p], sa[p], halves[p, 0], halves[p, 1],
                       obstacle, out)
        start += size
    return windows, flat


@_jit
def _fill_obstacles(grid, xs, ys, i_lo, i_hi, j_lo, j_hi, rows, ox, oy, ca, sa, halves, windows,
                    is_rect):  # pragma: no cover (compiled)
    """OR into `grid` (A, nx, ny), within rows i_lo..i_hi and columns j_lo..j_hi, where the footprint
    placed for each obstacle (`fill_tile`'s arrays) overlaps it: `rect_cells` for rectangles (`is_rect`),
    `disc_cells` for discs, each part within its window."""
    for g in range(rows.shape[0]):
        for p in range(windows.shape[1]):
            i0, i1 = max(windows[g, p, 0], i_lo), min(windows[g, p, 1], i_hi)
            j0, j1 = max(windows[g, p, 2], j_lo), min(windows[g, p, 3], j_hi)
            if windows[g, p, 0] < 0 or i0 >= i1 or j0 >= j1:
                continue
            if is_rect:
                rect_cells(xs[i0:i1], ys[j0:j1], ox[g, p], oy[g, p], ca[g, p], sa[g, p], halves[g, p, 0],
                           halves[g, p, 1], rows[g], grid, i0, j0)
            else:
                disc_cells(xs[i0:i1], ys[j0:j1], ox[g, p], oy[g, p], ca[g, p], sa[g, p], halves[g, p, 0],
                           halves[g, p, 1], rows[g], grid, i0, j0)


@_jit
def fill_tile(t, occupied, done, scene, tile, tiles_y, nx, ny):  # pragma: no cover (compiled)
    """Fill tile `t` (tile x tile cells, tiles_y of them per column of tiles) of the lattice's
    occupancy `occupied` (A, nx * ny) and mark it in `done`: what `LatticePlanner`'s dense layers hold
    there (the bounds' rows and columns OR-ed, every rectangle's `rect_cells` and every disc's
    `disc_cells` within its window), the same cells. `scene` as `sitrobot.skills.lattice_layers`
    builds it: the cell centres xs, ys; the bounds' rows (A, nx) and columns (A, ny); the rectangles
    (R, 6) and discs (D, 3), each with the footprint placed for it (offsets and cosines, sines (G, P,
    A); half extents (G, P, 2)) and its window per part (G, P, 4; i0 -1: none)."""
    (xs, ys, rows, columns, rects, r_ox, r_oy, r_ca, r_sa, r_halves, r_windows,
     discs, d_ox, d_oy, d_ca, d_sa, d_halves, d_windows) = scene
    grid = occupied.reshape((occupied.shape[0], nx, ny))
    i_lo = (t // tiles_y) * tile
    j_lo = (t % tiles_y) * tile
    i_hi, j_hi = min(i_lo + tile, nx), min(j_lo + tile, ny)
    for a in range(grid.shape[0]):
        for i in range(i_lo, i_hi):
            for j in range(j_lo, j_hi):
                grid[a, i, j] = rows[a, i] or columns[a, j]
    _fill_obstacles(grid, xs, ys, i_lo, i_hi, j_lo, j_hi, rects, r_ox, r_oy, r_ca, r_sa, r_halves, r_windows,
                    True)
    _fill_obstacles(grid, xs, ys, i_lo, i_hi, j_lo, j_hi, discs, d_ox, d_oy, d_ca, d_sa, d_halves, d_windows,
                    False)
    done[t] = True


@_jit
def tile_of(cell, tile, tiles_y, ny):  # pragma: no cover (compiled)
    """The tile (`fill_tile`'s numbering) that holds the flat cell `cell` (i * ny + j)."""
    i = cell // ny
    return (i // tile) * tiles_y + (cell - i * ny) // tile


@_jit
def fill_cells(cells, occupied, done, scene, tile, tiles_y, nx, ny):  # pragma: no cover (compiled)
    """`fill_tile` every tile that holds one of the flat cells `cells` (i * ny + j) and is not done."""
    for m in range(cells.shape[0]):
        t = tile_of(cells[m], tile, tiles_y, ny)
        if not done[t]:
            fill_tile(t, occupied, done, scene, tile, tiles_y, nx, ny)
