"""The base's footprint is read from the robot's model compiled alone, for each robot: the same
numbers as the scene's compiled model gives, also where the scene leaves out its draw-only geoms."""

from __future__ import annotations

import dataclasses

import mujoco
import pytest
from dm_control import mjcf

from sitrobot.adapters.footprint import base_footprint_half_m
from sitrobot.adapters.robot_io import RobotIO
from sitrobot.errors import SitrobotError
from sitrobot.world.physics_only import compile_physics
from sitrobot.world.robot import WHEELED_MANIPULATOR, WheeledManipulator
from sitrobot.world.robots import known_robots
from sitrobot.world.scene import build_scene


def test_the_wheeled_manipulators_footprint_is_its_chassis_and_tyres():
    # chassis 0.50 m long; the tyres' outer faces 0.23 + 0.02 m off the centre line (the planner's
    # numbers before they were read from the model: the trajectories' fingerprints hold them bit for bit)
    scene = build_scene({"hazard_light": 1}, models=("wheeled_manipulator", "long_arm"))
    physics = scene.physics()
    for robot in scene.robots.values():
        assert RobotIO(physics, robot).footprint_half_m == (0.25, 0.25)


def _from_scene(physics, robot) -> tuple[float, float]:
    """The footprint as read from the scene's compiled model (chassis and each wheel's tyre there)."""
    bind = physics.bind
    return base_footprint_half_m(
        physics.model.ptr, int(bind(robot.base).element_id),
        int(bind(robot.mjcf_model.find("geom", robot.spec.chassis_geom)).element_id),
        [int(bind(joint.parent).element_id) for joint in robot.wheel_joints])


@pytest.mark.parametrize("model", known_robots())
def test_the_footprint_from_the_robot_alone_is_the_scenes(model):
    scene = build_scene({"hazard_light": 1}, models=(model, model))
    full = scene.physics()
    physics_only = compile_physics(scene.mjcf_model, visuals=False)
    assert physics_only.model.ngeom < full.model.ngeom  # the tyres among what it leaves out
    for robot in scene.robots.values():
        assert RobotIO(physics_only, robot).footprint_half_m == _from_scene(full, robot)


def _wide(root) -> None:
    """A wider track: each wheel 5 cm farther out."""
    for side in ("left_wheel", "right_wheel"):
        body = root.find("body", side)
        body.pos = (body.pos[0], body.pos[1] * (0.28 / 0.23), body.pos[2])


def test_a_robot_built_otherwise_gets_its_own_footprint():
    wide = dataclasses.replace(WHEELED_MANIPULATOR, name="wide_track", edit=_wide)
    robot = WheeledManipulator(name="robot", spec=wide)
    physics = mjcf.Physics.from_mjcf_model(robot.mjcf_model)
    half_length, half_width = RobotIO(physics, robot).footprint_half_m
    assert half_length == 0.25 and half_width == pytest.approx(0.30)


def test_a_wheel_without_a_tyre_is_refused():
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body name="base"><geom name="chassis" type="box" size="0.2 0.1 0.05"/>'
        '<body name="wheel" pos="0 0.15 0"><joint type="hinge" axis="0 1 0"/>'
        '<geom type="sphere" size="0.05"/></body></body></worldbody></mujoco>')
    base, wheel = model.body("base").id, model.body("wheel").id
    with pytest.raises(SitrobotError, match="'wheel' has no cylinder"):
        base_footprint_half_m(model, base, model.geom("chassis").id, [wheel])
    assert base_footprint_half_m(model, base, model.geom("chassis").id, []) == (0.2, 0.1)
