"""The lattice's occupancy filled tile by tile (`sitrobot.skills.lattice_layers`) holds, cell for cell,
what the dense layers of the reference search hold (the bounds kept clear of, the props, the other
robots' discs); a tile is filled only when a cell of it is read, so a short plan fills few; a
replan among the same props reuses the tiles filled; and a prop kept from an earlier plan keeps the
footprint its occupancy was computed for, as the reference's kept blocks do."""


import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.skills.lattice import HEADINGS, KEEP_M, K, LatticePlanner, _turn
from sitrobot.skills.lattice_layers import TILE, LazyLayers, PlacedFootprint
from sitrobot.skills.planner import Disc, GridPlanner, Rect

GRID = GridPlanner((-2.0, 2.0, -1.5, 1.5), resolution=0.1)
ANGLES = list(HEADINGS) + [HEADINGS[k] + 0.5 * _turn(k) for k in range(K)]

# on the grid's half cells or anywhere: a prop's edge on a cell centre is where rounding decides
spot = st.one_of(st.integers(-40, 40).map(lambda k: k * 0.05), st.floats(-2.2, 2.2))
size = st.one_of(st.integers(1, 8).map(lambda k: k * 0.05), st.floats(0.02, 0.5))
yaw = st.one_of(st.sampled_from([0.0, 0.5 * np.pi, *HEADINGS[:4]]), st.floats(-3.2, 3.2))
rects = st.lists(st.builds(Rect, spot, spot, yaw, size, size), max_size=4)
discs = st.lists(st.builds(Disc, spot, spot, size), max_size=2)
parts = st.lists(st.builds(Rect, st.floats(-0.6, 0.6), st.floats(-0.3, 0.3), yaw, size, size),
                 min_size=1, max_size=3)


def dense_layers(rects, discs, parts, margin_m):
    """The reference's layers: the bounds, then every obstacle's blocks (numpy's tests)."""
    layers = GRID.bounds_layers(parts, ANGLES, margin_m)
    layers |= GRID.footprint_layers(rects, discs, parts, ANGLES, bounds=False, compiled=False)
    return layers.reshape(len(ANGLES), -1)


def lazy_layers(rects, discs, parts, margin_m):
    footprint = PlacedFootprint.of(GRID, parts, ANGLES)
    return LazyLayers(GRID, len(ANGLES), GRID.bounds_lines(parts, ANGLES, margin_m),
                      [(r, footprint) for r in rects], [(d, footprint) for d in discs])


@settings(max_examples=60, deadline=None)
@given(rects=rects, discs=discs, parts=parts, margin=st.sampled_from([0.0, 0.1, 0.35]))
def test_every_tile_filled_is_the_dense_layers_cell_for_cell(rects, discs, parts, margin):
    assert np.array_equal(lazy_layers(rects, discs, parts, margin).dense(),
                          dense_layers(rects, discs, parts, margin))


@settings(max_examples=30, deadline=None)
@given(rects=rects, discs=discs, parts=parts, i=st.integers(0, GRID.nx - 1), j=st.integers(0, GRID.ny - 1))
def test_reading_a_cell_fills_its_tile_and_no_other(rects, discs, parts, i, j):
    layers = lazy_layers(rects, discs, parts, 0.0)
    layers.fill([i * GRID.ny + j])
    assert layers.done.sum() == 1
    tile = np.zeros((GRID.nx, GRID.ny), dtype=bool)
    tile[i // TILE * TILE:(i // TILE + 1) * TILE, j // TILE * TILE:(j // TILE + 1) * TILE] = True
    expected = np.where(tile.ravel(), dense_layers(rects, discs, parts, 0.0), False)
    assert np.array_equal(layers.occupied, expected)


BASE = [Rect(0.0, 0.0, 0.0, 0.3, 0.25)]
PROPS = [Rect(0.8, 0.9, 0.3, 0.3, 0.2), Rect(-1.2, -0.6, 1.0, 0.4, 0.15)]


def test_a_short_plan_fills_few_tiles_and_a_replan_among_the_same_props_reuses_them():
    planner = LatticePlanner(GRID)
    path = planner.plan(PROPS, [], BASE, (-1.0, 0.5, 0.0), (-0.3, 0.5), (0.0, 0.0), 0.1)
    assert path is not None
    assert planner._kept_layers is not None
    layers = planner._kept_layers[3]
    assert 0 < layers.done.mean() < 0.25  # the dense layers would be every tile
    again = planner.plan(PROPS, [], BASE, (-0.95, 0.5, 0.0), (-0.3, 0.5), (0.0, 0.0), 0.1)
    assert planner._kept_layers[3] is layers and again is not None
    moved = [Rect(p.x + 3 * KEEP_M, p.y, p.yaw, p.half_x, p.half_y) for p in PROPS]
    planner.plan(moved, [], BASE, (-0.95, 0.5, 0.0), (-0.3, 0.5), (0.0, 0.0), 0.1)
    assert planner._kept_layers[3] is not layers


def test_a_prop_kept_from_an_earlier_plan_keeps_its_footprint_in_both_searches():
    # the second plan: the footprint nudged within KEEP_M (the kept prop and the bounds keep the first
    # one's), one prop moved beyond it (computed afresh with the nudged footprint), a disc (the
    # nudged one's): the compiled search's layers are the reference's, and not those of the nudged
    # footprint alone
    carried = Rect(0.55, 0.0, 0.0, 0.2, 0.15)
    nudged = Rect(0.55 + 0.9 * KEEP_M, 0.5 * KEEP_M, 0.9 * KEEP_M, 0.2, 0.15)
    first_parts, second_parts = [*BASE, carried], [*BASE, nudged]
    second_rects = [PROPS[0], Rect(-1.1, -0.6, 1.0, 0.4, 0.15)]
    discs = [Disc(1.5, -1.0, 0.3)]
    layers = {}
    for search in ("reference", "compiled"):
        planner = LatticePlanner(GRID, search=search, wall_clearance_m=0.1)
        planner.plan(PROPS, discs, first_parts, (-1.0, 0.4, 0.2), (1.2, -0.2), (0.55, 0.0), 0.15)
        planner.plan(second_rects, discs, second_parts, (-0.7, 0.3, 0.6), (1.2, -0.2), (0.55, 0.0), 0.15)
        if search == "compiled":
            assert planner._kept_layers is not None
            layers[search] = planner._kept_layers[3].dense()
        else:  # the same call again: the kept blocks it planned with
            robots = GRID.footprint_layers([], discs, second_parts, ANGLES, bounds=False, compiled=False)
            props = planner._props_layers(second_rects, second_parts, ANGLES)
            layers[search] = props | robots.reshape(len(ANGLES), -1)
    assert np.array_equal(layers["compiled"], layers["reference"])
    assert not np.array_equal(layers["compiled"], dense_layers(second_rects, discs, second_parts, 0.1))
