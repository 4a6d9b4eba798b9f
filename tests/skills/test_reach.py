"""How high each robot's top grasp reaches, measured on its compiled model: the shelf's handles lie
between the base model's ceiling and the long arm's."""

from __future__ import annotations

from sitrobot.behaviours.params import BehaviourParams
from sitrobot.skills.reach import handle_ceiling_m, within_reach
from sitrobot.world.platform import PLATFORM
from sitrobot.world.props import prop_geometry
from sitrobot.world.robot import WheeledManipulator
from sitrobot.world.robots import robot_spec


def test_only_the_long_arm_takes_a_handle_on_the_platform():
    params = BehaviourParams()
    handle = PLATFORM.height_m + prop_geometry("victim_light").handle_height_m
    ceilings = {}
    for name in ("wheeled_manipulator", "long_arm"):
        robot = WheeledManipulator(spec=robot_spec(name))
        closest = robot.spec.reach_m - params.repark_closer_m
        ceilings[name] = handle_ceiling_m(robot, closest, params.pre_grasp_height_m)
        assert within_reach(robot, [0.20, 0.20], closest, params.pre_grasp_height_m)  # on the floor: both
    assert ceilings["wheeled_manipulator"] + 0.03 < handle < ceilings["long_arm"] - 0.03
