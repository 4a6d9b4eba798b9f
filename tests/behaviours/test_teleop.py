"""The teleoperated robot driven by a (scripted) person: drive, grasp in front, carry, put down, finish."""

from __future__ import annotations

import math

import numpy as np

from sitrobot.behaviours import BehaviourContext
from sitrobot.behaviours.teleop import Teleop
from sitrobot.tasks.cleanup_rescue.domain import OPERATOR
from sitrobot.world.arena import ZONES
from sitrobot.world.scene import STAGING_SLOTS, build_scene

ROBOT = OPERATOR  # the teleoperated robot, the person's


class Person:
    """What the console would pass on: the held twist and the skills asked for."""

    def __init__(self):
        self.linear = self.angular = 0.0
        self.asked: list[str] = []

    def command(self):
        return self.linear, self.angular

    def take_skills(self):
        asked, self.asked = self.asked, []
        return asked


def scene_with(kind: str, handle_ahead_m: float):
    """The teleoperated robot at its staging pose facing +x, one prop ahead of it (y = -4.05, along x)
    with its near handle (handle_1, the -x end) `handle_ahead_m` [m] ahead of the base."""
    scene = build_scene([kind], robots=(ROBOT,), start_poses=(STAGING_SLOTS[1],))  # as in a trial
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(0))
    prop = scene.props[0]
    base_x = float(physics.bind(scene.robots[ROBOT].base).xpos[0])
    prop.set_pose(physics, position=(0.0, -4.05, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0))
    physics.forward()
    behind = -float(physics.bind(prop.handle_sites[1]).xpos[0])  # handle_1 sits this far behind the centre
    prop.set_pose(physics, position=(base_x + handle_ahead_m + behind, -4.05, 0.0),
                  quaternion=(1.0, 0.0, 0.0, 0.0))
    physics.forward()
    return scene, physics


def step_until(physics, teleop, done, limit_s=20.0):
    end = physics.data.time + limit_s
    while physics.data.time < end:
        teleop.step(physics)
        for _ in range(25):
            physics.step()
        if done():
            return True
    return False


def handle_distance(physics, teleop, prop) -> float:
    x, y, _ = teleop.io.base_pose()
    handle = prop.handle_matrix(1)[:2, 3]  # handle_1 is the -x end, facing the robot
    return float(math.hypot(handle[0] - x, handle[1] - y))


def test_a_person_drives_grasps_carries_into_the_zone_and_puts_down():
    scene, physics = scene_with("hazard_light", 1.2)
    context = BehaviourContext(scene, physics)
    person = Person()
    teleop = Teleop(context, ROBOT, "cleanup", person)
    prop = context.props[0]
    teleop.step(physics)
    person.asked.append("grasp")  # too far away: refused, nothing moves
    teleop.step(physics)
    assert teleop.state == "drive" and "no handle within reach" in teleop.status
    person.linear = 1.0
    assert step_until(physics, teleop, lambda: handle_distance(physics, teleop, prop) < 0.56)
    person.linear = 0.0
    step_until(physics, teleop, lambda: False, 0.6)  # come to rest
    person.asked.append("grasp")
    assert step_until(physics, teleop, lambda: teleop.state == "transport"), teleop.status
    assert teleop.holding and teleop.lifted_props == [prop.name] and teleop.object_name == prop.name
    heights = []
    person.linear = 1.0
    assert step_until(physics, teleop, lambda: heights.append(prop.position()[2]) or
                      prop.position()[0] > -1.6)
    assert min(heights) > 0.04  # carried aloft all the way, not dragged
    person.linear = 0.0
    step_until(physics, teleop, lambda: False, 1.0)
    person.asked.append("place")
    assert step_until(physics, teleop, lambda: teleop.state == "drive"), teleop.status
    assert not teleop.holding and "put down" in teleop.status
    person.asked.append("finish")
    step_until(physics, teleop, lambda: teleop.done, 1.0)
    assert teleop.done and teleop.failure_reason == ""
    assert ZONES["disposal"].contains(prop.position())
    assert prop.position()[2] < 0.05  # on the floor
    summary = teleop.drive_summary()
    assert summary["counted"] == prop.name and summary["distance_m"] > 2.0
    assert [s["skill"] for s in summary["skills"]] == ["grasp", "grasp", "place", "finish"]
    states = [t["to"] for t in teleop.summary()["transitions"]]
    assert states == ["pre_grasp", "grasp", "lift", "transport", "place", "release", "retreat", "drive",
                      "done"]
    assert teleop.summary()["driven_by"] == "person" and teleop.max_slip_m < 0.02
    assert np.sum(physics.data.warning.number) == 0


def test_a_prop_of_the_other_category_is_carried_but_not_counted():
    scene, physics = scene_with("hazard_light", 0.52)  # within reach
    context = BehaviourContext(scene, physics)
    person = Person()
    teleop = Teleop(context, ROBOT, "rescue", person)
    teleop.step(physics)
    person.asked.append("grasp")
    assert step_until(physics, teleop, lambda: teleop.state == "transport"), teleop.status
    assert teleop.lifted_props == ["hazard_light_0"] and teleop.object_name is None
    person.asked.append("finish")  # holding: it is put down first, then the person is done
    assert step_until(physics, teleop, lambda: teleop.done), teleop.status
    assert not teleop.holding and teleop.machine.transitions[-1].reason.endswith("the person finished")


def test_a_heavy_prop_will_not_leave_the_floor_for_one_robot_and_the_person_drives_on():
    scene, physics = scene_with("victim_heavy", 0.55)
    context = BehaviourContext(scene, physics)
    person = Person()
    teleop = Teleop(context, ROBOT, "rescue", person)
    teleop.step(physics)
    assert teleop.handle_in_front() is not None
    person.asked.append("grasp")
    assert step_until(physics, teleop, lambda: teleop.state not in ("drive",), 1.0)
    assert step_until(physics, teleop, lambda: teleop.state == "drive", 60.0), teleop.status
    assert teleop.lifted_props == [] and teleop.object_name is None and not teleop.done
    assert teleop.failure_reason == ""  # a skill that did not work is no failure of the behaviour
    assert "drive on, or try again" in teleop.status
