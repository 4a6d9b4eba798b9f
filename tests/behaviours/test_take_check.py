"""On the platform: the long arm grasps a light prop from the shelf by friction and carries it to its
goal zone; the base model's arm cannot reach it (it tries from every park and gives up, the prop never
leaves the shelf), and with the reach check it skips the prop at once."""

from __future__ import annotations

import numpy as np
import pytest

from sitrobot.behaviours import BehaviourContext, PickCarry
from sitrobot.world.arena import ZONES
from sitrobot.world.platform import PLATFORM
from sitrobot.world.scene import build_scene, warning_count


def _scene(model: str):
    scene = build_scene({"victim_light": 1}, robots=("robot",), models=(model,), platform=PLATFORM,
                        raised_kinds=("victim_light",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(2))
    return scene, physics


def _run(behaviour, physics, limit_s: float) -> list[str]:
    states = []
    while not behaviour.done and physics.data.time < limit_s:
        behaviour.step(physics)
        if not states or states[-1] != behaviour.state:
            states.append(behaviour.state)
        physics.step(25)
    return states


def test_the_long_arm_takes_a_light_victim_from_the_platform_to_triage():
    scene, physics = _scene("long_arm")
    victim = scene.props[0]
    behaviour = PickCarry(BehaviourContext(scene, physics, take_check=True), "robot", "rescue")
    states = _run(behaviour, physics, 120.0)
    assert behaviour.success, behaviour.summary()
    assert {"grasp", "lift", "transport", "place"} <= set(states)
    assert behaviour.raised_m == pytest.approx(PLATFORM.height_m, abs=0.01)  # lowered that much further
    assert ZONES["triage"].contains(victim.position(physics)) and victim.position(physics)[2] < 0.02
    assert warning_count(physics) == 0


def test_the_base_model_cannot_reach_the_platform_and_with_the_reach_check_skips_it():
    scene, physics = _scene("wheeled_manipulator")
    behaviour = PickCarry(BehaviourContext(scene, physics), "robot", "rescue")  # it tries
    states = _run(behaviour, physics, 150.0)
    assert behaviour.done and not behaviour.success, behaviour.summary()
    reasons = " ".join(t["reason"] for t in behaviour.summary()["transitions"])
    assert "arm did not reach the pre-grasp pose" in reasons  # from the front and from behind the shelf
    assert not {"lift", "transport"} & set(states)  # it never held the victim
    assert PLATFORM.holds(scene.props[0].position(physics))  # the victim never left the shelf
    scene, physics = _scene("wheeled_manipulator")
    behaviour = PickCarry(BehaviourContext(scene, physics, take_check=True), "robot", "rescue")
    _run(behaviour, physics, 5.0)
    assert behaviour.failure_reason == "locate: no victim it can take"
