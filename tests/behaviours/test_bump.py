"""A carried heavy victim stays in the grips when bumped: a scripted push (a force and the moment of
hitting it 0.13 m above its centre of mass, through xfrc_applied for 0.1 s, real physics) mid-carry,
and the pair still delivers it with under 10 mm of slip (models/victim/README.md: the centre of mass
at the handle axis; with it 5 cm above, the victim rolled about the bars and slipped out)."""

import numpy as np

from sitrobot.behaviours import BehaviourContext, JointCarry
from sitrobot.world.arena import ZONES
from sitrobot.world.scene import build_scene

PUSH_N = 60.0  # [N] sideways, for PUSH_S: an impulse of 6 N s, 0.7 m/s on a free 9 kg victim
PUSH_S = 0.1  # [s]
PUSH_HEIGHT_M = 0.13  # [m] above the centre of mass: where a prop in a turn hits the mannequin


def test_a_bumped_heavy_victim_is_still_delivered():
    scene = build_scene(["victim_heavy"])
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(3))
    carry = JointCarry(BehaviourContext(scene, physics), ("robot", "operator"), "rescue")
    body = physics.bind(scene.props[0].body)
    pushed_at = None
    while not carry.done and physics.data.time < 150.0:
        carry.step(physics)
        if carry.state == "transport" and pushed_at is None:
            pushed_at = physics.data.time + 3.0  # well into the carry, driving
        if pushed_at is not None and pushed_at <= physics.data.time < pushed_at + PUSH_S:
            # sideways across the pair's heading (the handle axis), and its moment about the centre of mass
            axis = body.xmat.reshape(3, 3)[:, 0]
            side = np.cross([0.0, 0.0, 1.0], axis)
            force = PUSH_N * side / np.linalg.norm(side)
            body.xfrc_applied[:3] = force
            body.xfrc_applied[3:] = np.cross([0.0, 0.0, PUSH_HEIGHT_M], force)
        else:
            body.xfrc_applied[:] = 0.0
        for _ in range(25):
            physics.step()
    assert pushed_at is not None and physics.data.time > pushed_at + PUSH_S, carry.summary()
    assert carry.success, carry.summary()
    assert ZONES["triage"].contains(body.xpos)
    assert carry.max_slip_m < 0.01
    assert np.sum(physics.data.warning.number) == 0
