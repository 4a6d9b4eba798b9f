"""A free robot's leg where its bounding disc finds no way: it plans its true shape on the lattice and
drives through a passage its base fits, touching nothing (Figure 8 seed 21, dependent trial 6: among
five heavy victims and five heavy drums the grid, by a robot's 0.34 m disc, split the free space into
pockets, and both robots gave up parking at every victim)."""

import math

import numpy as np

from sitrobot.behaviours import BehaviourContext, BehaviourParams
from sitrobot.skills.legs import NavLeg
from sitrobot.world.scene import build_scene

CENTRE = (-1.0, 1.5)  # [m]
RING_M = 2.65  # 12 heavy drums round the robot: each gap ~0.66 m at its narrowest (base 0.5 m wide)


def ring_scene():
    scene = build_scene(["hazard_heavy"] * 12, robots=("robot",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(0), clearance=0.0)  # placed by hand below
    for k, prop in enumerate(scene.props):
        a = 2 * math.pi * (k + 0.5) / 12
        x, y = CENTRE[0] + RING_M * math.cos(a), CENTRE[1] + RING_M * math.sin(a)
        prop.set_pose(physics, position=(x, y, 0.0),
                      quaternion=(math.cos(a / 2), 0.0, 0.0, math.sin(a / 2)))  # handles pointing out
    scene.robots["robot"].set_pose(physics, position=(*CENTRE, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0))
    physics.forward()
    return scene, physics


def test_a_free_robot_plans_its_true_shape_where_its_disc_finds_no_way():
    scene, physics = ring_scene()
    context = BehaviourContext(scene, physics, BehaviourParams())
    # the goal lies beyond a drum (15 deg), so heading straight for it would push that drum
    a = math.radians(15)
    goal = (CENTRE[0] + (RING_M + 1.5) * math.cos(a), CENTRE[1] + (RING_M + 1.5) * math.sin(a))
    leg = NavLeg(context, "robot", goal, context.robots["robot"].radius_m)
    assert leg._plan_path(CENTRE) is None  # the disc: no way out of the ring
    start = {p.name: p.position()[:2].copy() for p in context.props}
    arrived = False
    while not arrived and physics.data.time < 40.0:
        arrived = leg.step(float(physics.data.time), 0.08, 0.05)
        for _ in range(25):
            physics.step()
    assert arrived and leg.failed_plans == 0
    x, y, _ = context.robots["robot"].base_pose()
    assert math.hypot(goal[0] - x, goal[1] - y) <= context.params.leg_lattice_tolerance_m
    moved = max(float(np.hypot(*(p.position()[:2] - start[p.name]))) for p in context.props)
    assert moved < 0.005  # through a gap, not by pushing a drum aside
