"""The (x, y, heading) lattice planner and its follower: a long footprint that no disc corridor lets
through a gap passes it by turning; every pose of a path is free and one move from the last; the
follower drives a unicycle along the path."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.behaviours.params import BehaviourParams
from sitrobot.skills.lattice import HEADINGS, LatticeFollower, LatticePlanner, simplify
from sitrobot.skills.planner import GridPlanner, Rect

GRID = GridPlanner((-3.0, 3.0, -2.0, 2.0), resolution=0.1)
LONG = [Rect(0.0, 0.0, 0.0, 0.8, 0.2)]  # 1.6 m along its heading, 0.4 m across


def wall_with_gap(gap_m: float) -> list[Rect]:
    """A wall along x = 0 from y = -2 to 2 with an opening of `gap_m` [m] about y = 0."""
    half = (4.0 - gap_m) / 4  # two segments, each reaching from a wall of the grid to the opening
    return [Rect(0.0, -2.0 + half, 0.0, 0.1, half), Rect(0.0, 2.0 - half, 0.0, 0.1, half)]


def one_move_apart(a, b) -> bool:
    if math.isclose(a[0], b[0]) and math.isclose(a[1], b[1]):  # a turn in place by one heading
        k, k2 = HEADINGS.index(a[2]), HEADINGS.index(b[2])
        return (k2 - k) % len(HEADINGS) in (1, len(HEADINGS) - 1)
    if a[2] != b[2]:
        return False
    step = np.array(b[:2]) - np.array(a[:2])
    along = step @ np.array([math.cos(a[2]), math.sin(a[2])])
    return math.isclose(abs(along), float(np.hypot(*step)), abs_tol=1e-6)  # straight along the heading


def free_along(rects, parts, path, start, start_escape=0.15) -> bool:
    """Every pose of `path`, and each turn in place at half its angle (what the planner checks: its
    states, and a turn's sweep at the halfway heading), is free; within `start_escape` of the start it
    may touch only what the footprint touches at `start` or on its way to the path's first pose."""
    samples = list(path)
    for a, b in zip(path, path[1:], strict=False):
        if math.isclose(a[0], b[0]) and math.isclose(a[1], b[1]):
            samples.append((a[0], a[1], a[2] + 0.5 * math.remainder(b[2] - a[2], math.tau)))
    samples = np.array(samples)
    far = np.hypot(samples[:, 0] - path[0][0], samples[:, 1] - path[0][1]) > start_escape
    turn = math.remainder(path[0][2] - start[2], math.tau)
    at_start = np.array([(start[0] + f * (path[0][0] - start[0]), start[1] + f * (path[0][1] - start[1]),
                          start[2] + f * turn) for f in np.linspace(0.0, 1.0, 5)])
    untouched = [r for r in rects if not GRID.footprint_hits([r], [], parts, at_start, bounds=False).any()]
    return not (GRID.footprint_hits(rects, [], parts, samples[far]).any()
                or GRID.footprint_hits(untouched, [], parts, samples[~far]).any())


def test_a_lattice_path_keeps_the_clearance_from_the_walls_it_is_given():
    # a bar from the bottom wall to y = 1.3 leaves a 0.7 m passage along the top wall for a 0.5 m base
    bar = Rect(0.0, -0.35, 0.0, 0.1, 1.65)
    base = [Rect(0.0, 0.0, 0.0, 0.25, 0.25)]

    def plan(clearance_m: float):
        planner = LatticePlanner(GRID, wall_clearance_m=clearance_m)
        return planner.plan([bar], [], base, (-2.0, 0.0, 0.0), (2.0, 0.0), (0.0, 0.0), tolerance_m=0.15)

    hugging, kept = plan(0.0), plan(0.1)
    assert hugging is not None and kept is not None
    # without a clearance the path grazes the wall (a carrier straying 5 cm would hit it); with one,
    # no pose comes nearer than it
    assert GRID.footprint_hits([], [], base, np.array(hugging), bounds_margin_m=0.1).any()
    assert not GRID.footprint_hits([], [], base, np.array(kept), bounds_margin_m=0.1).any()
    assert plan(0.2) is None  # 0.5 m of base and 0.2 m from the wall do not fit the 0.7 m passage


def test_a_long_footprint_turns_to_pass_a_gap_no_disc_corridor_passes():
    rects = wall_with_gap(0.9)
    # its bounding disc (0.82 m) finds no way through the 0.9 m gap
    occupied = GRID.occupancy(rects, [], math.hypot(0.8, 0.2))
    assert GRID.plan((-2.0, 0.0), (2.0, 0.0), occupied, start_clearance_m=0.0) is None
    path = LatticePlanner(GRID).plan(rects, [], LONG, (-2.0, 0.0, math.pi / 2), (2.0, 0.0), (0.0, 0.0),
                                     tolerance_m=0.15)
    assert path is not None
    assert all(one_move_apart(a, b) for a, b in zip(path, path[1:], strict=False))
    assert free_along(rects, LONG, path, (-2.0, 0.0, math.pi / 2))
    assert math.hypot(path[-1][0] - 2.0, path[-1][1]) <= 0.15
    crossing = [p for p in path if abs(p[0]) < 0.15]
    assert crossing and all(abs(math.sin(p[2])) < 0.5 for p in crossing)  # end first through the gap


def test_near_its_start_a_footprint_may_touch_only_what_it_touches_there():
    # a robot carrying a prop ahead, its back against a wall: it may leave the wall, but a turn in place
    # (the shortest way to a goal on its left) would swing the prop through the box beside it
    parts = [Rect(0.0, 0.0, 0.0, 0.25, 0.25), Rect(0.7, 0.0, 0.0, 0.2, 0.3)]
    wall, box = Rect(-0.3, 0.0, 0.0, 0.1, 1.0), Rect(0.0, 0.8, 0.0, 0.2, 0.2)
    start = (0.0, 0.0, 0.0)
    assert GRID.footprint_hits([wall], [], parts, np.array([start]))[0]
    path = LatticePlanner(GRID).plan([wall, box], [], parts, start, (0.0, 1.7), (0.7, 0.0), tolerance_m=0.15)
    assert path is not None
    assert free_along([wall, box], parts, path, start)


def test_no_path_where_the_gap_is_narrower_than_the_footprint():
    path = LatticePlanner(GRID).plan(wall_with_gap(0.3), [], LONG, (-2.0, 0.0, 0.0), (2.0, 0.0), (0.0, 0.0),
                                     tolerance_m=0.15)
    assert path is None


@settings(max_examples=25, deadline=None)
@given(props=st.lists(st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5), st.floats(-3, 3),
                                st.floats(0.1, 0.4), st.floats(0.1, 0.4)), max_size=4),
       heading=st.floats(-3.2, 3.2), carried=st.floats(-0.5, 0.5))
def test_paths_are_single_free_moves_that_bring_the_carried_point_to_the_goal(props, heading, carried):
    rects = [Rect(*p) for p in props]
    parts = [Rect(0.0, 0.0, 0.0, 0.3, 0.5), Rect(carried, 0.0, 0.0, 0.1, 0.1)]
    start, goal = (-2.3, -1.3, heading), (2.2, 1.2)
    path = LatticePlanner(GRID).plan(rects, [], parts, start, goal, (carried, 0.0), tolerance_m=0.2)
    if path is None:
        return
    assert all(one_move_apart(a, b) for a, b in zip(path, path[1:], strict=False))
    assert free_along(rects, parts, path, start)
    x, y, h = path[-1]
    assert math.hypot(x + carried * math.cos(h) - goal[0], y + carried * math.sin(h) - goal[1]) <= 0.2


@settings(max_examples=15, deadline=None)
@given(heading=st.floats(-3.2, 3.2),
       allowed=st.sets(st.integers(0, len(HEADINGS) - 1), min_size=1, max_size=3))
def test_a_path_ends_at_a_heading_it_is_allowed_to_end_at(heading, allowed):
    start, goal = (-2.0, -1.0, heading), (1.5, 0.8)
    path = LatticePlanner(GRID).plan([], [], LONG, start, goal, (0.0, 0.0), tolerance_m=0.15,
                                     goal_headings=sorted(allowed))
    assert path is not None  # an empty floor: some way ends at every heading
    assert all(one_move_apart(a, b) for a, b in zip(path, path[1:], strict=False))
    x, y, h = path[-1]
    assert HEADINGS.index(h) in allowed
    assert math.hypot(x - goal[0], y - goal[1]) <= 0.15


def test_the_follower_drives_a_unicycle_along_the_path_to_its_end():
    rects = wall_with_gap(0.9)
    start = (-2.0, 0.3, math.pi / 2)
    path = LatticePlanner(GRID).plan(rects, [], LONG, start, (2.0, 0.0), (0.0, 0.0), tolerance_m=0.15)
    assert path is not None
    follower = LatticeFollower(path, speed_m_s=0.4, max_turn_rad_s=0.5)
    x, y, h = start
    dt, worst = 0.02, 0.0
    for _ in range(5000):
        v, omega = follower.step((x, y, h))
        worst = max(worst, follower.off_path_m((x, y, h)))
        if follower.done:
            break
        x, y, h = x + v * math.cos(h) * dt, y + v * math.sin(h) * dt, h + omega * dt
    assert follower.done
    assert math.hypot(x - path[-1][0], y - path[-1][1]) < 0.1
    assert worst < 0.12  # the footprint stays within the grown obstacles' margin of its path
    assert len(simplify(path)) < len(path)


def test_a_long_turn_in_place_is_followed_the_way_the_path_turns():
    # 270 deg clockwise in place (the way round that keeps a prop clear of what lies the other way),
    # then a step: turning the shorter way from the first heading to the last would go anticlockwise
    k0 = HEADINGS.index(0.0)
    turn = [(0.0, 0.0, HEADINGS[(k0 - n) % len(HEADINGS)]) for n in range(13)]  # 12 lattice headings: 270 deg
    end = turn[-1]
    path = [*turn, (end[0] + 0.1 * math.cos(end[2]), end[1] + 0.1 * math.sin(end[2]), end[2])]
    corners = simplify(path)
    pieces = [math.remainder(b[2] - a[2], math.tau) for a, b in zip(corners, corners[1:-1], strict=False)]
    assert all(-math.pi / 2 - 1e-9 <= p < 0 for p in pieces)  # each piece the short way, clockwise
    assert math.isclose(sum(pieces), -1.5 * math.pi, abs_tol=1e-9)
    follower = LatticeFollower(path, speed_m_s=0.3, max_turn_rad_s=1.0)
    left = follower.turn_left_rad((0.0, 0.0, 0.0))  # what the traffic rule checks the prop's swing over
    assert left is not None and math.isclose(left, abs(pieces[0]))
    h, turned = 0.0, 0.0
    for _ in range(2000):
        v, omega = follower.step((0.0, 0.0, h))
        if v != 0.0 or follower.index >= len(follower.corners) - 2:
            break
        assert omega <= 0.0  # never anticlockwise
        h, turned = h + omega * 0.02, turned + omega * 0.02
    assert turned < -1.4 * math.pi


@pytest.mark.parametrize("blend_rad", [0.0, 0.5])
def test_time_left_is_about_what_following_the_path_takes_and_shrinks_along_it(blend_rad):
    # the transport's deadline rests on it (`CarryBehaviour._allow_for_path`): following a path takes
    # about what `time_left_s` says (less where small turns are driven through, more for the ramps and
    # slow-downs), within the deadline's slack
    rects = wall_with_gap(0.9)
    start = (-2.0, 0.3, math.pi / 2)
    path = LatticePlanner(GRID).plan(rects, [], LONG, start, (2.0, 0.0), (0.0, 0.0), tolerance_m=0.15)
    assert path is not None
    follower = LatticeFollower(path, speed_m_s=0.4, max_turn_rad_s=0.5, blend_rad=blend_rad)
    corners = follower.corners
    straight = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(corners, corners[1:], strict=False))
    turns = sum(abs(math.remainder(b[2] - a[2], math.tau)) for a, b in zip(corners, corners[1:], strict=False)
                if math.isclose(a[0], b[0]) and math.isclose(a[1], b[1]))
    estimate = follower.time_left_s(start)
    assert math.isclose(estimate, straight / 0.4 + turns / 0.5, rel_tol=1e-9)
    x, y, h = start
    dt, t, previous = 0.02, 0.0, estimate
    while not follower.done and t < 200.0:
        v, omega = follower.step((x, y, h))
        x, y, h = x + v * math.cos(h) * dt, y + v * math.sin(h) * dt, h + omega * dt
        t += dt
        left = follower.time_left_s((x, y, h))
        assert left <= previous + 1e-6  # following the path only ever shortens what is left of it
        previous = left
    assert follower.done and follower.time_left_s((x, y, h)) == 0.0
    params = BehaviourParams()
    assert 0.8 * estimate <= t <= params.transport_path_slack * estimate + params.transport_path_margin_s
