"""The robots' behaviours of section 4.1: locate, pick up, transport, drop off, return (and joint carry).

Modules: `state_machine` (states, timeouts, transition log), `navigation` (differential-drive control),
`planner` (grid A*), `ik` (mink IK on a robot-only model), `grasp` (friction grasps, lift check, slip),
`robot_io` / `context` (a scene's robots and props as indices; shared claims), `cleanup_rescue` (one
robot), `joint_carry` (two robots, one heavy prop). Behaviours never know which strategy chose them:
they are given an action ("cleanup" / "rescue") and a robot.

    context = BehaviourContext(scene, physics)          # after scene.reset(physics, random_state)
    behaviours = make_behaviours(context, physics, {"autonomous": "cleanup", "teleoperated": "rescue"})
    while not all(b.done for b in behaviours):           # one control step = N physics steps
        for b in behaviours:
            b.step(physics)                              # writes only its own robots' controls
        for _ in range(25):
            physics.step()
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sitrobot.behaviours.context import ACTIONS, BehaviourContext, BehaviourParams
from sitrobot.behaviours.joint_carry import JointCarry
from sitrobot.behaviours.pick_carry import PickCarry
from sitrobot.skills.state_machine import DONE, STATES

Behaviour = PickCarry | JointCarry


def make_behaviours(context: BehaviourContext, physics, actions: Mapping[str, str]) -> list[Behaviour]:
    """The behaviours for the robots' chosen actions ({robot name: "cleanup" | "rescue"}).

    Robots that chose different actions each get a `PickCarry` (nearest prop of the action's category;
    a heavy one they will fail to lift, physically, and give up on). Two robots that chose the same
    action form one `JointCarry` when the prop nearest to them of that category is heavy; otherwise each
    gets a `PickCarry` and they go for different props (each claims its prop on its first step).
    """
    for robot, action in actions.items():
        context.robot(robot)
        context.action(action)
    by_action: dict[str, list[str]] = {}
    for robot, action in actions.items():
        by_action.setdefault(action, []).append(robot)
    behaviours: list[Behaviour] = []
    for action, robots in by_action.items():
        if len(robots) == 2:
            category, _ = context.action(action)
            middle = np.mean([context.robots[r].base_pose(physics)[:2] for r in robots], axis=0)
            nearest = context.candidates(physics, category, middle)
            if nearest and nearest[0].heavy:
                behaviours.append(JointCarry(context, (robots[0], robots[1]), action, target=nearest[0].name))
                continue
        behaviours.extend(PickCarry(context, robot, action) for robot in robots)
    return behaviours


__all__ = [
    "ACTIONS",
    "DONE",
    "STATES",
    "Behaviour",
    "BehaviourContext",
    "BehaviourParams",
    "JointCarry",
    "PickCarry",
    "make_behaviours",
]
