"""Which handle each robot of a pair takes: the assignment whose later arrival comes sooner, by the
drive along the grid's paths. Two robots one behind the other in the corridor between a heavy victim
and the arena's wall: the one ahead takes the far handle, so the one behind does not have to pass it
where it parks (Figure 8 seed 2 dependent trial 7: the robot behind took the far handle, squeezed past
the other parked between a victim and the wall, and timed out a metre short of its approach)."""

import math

import numpy as np

from sitrobot.behaviours import BehaviourContext, BehaviourParams, JointCarry
from sitrobot.world.scene import build_scene

VICTIM = (0.0, 3.5)  # [m] lying along x: 1.25 m from its +y side to the wall at y = 5 m
AHEAD, BEHIND = (2.4, 4.3), (3.4, 4.6)  # [m] the robots' start, in that corridor, facing -x


def corridor_scene():
    scene = build_scene(["victim_heavy"])
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(0))
    scene.props[0].set_pose(physics, position=(*VICTIM, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0))
    facing_minus_x = (0.0, 0.0, 0.0, 1.0)
    scene.robots["robot"].set_pose(physics, position=(*AHEAD, 0.0), quaternion=facing_minus_x)
    scene.robots["operator"].set_pose(physics, position=(*BEHIND, 0.0), quaternion=facing_minus_x)
    physics.forward()
    return scene, physics


def test_the_robot_ahead_in_a_corridor_takes_the_far_handle_and_both_park_without_passing():
    scene, physics = corridor_scene()
    context = BehaviourContext(scene, physics, BehaviourParams())
    carry = JointCarry(context, ("robot", "operator"), "rescue")
    carry.step(physics)  # locates the victim and sends both robots to park
    parks = {c.name: c.park.park for c in carry.carriers}
    assert parks["robot"][1] > VICTIM[1] < parks["operator"][1]  # both in the corridor
    assert parks["robot"][0] < parks["operator"][0]  # the robot ahead drives on to the far handle
    start = {p.name: p.position()[:2].copy() for p in context.props}
    while carry.state == "go_to" and physics.data.time < 40.0:
        carry.step(physics)
        for _ in range(25):
            physics.step()
    assert carry.state == "pre_grasp", carry.summary()["transitions"]
    assert carry.reparks == 0
    assert all(c.park.leg.back_offs == 0 for c in carry.carriers)  # nobody had to back off for the other
    for c in carry.carriers:
        x, y, yaw = c.io.base_pose()
        px, py, pyaw = c.park.park
        assert math.hypot(px - x, py - y) < 0.05
    moved = max(float(np.hypot(*(p.position()[:2] - start[p.name]))) for p in context.props)
    assert moved < 0.005


def test_a_drive_is_measured_along_the_path_round_the_props():
    scene, physics = corridor_scene()
    context = BehaviourContext(scene, physics, BehaviourParams())
    carry = JointCarry(context, ("robot", "operator"), "rescue")
    robot = carry.carriers[0]
    victim = context.props[0]
    back_m = context.params.approach_back_m
    for sign, detour in ((1.0, False), (-1.0, True)):  # the corridor's side; the far side of the victim
        far = min(carry._side_parks(victim, sign), key=lambda park: park[0])  # the west handle's
        x, y, yaw = far
        back = np.array([x - back_m * math.cos(yaw), y - back_m * math.sin(yaw)])
        straight = float(np.hypot(*(back - np.array(AHEAD))))
        rects, _ = context.obstacles(exclude_robots=tuple(context.robots))
        drive = carry._drive_m(robot, far, context.planner.occupancy(rects, [], robot.io.radius_m))
        if detour:
            assert drive > straight + 0.15  # round the victim's end, not through it
        else:
            assert abs(drive - straight) < 0.05  # along the open corridor
