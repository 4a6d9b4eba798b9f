"""The grid planner's compiled A* and shortcut (sitrobot.skills.grid_search) give exactly the cells of the
Python reference: on random occupancy grids (sparse to nearly blocked, starts and goals anywhere, with
and without a path), on whole plans through props and robots, and the heuristic's square roots are
the ones `math.hypot` gives over the whole range the planner compiles."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.skills import grid_search
from sitrobot.skills.planner import HEURISTIC_WEIGHT, MAX_COMPILED_CELLS, Disc, GridPlanner, Rect

REFERENCE = GridPlanner((0.0, 3.0, 0.0, 2.4), resolution=0.1, search="reference")  # 30 x 24 cells
COMPILED = GridPlanner((0.0, 3.0, 0.0, 2.4), resolution=0.1)
cells = st.tuples(st.integers(0, REFERENCE.nx - 1), st.integers(0, REFERENCE.ny - 1))


def test_the_heuristic_square_root_is_math_hypot_on_every_offset_the_compiled_search_meets():
    offsets = np.arange(MAX_COMPILED_CELLS + 1)
    squares = (offsets[:, None] ** 2 + offsets[None, :] ** 2).ravel().tolist()
    pairs = [(i, j) for i in range(MAX_COMPILED_CELLS + 1) for j in range(MAX_COMPILED_CELLS + 1)]
    assert all(math.sqrt(float(q)) == math.hypot(i, j) for q, (i, j) in zip(squares, pairs, strict=True))


@settings(max_examples=150, deadline=None)
@given(start=cells, goal=cells, density=st.floats(0.0, 0.5), seed=st.integers(0, 2**31))
def test_compiled_astar_and_shortcut_give_the_reference_cells(start, goal, density, seed):
    occupied = np.random.default_rng(seed).random((REFERENCE.nx, REFERENCE.ny)) < density
    occupied[start] = occupied[goal] = False
    expected = REFERENCE._astar(start, goal, occupied)
    found = grid_search.astar(occupied, REFERENCE.nx, REFERENCE.ny, start, goal, HEURISTIC_WEIGHT)
    assert found == expected
    if expected is not None:
        assert grid_search.shortcut(found, occupied) == REFERENCE._shortcut(expected, occupied)


rects = st.lists(st.builds(Rect, st.floats(0.2, 2.8), st.floats(0.2, 2.2), st.floats(-3.2, 3.2),
                           st.floats(0.05, 0.4), st.floats(0.05, 0.4)), max_size=8)
discs = st.lists(st.builds(Disc, st.floats(0.2, 2.8), st.floats(0.2, 2.2), st.floats(0.1, 0.5)), max_size=2)
point = st.tuples(st.floats(0.05, 2.95), st.floats(0.05, 2.35))


@settings(max_examples=100, deadline=None)
@given(rects=rects, discs=discs, start=point, goal=point, inflate=st.floats(0.0, 0.35))
def test_compiled_plans_are_the_reference_plans(rects, discs, start, goal, inflate):
    occupied = REFERENCE.occupancy(rects, discs, inflate)
    assert COMPILED.plan(start, goal, occupied, inflate) == REFERENCE.plan(start, goal, occupied, inflate)


def test_a_grid_larger_than_the_compiled_range_plans_with_the_reference():
    wide = GridPlanner((0.0, 41.0, 0.0, 0.3), resolution=0.1)
    assert wide.nx > MAX_COMPILED_CELLS
    path = wide.plan((0.15, 0.15), (40.5, 0.15), np.zeros((wide.nx, wide.ny), dtype=bool))
    assert path == [(40.5, 0.15)]


def test_an_unknown_search_is_refused():
    with pytest.raises(ValueError, match="grid search must be one of"):
        GridPlanner((0.0, 1.0, 0.0, 1.0), search="fast")
