"""The lattice planner's compiled search returns exactly the paths of its pure-Python reference: on
random scenes (props, robots' discs, footprints, starts pressed against a prop, goal headings, move
costs and an expansion budget that runs out) and on the queries recorded from Figure 8 trials
(tests/data/lattice_queries.json: seed 2008, the dependent max_own trial 14 and the first trial of each
condition); and the planner's clock counts its plans."""

import json
import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.errors import SitrobotError
from sitrobot.skills import lattice
from sitrobot.skills.lattice import HEADINGS, LatticeCosts, LatticePlanner
from sitrobot.skills.lattice_queries import recording, replay
from sitrobot.skills.planner import Disc, GridPlanner, Rect

QUERIES = Path(__file__).parents[1] / "data" / "lattice_queries.json"
GRID_BOUNDS = (-2.5, 2.5, -2.0, 2.0)

coordinate = st.floats(-2.4, 2.4)
rects = st.lists(st.builds(Rect, coordinate, coordinate, st.floats(-3.2, 3.2), st.floats(0.05, 0.35),
                           st.floats(0.05, 0.35)), max_size=4)
discs = st.lists(st.builds(Disc, coordinate, coordinate, st.floats(0.1, 0.5)), max_size=2)
parts = st.lists(st.builds(Rect, st.floats(-0.5, 0.5), st.floats(-0.3, 0.3), st.floats(-1.0, 1.0),
                           st.floats(0.05, 0.3), st.floats(0.05, 0.25)), min_size=1, max_size=3)
pose = st.tuples(coordinate, coordinate, st.floats(-3.2, 3.2))


def both(queries):
    """The paths of the reference and the compiled search for `queries` (in order, as recorded)."""
    return replay(queries, "reference")[0], replay(queries, "compiled")[0]


def query(planner, rects, discs, parts, start, goal, carried, tolerance_m, escape_m, near, headings):
    return {"planner": planner, "bounds": list(GRID_BOUNDS), "resolution": 0.1,
            "costs": {"turn": 3.0, "reverse": 3.0, "weight": 1.5, "max_expansions": 40000},
            "rects": [list(vars(r).values()) for r in rects],
            "discs": [list(vars(d).values()) for d in discs],
            "parts": [list(vars(p).values()) for p in parts], "start": list(start), "goal": list(goal),
            "carried": list(carried), "tolerance_m": tolerance_m, "escape_m": escape_m,
            "near_start_rects": None if near is None else [list(vars(r).values()) for r in near],
            "goal_headings": headings}


@settings(max_examples=60, deadline=None)
@given(rects=rects, discs=discs, parts=parts, start=pose, goal=st.tuples(coordinate, coordinate),
       carried=st.tuples(st.floats(-0.8, 0.8), st.floats(-0.3, 0.3)), tolerance_m=st.floats(0.05, 0.4),
       escape_m=st.floats(0.0, 0.6), grown=st.booleans(),
       headings=st.none() | st.sets(st.integers(0, len(HEADINGS) - 1), min_size=1, max_size=4),
       turn=st.sampled_from([1.0, 3.0, 5.0]), reverse=st.sampled_from([1.0, 3.0]),
       budget=st.sampled_from([50, 2000, 40000]), moved=st.floats(-0.05, 0.05))
def test_the_compiled_search_finds_the_reference_path_on_random_scenes(
        rects, discs, parts, start, goal, carried, tolerance_m, escape_m, grown, headings, turn, reverse,
        budget, moved):
    # props grown by a margin, the bare ones near the start (as the behaviours plan); then a second plan
    # on the same planner from a little further on, a prop moved (its kept occupancy reused, or not)
    near = rects if grown else None
    plan_rects = [Rect(r.x, r.y, r.yaw, r.half_x + 0.1, r.half_y + 0.1) for r in rects] if grown else rects
    first = query(0, plan_rects, discs, parts, start, goal, carried, tolerance_m, escape_m, near,
                  None if headings is None else sorted(headings))
    later = [Rect(r.x + moved, r.y, r.yaw, r.half_x, r.half_y) for r in plan_rects]
    second = {**first, "rects": [list(vars(r).values()) for r in later],
              "start": [start[0] + 0.3, start[1] - 0.2, start[2] + 0.5]}
    queries = [first, second]
    for q in queries:
        q["costs"] = {**q["costs"], "turn": turn, "reverse": reverse, "max_expansions": budget}
    reference, compiled = both(queries)
    assert compiled == reference


def test_the_compiled_search_finds_the_reference_paths_of_figure8_trials():
    queries = json.loads(QUERIES.read_text())
    reference, compiled = both(queries)
    assert compiled == reference
    assert sum(p is not None for p in reference) >= 10  # most of the recorded plans find a path
    assert any(q["discs"] for q in queries)  # among them lone carriers' plans around the other robot


def test_a_search_runs_out_of_expansions_as_the_reference_does():
    # a footprint that fits no gap of a closed wall: both searches give up within the budget
    wall = [Rect(0.0, 0.0, 0.0, 0.1, 2.0)]
    grid = GridPlanner(GRID_BOUNDS, 0.1)
    for search in ("reference", "compiled"):
        planner = LatticePlanner(grid, LatticeCosts(max_expansions=500), search=search)
        path = planner.plan(wall, [], [Rect(0.0, 0.0, 0.0, 0.3, 0.2)], (-1.5, 0.0, 0.0), (1.5, 0.0),
                            (0.0, 0.0), tolerance_m=0.1)
        assert path is None


def test_an_unknown_search_is_refused():
    with pytest.raises(SitrobotError, match="lattice search must be one of"):
        LatticePlanner(GridPlanner(GRID_BOUNDS, 0.1), search="fast")


def test_the_clock_counts_every_plan_and_a_recording_gathers_them():
    planner = LatticePlanner(GridPlanner(GRID_BOUNDS, 0.1))
    plans, cpu = lattice.CLOCK.plans, lattice.CLOCK.cpu_s
    with recording() as queries:
        for goal in ((1.5, 1.0), (-1.5, -1.0)):
            path = planner.plan([], [], [Rect(0.0, 0.0, 0.0, 0.3, 0.2)], (0.0, 0.0, 0.0), goal, (0.0, 0.0),
                                tolerance_m=0.15)
            assert path is not None and math.hypot(path[-1][0] - goal[0], path[-1][1] - goal[1]) <= 0.15
    assert lattice.CLOCK.plans == plans + 2 and lattice.CLOCK.cpu_s > cpu
    assert [q["planner"] for q in queries] == [0, 0]
    assert [q["goal"] for q in queries] == [[1.5, 1.0], [-1.5, -1.0]]
    assert json.loads(json.dumps(queries)) == queries  # JSON-ready
    assert replay(queries, "compiled")[0] == replay(queries, "reference")[0]
