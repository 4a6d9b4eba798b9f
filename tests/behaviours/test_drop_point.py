"""Where a carried prop is put down in its zone: clear of what lies there already, inside the zone.

A heavy victim (1.8 m across its bounding disc) is wider, with the zone margin, than the 2.2 m triage
area. Its drop point used to collapse to the area's centre whatever lay there, so in a trial of several
rounds every heavy victim after the first had its drop point on top of the one delivered before, and no
pair could find a way out with it (partners experiment, seed 31, trial 29: one victim rescued in six
rounds). By its rectangle, lying along the area, triage holds four, the deepest places first; by its
disc alone (no extents given), two on the area's centre line."""

import math

import numpy as np
import pytest
from behaviours.test_behaviours import run

from sitrobot.behaviours import BehaviourContext, BehaviourParams, JointCarry
from sitrobot.world.arena import ZONES
from sitrobot.world.scene import build_scene

TRIAGE = ZONES["triage"]


@pytest.fixture(scope="module")
def scene_and_physics():
    scene = build_scene(["victim_heavy"] * 3, robots=("robot",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(0))
    return scene, physics


def lay(physics, prop, x, y, yaw=0.5 * math.pi):
    prop.set_pose(physics, position=(x, y, 0.0), quaternion=(math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)))


def rectangle_gap(a: np.ndarray, b: np.ndarray, half: tuple[float, float]) -> float:
    """[m] between two axis-aligned rectangles of half extents `half` (x, y) centred at `a` and `b`."""
    dx, dy = (abs(a[k] - b[k]) - 2 * half[k] for k in (0, 1))
    return max(dx, dy) if min(dx, dy) < 0 else math.hypot(dx, dy)


def test_triage_holds_four_heavy_victims_each_put_down_clear_of_those_before():
    scene = build_scene(["victim_heavy"] * 4, robots=("robot",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(1))
    for k, prop in enumerate(scene.props):  # in the disaster area, to be carried one after another
        lay(physics, prop, -2.5 + 1.5 * k, 3.0)
    physics.forward()
    context = BehaviourContext(scene, physics, BehaviourParams())
    params = context.params
    victim = context.props[0]
    extents = (victim.half_x, victim.half_y)
    footprint = math.hypot(*extents)
    inside = 0.5 * footprint + params.arrive_margin_m  # a prop's centre this far inside is delivered
    delivered: list[np.ndarray] = []
    for prop in scene.props:
        point = context.drop_point(TRIAGE, np.array([-1.0, 3.0]), footprint, extents)
        assert TRIAGE.contains(point, inside)
        for other in delivered:  # lying along y: x extent the victim's half width, y its half length
            assert rectangle_gap(point, other, (extents[1], extents[0])) >= params.slot_spacing_m - 1e-9
        if not delivered:
            assert point[0] == pytest.approx(TRIAGE.x_max - extents[1] - params.zone_margin_m)  # deepest
        lay(physics, prop, *point)  # put down there, lying along the area
        physics.forward()
        delivered.append(point)
    assert len({tuple(np.round(p, 2)) for p in delivered}) == 4
    # the deeper places first: the two far from the side the victims come from, then the two in front
    xs = [float(p[0]) for p in delivered]
    assert xs[0] == xs[1] > xs[2] == xs[3]


def test_by_its_disc_alone_a_heavy_victim_goes_on_the_centre_line_clear_of_those_before(
        scene_and_physics):
    scene, physics = scene_and_physics
    first, second, third = scene.props
    for k, prop in enumerate(scene.props):  # in the disaster area, to be carried one after another
        lay(physics, prop, -1.0, 3.0 - 1.5 * k)
    physics.forward()
    context = BehaviourContext(scene, physics, BehaviourParams())
    params = context.params
    props = {p.name: p for p in context.props}
    footprint = math.hypot(props[first.mjcf_model.model].half_x, props[first.mjcf_model.model].half_y)
    assert footprint + params.zone_margin_m > 0.5 * (TRIAGE.x_max - TRIAGE.x_min)  # too wide for x
    inside = 0.5 * footprint + params.arrive_margin_m  # a prop's centre this far inside is delivered
    delivered: list[np.ndarray] = []
    for prop in (first, second):
        point = context.drop_point(TRIAGE, props[prop.mjcf_model.model].position()[:2], footprint)
        assert point[0] == pytest.approx(0.5 * (TRIAGE.x_min + TRIAGE.x_max))  # the centre line
        assert TRIAGE.contains(point, inside)
        for other in delivered:
            assert float(np.hypot(*(point - other))) - 2 * footprint > params.drop_spacing_m
        lay(physics, prop, *point)  # put down there
        physics.forward()
        delivered.append(point)
    # no room is left clear for a third: its point is the one farthest from the two
    point = context.drop_point(TRIAGE, props[third.mjcf_model.model].position()[:2], footprint)
    assert TRIAGE.contains(point, inside)
    nearest = min(float(np.hypot(*(point - other))) for other in delivered)
    assert nearest == pytest.approx(0.5 * float(np.hypot(*(delivered[0] - delivered[1]))), abs=0.11)


def test_in_an_empty_zone_the_drop_point_is_the_nearest_inside_the_margin(scene_and_physics):
    scene, physics = scene_and_physics
    for k, prop in enumerate(scene.props):
        lay(physics, prop, -2.0 + 1.0 * k, 0.0)
    physics.forward()
    context = BehaviourContext(scene, physics, BehaviourParams())
    light = 0.3  # [m] a light prop's footprint: the zone is wide enough on both axes
    start = np.array([0.0, 3.5])
    point = context.drop_point(TRIAGE, start, light)
    margin = light + context.params.zone_margin_m
    assert TRIAGE.contains(point, margin - 1e-9)
    assert point[0] == pytest.approx(TRIAGE.x_min + margin)  # the side facing the start ...
    assert point[1] == pytest.approx(TRIAGE.y_max - margin, abs=0.2)  # ... at the start's end of it


def test_a_pair_puts_a_heavy_victim_down_beside_one_there_lying_along_triage():
    scene = build_scene(["victim_heavy", "victim_heavy"])
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(5))
    there, carried = scene.props
    lay(physics, carried, 0.0, 1.5, yaw=0.3)  # in the disaster area
    physics.forward()
    context = BehaviourContext(scene, physics, BehaviourParams())
    params = context.params
    names = {p.name: p for p in context.props}
    victim = names[carried.mjcf_model.model]
    extents = (victim.half_x, victim.half_y)
    # the first victim lies in the deepest place (as a pair put it down before)
    first = context.drop_point(TRIAGE, victim.position()[:2], math.hypot(*extents), extents)
    lay(physics, there, *first)
    physics.forward()
    carry = JointCarry(context, ("robot", "operator"), "rescue", target=victim.name)
    run(physics, [carry], limit_s=150.0)
    assert carry.success, carry.summary()["transitions"]
    placed = victim.position()[:2]
    assert TRIAGE.contains(placed, 0.5 * math.hypot(*extents))
    assert abs(math.remainder(victim.yaw() - 0.5 * math.pi, math.pi)) < params.slot_yaw_tolerance_rad + 0.05
    # beside it, both lying along y, clear of each other, and the first one not pushed
    assert rectangle_gap(placed, first, (extents[1], extents[0])) > 0.1
    assert float(np.hypot(*(names[there.mjcf_model.model].position()[:2] - first))) < 0.05


def test_where_no_path_lays_the_victim_along_its_slot_the_pair_may_put_it_down_askew(monkeypatch):
    scene = build_scene(["victim_heavy"])
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(5))
    lay(physics, scene.props[0], 0.0, 1.5, yaw=0.3)
    physics.forward()
    context = BehaviourContext(scene, physics, BehaviourParams())
    carry = JointCarry(context, ("robot", "operator"), "rescue")
    victim = context.props[0]
    assert carry._park_problem(victim, 1.0) == ""
    monkeypatch.setattr(JointCarry, "_slot_headings", lambda self, prop, carried: [])  # no heading may end
    assert carry._park_problem(victim, 1.0) == ""  # the way out at any heading still counts
