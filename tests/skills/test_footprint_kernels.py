"""The footprint's compiled overlap tests (`sitrobot.skills.footprint_kernels`) decide every cell and
pose as the numpy tests do: `GridPlanner.obstacle_blocks` and `footprint_hits` with and without
`compiled`, on random footprints, props, discs and poses, cells on a boundary included (props
placed and sized on the grid's half cells, where a rounding difference would show)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.skills.lattice import HEADINGS, K, _turn
from sitrobot.skills.planner import Disc, GridPlanner, Rect

GRID = GridPlanner((-2.0, 2.0, -1.5, 1.5), resolution=0.1)
ANGLES = list(HEADINGS) + [HEADINGS[k] + 0.5 * _turn(k) for k in range(K)]

# on the grid's half cells or anywhere: a prop's edge on a cell centre is where rounding decides
spot = st.one_of(st.integers(-40, 40).map(lambda k: k * 0.05), st.floats(-2.2, 2.2))
size = st.one_of(st.integers(1, 8).map(lambda k: k * 0.05), st.floats(0.02, 0.5))
yaw = st.one_of(st.sampled_from([0.0, 0.5 * np.pi, *HEADINGS[:4]]), st.floats(-3.2, 3.2))
rects = st.lists(st.builds(Rect, spot, spot, yaw, size, size), min_size=1, max_size=3)
discs = st.lists(st.builds(Disc, spot, spot, size), max_size=2)
parts = st.lists(st.builds(Rect, st.floats(-0.6, 0.6), st.floats(-0.3, 0.3), yaw, size, size),
                 min_size=1, max_size=3)


@settings(max_examples=60, deadline=None)
@given(rects=rects, discs=discs, parts=parts)
def test_compiled_obstacle_blocks_are_numpys_cell_for_cell(rects, discs, parts):
    for obstacle in [*rects, *discs]:
        compiled = GRID.obstacle_blocks(obstacle, parts, ANGLES)
        reference = GRID.obstacle_blocks(obstacle, parts, ANGLES, compiled=False)
        assert [w for w, _ in compiled] == [w for w, _ in reference]
        for (_, a), (_, b) in zip(compiled, reference, strict=True):
            assert np.array_equal(a, b)
    assert np.array_equal(GRID.footprint_layers(rects, discs, parts, ANGLES),
                          GRID.footprint_layers(rects, discs, parts, ANGLES, compiled=False))


@settings(max_examples=60, deadline=None)
@given(rects=rects, discs=discs, parts=parts, seed=st.integers(0, 2**32 - 1), bounds=st.booleans(),
       margin=st.sampled_from([0.0, 0.1, 0.35]))
def test_compiled_footprint_hits_are_numpys_pose_for_pose(rects, discs, parts, seed, bounds, margin):
    rng = np.random.default_rng(seed)
    poses = np.column_stack([rng.uniform(-2.2, 2.2, 3000), rng.uniform(-1.7, 1.7, 3000),
                             rng.choice(np.array(ANGLES), 3000)])
    poses[:1000, :2] = np.round(poses[:1000, :2] / 0.05) * 0.05  # on the half cells
    compiled = GRID.footprint_hits(rects, discs, parts, poses, bounds=bounds, bounds_margin_m=margin)
    reference = GRID.footprint_hits(rects, discs, parts, poses, bounds=bounds, compiled=False,
                                    bounds_margin_m=margin)
    assert np.array_equal(compiled, reference)
    if bounds:  # poses beyond the bounds are blocked, and the props leave room: the test decides
        assert 0 < compiled.sum() < len(poses)
