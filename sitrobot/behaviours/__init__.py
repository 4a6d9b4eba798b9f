"""The robots' behaviours of section 4.1: locate, pick up, transport, drop off, return (and joint carry).

Modules: `protocol` (`Behaviour`, what a task needs of one), `base` (`BehaviourBase`: the clock,
states, fail / finish and summary of any behaviour), `params` (`BehaviourParams`: every speed,
distance, time and limit), `context` (`BehaviourContext`: a scene's robots and props, the planner,
shared claims), `carry` (`CarryBehaviour`: the skeleton shared by one carrier and two), `pick_carry`
(one robot), `joint_carry` (two robots, one heavy prop), `push` (one robot pushes a light prop) and
`registry` (behaviours by name, entry point group `sitrobot.behaviours`). They are built from
`sitrobot.skills` (planning, navigation legs, IK and arm motion, grasps, state machines) over
`sitrobot.adapters`.
Behaviours never know which strategy chose them: they are given an action ("cleanup" / "rescue") and
robots.

    context = BehaviourContext(scene, physics)          # after scene.reset(physics, random_state)
    behaviours = make_behaviours(context, {"robot": "cleanup", "operator": "rescue"})
    while not all(b.done for b in behaviours):           # one control step = N physics steps
        for b in behaviours:
            b.step(physics)                              # writes only its own robots' controls
        for _ in range(PHYSICS_STEPS_PER_CONTROL_STEP):  # sitrobot.world.timing
            physics.step()
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sitrobot.behaviours.base import BehaviourBase
from sitrobot.behaviours.carry import CarryBehaviour
from sitrobot.behaviours.context import BehaviourContext
from sitrobot.behaviours.joint_carry import JointCarry
from sitrobot.behaviours.params import BehaviourParams
from sitrobot.behaviours.pick_carry import PickCarry
from sitrobot.behaviours.protocol import Behaviour
from sitrobot.behaviours.push import Push
from sitrobot.behaviours.registry import AUTO, behaviour_factory, known_behaviours, register_behaviour
from sitrobot.skills.state_machine import DONE, STATES


def make_behaviours(context: BehaviourContext, actions: Mapping[str, str],
                    named: Mapping[str, str] | None = None) -> list[Behaviour]:
    """The behaviours for the robots' chosen actions ({robot name: "cleanup" | "rescue"}).

    named: {robot name: behaviour name} (`sitrobot.behaviours.registry`): those robots run that
    behaviour for their action (in the order of `actions`); the others ("auto", or not named) follow the
    rule below among themselves.

    This is where the joint-carry rule lives: two robots that chose the same action form one
    `JointCarry` for the heavy prop of that category nearest to them, if there is one (one robot cannot
    lift it); otherwise each gets a `PickCarry` and they go for different props (each claims its prop on its
    first step, in the order of `actions`). Robots that chose different actions each get a `PickCarry`
    (nearest prop of the action's category; a heavy one they fail to lift, physically, and give up on).
    """
    for robot, action in actions.items():
        context.robot(robot)
        context.action(action)
    named = {robot: name for robot, name in (named or {}).items() if name != AUTO}
    if named:
        factories = {robot: behaviour_factory(name) for robot, name in named.items()}
        made: list[Behaviour] = []
        auto: dict[str, str] = {}
        for robot, action in actions.items():
            if robot in factories:
                made.extend(make_behaviours(context, auto))  # those before it claim first
                auto = {}
                made.append(factories[robot](context, robot, action))
            else:
                auto[robot] = action
        return made + make_behaviours(context, auto)
    by_action: dict[str, list[str]] = {}
    for robot, action in actions.items():
        by_action.setdefault(action, []).append(robot)
    behaviours: list[Behaviour] = []
    for action, robots in by_action.items():
        if len(robots) == 2:
            category, _ = context.action(action)
            middle = np.mean([context.robots[r].base_pose()[:2] for r in robots], axis=0)
            # the nearest heavy prop of the category: a scene of one weight has it first or not at all
            heavy = [p for p in context.candidates(category, middle) if p.heavy]
            if heavy:
                behaviours.append(JointCarry(context, (robots[0], robots[1]), action, target=heavy[0].name))
                continue
        behaviours.extend(PickCarry(context, robot, action) for robot in robots)
    return behaviours


__all__ = [
    "DONE",
    "STATES",
    "Behaviour",
    "BehaviourBase",
    "BehaviourContext",
    "BehaviourParams",
    "CarryBehaviour",
    "JointCarry",
    "PickCarry",
    "Push",
    "known_behaviours",
    "make_behaviours",
    "register_behaviour",
]
