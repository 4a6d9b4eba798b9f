"""Robot and prop entities: two prefixed, differently painted robots; observables; handle frames."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sitrobot.bench.lift import top_grasp_arm_pose
from sitrobot.errors import SitrobotError
from sitrobot.world.props import PROP_KINDS, Prop, prop_geometry
from sitrobot.world.robot import ROBOT_PAINTS, WHEELED_MANIPULATOR, WheeledManipulator
from sitrobot.world.scene import build_scene


@pytest.fixture(scope="module")
def scene_and_physics():
    scene = build_scene({"hazard_light": 1, "victim_heavy": 1})
    physics = scene.physics()
    scene.reset(physics, np.random.RandomState(1))
    return scene, physics


def test_two_robots_with_prefixes_and_distinct_colours(scene_and_physics):
    scene, physics = scene_and_physics
    names = [physics.model.actuator(i).name for i in range(physics.model.nu)]
    for k, role in enumerate(("robot", "operator")):
        assert f"{role}/left_wheel" in names and f"{role}/gripper" in names
        assert physics.model.site(f"{role}/grasp_site").id >= 0
        np.testing.assert_allclose(physics.named.model.mat_rgba[f"{role}/paint"], ROBOT_PAINTS[k])
    assert not np.allclose(*ROBOT_PAINTS[:2])


def test_robot_observables(scene_and_physics):
    scene, physics = scene_and_physics
    robot = scene.robots["operator"]
    obs = robot.observables
    x, y, yaw = robot.base_pose(physics)
    np.testing.assert_allclose(obs.base_position(physics)[:2], (x, y), atol=1e-9)
    assert obs.base_quaternion(physics).shape == (4,)
    assert obs.gripper_opening(physics)[0] == pytest.approx(2 * WHEELED_MANIPULATOR.gripper_open_m)
    np.testing.assert_allclose(obs.arm_joint_positions(physics), robot.home_qpos[2:7])
    np.testing.assert_array_equal(obs.finger_contacts(physics), [0.0, 0.0])
    assert [j.name for j in robot.arm_joints] == list(WHEELED_MANIPULATOR.arm_joints)
    image = obs.camera(physics)
    assert image.shape == (48, 64, 3) and image.std() > 0


def test_robot_drive_helper_sets_wheel_speeds(scene_and_physics):
    scene, physics = scene_and_physics
    robot = scene.robots["robot"]
    robot.drive(physics, 0.4, 0.0)
    np.testing.assert_allclose(physics.bind(robot.wheel_actuators).ctrl, [5.0, 5.0])
    robot.drive(physics, 0.0, 1.0)
    left, right = physics.bind(robot.wheel_actuators).ctrl
    assert left == pytest.approx(-right) and right > 0
    robot.drive(physics, 0.0, 0.0)


def test_finger_contacts_report_the_squeeze_on_a_handle():
    scene = build_scene([], robots=("robot",), sleep=False)
    prop = Prop(kind="hazard_light", name="load")
    scene.arena.add_free_entity(prop)
    physics = scene.physics()
    robot = scene.robots["robot"]
    grasp = np.array(top_grasp_arm_pose(0.55, 0.20))
    handle = np.array(physics.bind(prop.handle_sites[0]).pos)
    prop.set_pose(physics, position=(0.55 + handle[0], 0.0, 0.0), quaternion=(0.0, 0.0, 0.0, 1.0))
    robot.set_home(physics)
    physics.bind(robot.arm_joints).qpos = grasp
    physics.bind(robot.arm_actuators).ctrl = grasp
    physics.bind(robot.gripper_actuator).ctrl = WHEELED_MANIPULATOR.gripper_closed_m
    physics.forward()
    for _ in range(300):
        physics.step()
    touch = robot.observables.finger_contacts(physics)
    assert touch == pytest.approx([26.0, 26.0], rel=0.1)  # the gripper's force limit, per pad
    assert robot.observables.gripper_opening(physics)[0] == pytest.approx(0.03, abs=0.002)  # the bar


@pytest.mark.parametrize("kind", PROP_KINDS)
def test_handle_frames_point_out_of_the_prop(kind):
    scene = build_scene([kind], robots=())
    physics = scene.physics()
    prop = scene.props[0]
    yaw = 0.7
    prop.set_pose(physics, position=(1.0, 2.0, 0.0), quaternion=(math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)))
    physics.forward()
    centre = prop.position(physics)
    for site in prop.handle_sites:
        frame = physics.bind(site).xmat.reshape(3, 3)
        outward = np.array(physics.bind(site).xpos) - centre
        outward[2] = 0.0
        assert frame[:, 0] @ outward / np.linalg.norm(outward) > 0.999  # x points away from the centre
        assert frame[2, 2] > 0.999  # z up
        assert physics.bind(site).xpos[2] == pytest.approx(0.20)
    assert prop.geometry == prop_geometry(kind)


def test_prop_reweighting_and_bad_input():
    prop = Prop(kind="hazard_heavy", name="test", mass_kg=3.0)
    assert prop.geometry.mass_kg == 3.0
    masses = [g.mass for g in prop.mjcf_model.find_all("geom") if g.mass is not None]
    assert sum(masses) == pytest.approx(3.0)
    with pytest.raises(SitrobotError, match="unknown prop kind 'piano'; known: victim_light"):
        Prop(kind="piano")
    with pytest.raises(SitrobotError, match="prop mass must be > 0 kg"):
        Prop(kind="hazard_light", mass_kg=0.0)
    with pytest.raises(SitrobotError, match="robot name must be non-empty without '/'"):
        WheeledManipulator(name="a/b")
    with pytest.raises(SitrobotError, match="unknown object kind 'piano'"):
        build_scene({"piano": 1})
