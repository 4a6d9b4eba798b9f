"""A park that starts inside the grown footprint of a prop (a re-park where the last approach ended, the
chassis a few centimetres from the prop it parks at) backs straight out the way it came before it plans:
turning in place there, or heading for a goal the planner finds no way to, pushes the prop aside (Figure 8
seed 2, independent trial 9 on dense Jacobians: the operator drove through victim_light_4, pushed it
1.3 m, swept it round by 135 deg and parked against it, and every lift levered the handle out)."""

import math

import numpy as np

from sitrobot.behaviours import BehaviourContext, BehaviourParams
from sitrobot.skills.legs import ParkManeuver
from sitrobot.skills.navigation import park_pose
from sitrobot.world.scene import build_scene

CONTROL_S = 0.05  # [s] the behaviours' control period: 25 physics steps of 2 ms


def victim_and_robot(robot_x: float):
    """A light victim at the origin, its handles along x, and the robot at (`robot_x` [m], 0) facing it."""
    scene = build_scene(["victim_light"], robots=("robot",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(0), clearance=0.0)  # placed by hand below
    scene.props[0].set_pose(physics, position=(0.0, 0.0, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0))
    scene.robots["robot"].set_pose(physics, position=(robot_x, 0.0, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0))
    physics.forward()
    context = BehaviourContext(scene, physics, BehaviourParams())
    return physics, context


def far_side_park(context) -> ParkManeuver:
    """A park at the victim's far (+x) handle, as a re-park for the other handle plans it."""
    victim, io = context.props[0], context.robots["robot"]
    far = max((victim.handle_matrix(k) for k in (0, 1)), key=lambda h: h[0, 3])
    outward = far[:2, 0] / float(np.hypot(*far[:2, 0]))
    return ParkManeuver(context, "robot", park_pose(far[:2, 3], outward, io.spec.reach_m))


def test_a_robot_in_the_open_has_nothing_to_back_out_of():
    _, context = victim_and_robot(-1.5)
    park = far_side_park(context)
    assert park.leave_distance_m(context.robots["robot"].base_pose()) == 0.0


def test_a_park_inside_the_targets_grown_footprint_backs_out_and_leaves_the_prop_where_it_lies():
    physics, context = victim_and_robot(-0.6)  # 0.28 m from the victim's end: inside its grown footprint
    park = far_side_park(context)
    io, victim = context.robots["robot"], context.props[0]
    leave_m = park.leave_distance_m(io.base_pose())
    assert 0.0 < leave_m <= context.params.park_leave_max_m
    start = victim.position()[:2].copy()
    yaw = victim.yaw()
    least_x = math.inf
    while not park.done and physics.data.time < 40.0:
        park.step(float(physics.data.time), CONTROL_S)
        for _ in range(25):
            physics.step()
        if park.phase == "leave":
            least_x = min(least_x, io.base_pose()[0])
    assert park.done  # parked at the far handle
    assert least_x <= -0.6 - 0.9 * leave_m  # it backed straight out first, the way it came
    moved = float(np.hypot(*(victim.position()[:2] - start)))
    # the old park (straight to planning) turned in place there: the chassis pushed the victim 36 mm
    # and turned it by 9 deg
    assert moved < 0.002 and abs(math.degrees(victim.yaw() - yaw)) < 0.5
