"""Where a carried prop is put down in its zone: clear of what lies there already, inside the zone.

A heavy victim (1.8 m across its bounding disc) is wider, with the zone margin, than the 2.2 m triage
area: the drop points lie on the area's centre line there. They used to collapse to the area's centre
whatever lay there, so in a trial of several rounds every heavy victim after the first had its drop
point on top of the one delivered before, and no pair could find a way out with it (partners
experiment, seed 31, trial 29: one victim rescued in six rounds; four now)."""

import math

import numpy as np
import pytest

from sitrobot.behaviours import BehaviourContext, BehaviourParams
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


def test_drop_points_of_heavy_victims_stay_clear_of_those_delivered_before(scene_and_physics):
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
