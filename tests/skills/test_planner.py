"""The grid planner: occupancy of grown obstacles, paths around them, no path when walled in."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.skills.planner import Disc, GridPlanner, Rect

PLANNER = GridPlanner((-3.0, 3.0, -2.0, 2.0), resolution=0.1)


def test_occupancy_grows_rectangles_by_the_radius_and_marks_walls():
    occupied = PLANNER.occupancy([Rect(0.0, 0.0, 0.0, 0.5, 0.2)], [], inflate=0.3)
    assert occupied[PLANNER.cell((0.75, 0.0))]  # 0.25 from the long end: within 0.3
    assert not occupied[PLANNER.cell((0.85, 0.0))]  # 0.35 away
    assert occupied[PLANNER.cell((0.0, 0.45))] and not occupied[PLANNER.cell((0.0, 0.55))]
    assert occupied[PLANNER.cell((-2.95, 0.0))]  # the wall band
    turned = PLANNER.occupancy([Rect(0.0, 0.0, math.pi / 2, 0.5, 0.2)], [], inflate=0.3)
    assert turned[PLANNER.cell((0.0, 0.75))] and not turned[PLANNER.cell((0.75, 0.0))]


def test_the_wall_band_is_kept_for_a_bounded_number_of_radii():
    from sitrobot.skills.planner import WALL_RADII_KEPT

    planner = GridPlanner((-3.0, 3.0, -2.0, 2.0), resolution=0.1)
    radii = [0.1 + 0.01 * k for k in range(WALL_RADII_KEPT + 5)]
    bands = [planner.occupancy([], [], inflate=r) for r in radii]
    assert len(planner._wall_cache) == WALL_RADII_KEPT
    again = planner.occupancy([], [], inflate=radii[0])  # computed afresh: the same cells
    assert np.array_equal(again, bands[0])
    near_wall = planner.cell((-2.75, 0.0))  # 0.25 m from the wall: within the widest band only
    assert bands[-1][near_wall] and not bands[0][near_wall]


def test_path_goes_around_a_wall_of_obstacles_and_keeps_clear():
    wall = Rect(0.0, -0.5, 0.0, 0.1, 1.5)  # from y=-2 to y=1: the gap is at the top
    occupied = PLANNER.occupancy([wall], [Disc(1.5, 1.0, 0.2)], inflate=0.3)
    path = PLANNER.plan((-2.0, -1.0), (2.0, -1.0), occupied)
    assert path is not None and path[-1] == (2.0, -1.0)
    points = np.array([(-2.0, -1.0), *path])
    # densely sample the segments: every sample must be in a free cell
    for a, b in zip(points[:-1], points[1:], strict=True):
        for s in np.linspace(0, 1, 30):
            assert not occupied[PLANNER.cell(a + s * (b - a))]
    assert max(p[1] for p in path) > 1.0  # it went over the top of the wall


def test_no_path_when_the_goal_is_walled_in():
    box = [Rect(2.0, 0.0, 0.0, 0.05, 0.8), Rect(1.2, 0.8, 0.0, 0.85, 0.05), Rect(1.2, -0.8, 0.0, 0.85, 0.05),
           Rect(0.4, 0.0, 0.0, 0.05, 0.8)]
    occupied = PLANNER.occupancy(box, [], inflate=0.1)
    assert PLANNER.plan((-2.0, 0.0), (1.2, 0.0), occupied) is None


def _occupancy_every_cell(planner, rects, discs, inflate):
    """The occupancy grid tested on every cell (what the windowed `occupancy` must equal)."""
    x_min, x_max, y_min, y_max = planner.bounds
    cx, cy = planner._cx, planner._cy
    occupied = (cx < x_min + inflate) | (cx > x_max - inflate)
    occupied |= (cy < y_min + inflate) | (cy > y_max - inflate)
    for r in rects:
        c, s = math.cos(r.yaw), math.sin(r.yaw)
        lx = np.maximum(np.abs(c * (cx - r.x) + s * (cy - r.y)) - r.half_x, 0.0)
        ly = np.maximum(np.abs(-s * (cx - r.x) + c * (cy - r.y)) - r.half_y, 0.0)
        occupied |= lx * lx + ly * ly < inflate * inflate
    for d in discs:
        occupied |= (cx - d.x) ** 2 + (cy - d.y) ** 2 < (d.radius + inflate) ** 2
    return occupied


# obstacles in and around the grid, some reaching past its walls, some wholly outside it
OBSTACLES = dict(
    rects=st.lists(st.tuples(st.floats(-7, 7), st.floats(-6, 6), st.floats(-4, 4), st.floats(0.01, 1.0),
                             st.floats(0.01, 1.0)), max_size=6),
    discs=st.lists(st.tuples(st.floats(-7, 7), st.floats(-6, 6), st.floats(0.0, 0.6)), max_size=3),
    inflate=st.floats(0.0, 0.8),
)


@settings(max_examples=60, deadline=None)
@given(**OBSTACLES)
def test_windowed_occupancy_equals_testing_every_cell(rects, discs, inflate):
    rects = [Rect(*r) for r in rects]  # some reach past the walls, some lie wholly outside the grid
    discs = [Disc(*d) for d in discs]
    expected = _occupancy_every_cell(PLANNER, rects, discs, inflate)
    np.testing.assert_array_equal(PLANNER.occupancy(rects, discs, inflate), expected)
    # again: from the walls and the rectangles' cells kept by the first call
    np.testing.assert_array_equal(PLANNER.occupancy(rects, discs, inflate), expected)


@settings(max_examples=80, deadline=None)
@given(**OBSTACLES)
def test_occupied_cells_are_the_occupancy_grid_at_those_cells(rects, discs, inflate):
    rects = [Rect(*r) for r in rects]
    discs = [Disc(*d) for d in discs]
    grid = PLANNER.occupancy(rects, discs, inflate)
    every = [(i, j) for i in range(PLANNER.nx) for j in range(PLANNER.ny)]
    assert PLANNER.occupied_cells(every, rects, discs, inflate) == grid.ravel().tolist()


cells = st.tuples(st.integers(0, PLANNER.nx - 1), st.integers(0, PLANNER.ny - 1))


@settings(max_examples=60, deadline=None)
@given(start=cells, ends=st.lists(cells, min_size=1, max_size=25), seed=st.integers(0, 2**31))
def test_line_of_sight_of_many_segments_equals_sampling_each_alone(start, ends, seed):
    occupied = np.random.default_rng(seed).random((PLANNER.nx, PLANNER.ny)) < 0.03
    expected = []
    for end in ends:  # each segment sampled alone, twice per cell, with numpy's linspace
        n = int(max(abs(end[0] - start[0]), abs(end[1] - start[1])) * 2) + 1
        ii = np.rint(np.linspace(start[0], end[0], n + 1)).astype(int)
        jj = np.rint(np.linspace(start[1], end[1], n + 1)).astype(int)
        expected.append(not occupied[ii, jj].any())
    assert PLANNER._visible_from(start, ends, occupied).tolist() == expected


SMALL = GridPlanner((0.0, 2.0, 0.0, 1.6), resolution=0.1)  # 20 x 16 cells
small_cells = st.tuples(st.integers(0, SMALL.nx - 1), st.integers(0, SMALL.ny - 1))


@settings(max_examples=80, deadline=None)
@given(start=small_cells, goal=small_cells, density=st.floats(0.0, 0.45), seed=st.integers(0, 2**31))
def test_astar_paths_are_free_connected_without_corner_cuts_and_found_when_one_exists(start, goal, density,
                                                                                       seed):
    from scipy import ndimage

    occupied = np.random.default_rng(seed).random((SMALL.nx, SMALL.ny)) < density
    occupied[start] = occupied[goal] = False
    path = SMALL._astar(start, goal, occupied)
    four, _ = ndimage.label(~occupied)  # 4-connected free regions: a path exists within one
    eight, _ = ndimage.label(~occupied, structure=np.ones((3, 3)))  # none can leave an 8-connected one
    if four[start] == four[goal]:
        assert path is not None
    if eight[start] != eight[goal]:
        assert path is None
    if path is None:
        return
    assert path[0] == start and path[-1] == goal
    for (i, j), (a, b) in zip(path, path[1:], strict=False):
        assert max(abs(a - i), abs(b - j)) == 1 and not occupied[a, b]
        if a != i and b != j:
            assert not occupied[i, b] and not occupied[a, j]  # no corner cutting


# --- a footprint's true shape ------------------------------------------------------------------------

def _corners(x, y, yaw, half_x, half_y):
    c, s = math.cos(yaw), math.sin(yaw)
    return [(x + c * a - s * b, y + s * a + c * b) for a, b in
            ((half_x, half_y), (-half_x, half_y), (-half_x, -half_y), (half_x, -half_y))]


def _inside(point, rect, eps):
    c, s = math.cos(rect.yaw), math.sin(rect.yaw)
    dx, dy = point[0] - rect.x, point[1] - rect.y
    return abs(c * dx + s * dy) <= rect.half_x + eps and abs(-s * dx + c * dy) <= rect.half_y + eps


def _sampled_overlap(a: Rect, b: Rect, eps: float) -> bool:
    """Whether two rectangles overlap, by a grid of points over each tested against the other (a
    shape-agnostic reference for the separating axis test, within `eps` [m])."""
    for one, other in ((a, b), (b, a)):
        c, s = math.cos(one.yaw), math.sin(one.yaw)
        for u in np.linspace(-1, 1, 21):
            for v in np.linspace(-1, 1, 21):
                px = one.x + c * u * one.half_x - s * v * one.half_y
                py = one.y + s * u * one.half_x + c * v * one.half_y
                if _inside((px, py), other, eps):
                    return True
    return False


rect_args = st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-4, 4), st.floats(0.05, 0.8),
                      st.floats(0.05, 0.8))
# a scene's props and robots, and a footprint of up to three parts, as constructor arguments
scene_rects = st.lists(st.tuples(st.floats(-7, 7), st.floats(-6, 6), st.floats(-4, 4), st.floats(0.05, 1.0),
                                 st.floats(0.05, 1.0)), max_size=5)
scene_discs = st.lists(st.tuples(st.floats(-7, 7), st.floats(-6, 6), st.floats(0.05, 0.6)), max_size=2)
footprints = st.lists(rect_args, min_size=1, max_size=3)


@settings(max_examples=150, deadline=None)
@given(part=rect_args, obstacle=rect_args, heading=st.floats(-4, 4))
def test_footprint_hits_agree_with_sampling_the_rectangles(part, obstacle, heading):
    part, obstacle = Rect(*part), Rect(*obstacle)
    # on a grid whose bounds lie far away: footprint_hits also counts crossing the bounds as a hit
    wide = GridPlanner((-10.0, 10.0, -10.0, 10.0), resolution=0.5)
    hit = bool(wide.footprint_hits([obstacle], [], [part], np.array([[0.0, 0.0, heading]]))[0])
    c, s = math.cos(heading), math.sin(heading)
    placed = Rect(c * part.x - s * part.y, s * part.x + c * part.y, heading + part.yaw, part.half_x,
                  part.half_y)
    if _sampled_overlap(placed, obstacle, eps=0.0):
        assert hit
    if hit:  # sampling at 5 % of each side finds any overlap deeper than that
        assert _sampled_overlap(placed, obstacle, eps=0.05 * max(part.half_x, part.half_y, obstacle.half_x,
                                                                 obstacle.half_y) + 1e-9)


@settings(max_examples=30, deadline=None)
@given(
    rects=scene_rects, discs=scene_discs, parts=footprints,
    heading=st.floats(-4, 4),
)
def test_footprint_occupancy_is_footprint_hits_on_every_cell(rects, discs, parts, heading):
    rects, discs, parts = [Rect(*r) for r in rects], [Disc(*d) for d in discs], [Rect(*p) for p in parts]
    poses = np.column_stack([PLANNER._cx.ravel(), PLANNER._cy.ravel(), np.full(PLANNER._cx.size, heading)])
    expected = PLANNER.footprint_hits(rects, discs, parts, poses).reshape(PLANNER._cx.shape)
    np.testing.assert_array_equal(PLANNER.footprint_occupancy(rects, discs, parts, heading), expected)


@settings(max_examples=30, deadline=None)
@given(parts=footprints, heading=st.floats(-4, 4), margin=st.floats(0.0, 0.5))
def test_bounds_layers_with_a_margin_are_footprint_hits_on_every_cell(parts, heading, margin):
    parts = [Rect(*p) for p in parts]
    poses = np.column_stack([PLANNER._cx.ravel(), PLANNER._cy.ravel(), np.full(PLANNER._cx.size, heading)])
    expected = PLANNER.footprint_hits([], [], parts, poses, bounds_margin_m=margin).reshape(PLANNER._cx.shape)
    layers = PLANNER.bounds_layers(parts, [heading], margin)
    np.testing.assert_array_equal(layers[0], expected)
    # a margin keeps the footprint out of every cell it kept out of without one, and of more
    assert (layers[0] >= PLANNER.bounds_layers(parts, [heading])[0]).all()


@settings(max_examples=60, deadline=None)
@given(
    rects=scene_rects, discs=scene_discs, parts=footprints,
    headings=st.lists(st.floats(-4, 4), min_size=1, max_size=6),
    bounds=st.booleans(),
)
def test_footprint_layers_are_footprint_occupancy_at_each_heading(rects, discs, parts, headings, bounds):
    # cell for cell the same (the lattice's plans, and so the trials, must not change with it)
    rects, discs, parts = [Rect(*r) for r in rects], [Disc(*d) for d in discs], [Rect(*p) for p in parts]
    layers = PLANNER.footprint_layers(rects, discs, parts, headings, bounds=bounds)
    assert layers.shape == (len(headings), *PLANNER._cx.shape)
    for heading, layer in zip(headings, layers, strict=True):
        np.testing.assert_array_equal(layer, PLANNER.footprint_occupancy(rects, discs, parts, heading,
                                                                         bounds=bounds))


_coord = st.floats(-2.5, 2.5, allow_nan=False)
_half = st.floats(0.02, 0.6, allow_nan=False)
_angle = st.floats(-math.pi, math.pi, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(parts=st.lists(st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), _angle, _half, _half), min_size=1,
                      max_size=3),
       poses=st.lists(st.tuples(_coord, _coord, _angle), min_size=1, max_size=6),
       rects=st.lists(st.tuples(_coord, _coord, _angle, _half, _half), max_size=3),
       discs=st.lists(st.tuples(_coord, _coord, _half), max_size=2))
def test_a_footprint_placed_once_answers_as_footprint_hits_does(parts, poses, rects, discs):
    footprint = [Rect(*p) for p in parts]
    rects_, discs_ = [Rect(*r) for r in rects], [Disc(*d) for d in discs]
    placed = PLANNER.placed_parts(footprint, np.array(poses))
    expected = bool(PLANNER.footprint_hits(rects_, discs_, footprint, np.array(poses), bounds=False).any())
    assert PLANNER.placed_hits(placed, rects_, discs_) is expected
    assert PLANNER.placed_hits(placed, [], []) is False
