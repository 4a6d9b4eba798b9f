"""The grid planner: occupancy of grown obstacles, paths around them, no path when walled in."""

import math

import numpy as np

from sitrobot.sim.behaviours.planner import Disc, GridPlanner, Rect

PLANNER = GridPlanner((-3.0, 3.0, -2.0, 2.0), resolution=0.1)


def test_occupancy_grows_rectangles_by_the_radius_and_marks_walls():
    occupied = PLANNER.occupancy([Rect(0.0, 0.0, 0.0, 0.5, 0.2)], [], inflate=0.3)
    assert occupied[PLANNER.cell((0.75, 0.0))]  # 0.25 from the long end: within 0.3
    assert not occupied[PLANNER.cell((0.85, 0.0))]  # 0.35 away
    assert occupied[PLANNER.cell((0.0, 0.45))] and not occupied[PLANNER.cell((0.0, 0.55))]
    assert occupied[PLANNER.cell((-2.95, 0.0))]  # the wall band
    turned = PLANNER.occupancy([Rect(0.0, 0.0, math.pi / 2, 0.5, 0.2)], [], inflate=0.3)
    assert turned[PLANNER.cell((0.0, 0.75))] and not turned[PLANNER.cell((0.75, 0.0))]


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
