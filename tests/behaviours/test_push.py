"""Behaviours as plug-ins: the registry, the `Push` behaviour built on `BehaviourBase`, the traffic rules
seeing a pushed prop, and a trial whose operator pushes its hazard in, chosen by name."""

from __future__ import annotations

import numpy as np
import pytest

from sitrobot.behaviours import BehaviourBase, BehaviourContext, PickCarry, Push, make_behaviours, registry
from sitrobot.errors import SitrobotError, UsageError
from sitrobot.skills.legs import mover
from sitrobot.skills.state_machine import StateSpec
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig
from sitrobot.world.arena import ZONES
from sitrobot.world.scene import build_scene


def scene_with(kinds, seed, robots=("robot",)):
    scene = build_scene(kinds, robots=robots)
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(seed))
    return scene, physics


class Wait(BehaviourBase):
    """The smallest behaviour: waits a second, then is done."""

    def __init__(self, context, robot, action):
        super().__init__(context, (robot,), action, [StateSpec("wait", 5.0, "waited too long")], "wait")

    def _wait(self, now):
        if now - self.started_s >= 1.0:
            self.finish(now, "waited a second")


def test_behaviours_are_registered_by_name_and_unknown_ones_listed():
    assert {"auto", "pick_carry", "push"} <= set(registry.known_behaviours())
    assert registry.behaviour_factory("push") is Push
    with pytest.raises(SitrobotError, match="unknown behaviour 'fly'; known: auto, .*push"):
        registry.behaviour_factory("fly")
    with pytest.raises(SitrobotError, match="already registered"):
        registry.register_behaviour("push", PickCarry)
    with pytest.raises(SitrobotError, match="other than 'auto'"):
        registry.register_behaviour("auto", Push)
    # a package's behaviours through the entry point group: tests/test_entry_points.py, for real


def test_a_small_behaviour_on_the_base_has_the_clock_states_and_summary():
    scene, physics = scene_with([], 0)
    wait = Wait(BehaviourContext(scene, physics), "robot", "cleanup")
    while not wait.done:
        wait.step(physics)
        physics.step(25)
    summary = wait.summary()
    assert wait.success and summary["sim_time_s"] == pytest.approx(1.0)
    assert [t["to"] for t in summary["transitions"]] == ["done"] and summary["object"] is None
    assert set(summary) >= {"behaviour", "robots", "success", "failure_reason", "transitions"}


def test_a_robot_pushes_a_light_drum_into_disposal_without_lifting_it():
    scene, physics = scene_with(["hazard_light"], 11)
    context = BehaviourContext(scene, physics)
    push = Push(context, "robot", "cleanup")
    heights = []
    seen_by_traffic = False
    while not push.done and physics.data.time < 150.0:
        push.step(physics)
        physics.step(25)
        heights.append(float(physics.bind(scene.props[0].body).xpos[2]))
        if push.state == "push":
            me = mover(context, "robot")
            seen_by_traffic |= me.carrying and len(me.footprint) == 2  # base and the pushed drum
    assert push.success, push.summary()
    assert ZONES["disposal"].contains(physics.bind(scene.props[0].body).xpos)
    assert max(heights) < 0.05  # pushed along the floor (it may tip a little), never lifted (a lift: 0.15 m)
    assert seen_by_traffic and "robot" not in context.carried
    states = [t["to"] for t in push.summary()["transitions"]]
    assert states[0] == "go_to" and states[-3:] == ["retreat", "return", "done"] and "push" in states
    assert np.sum(physics.data.warning.number) == 0


def test_named_behaviours_per_robot_and_the_papers_rule_for_the_rest():
    scene, physics = scene_with(["hazard_light", "victim_light"], 3, robots=("robot", "operator"))
    context = BehaviourContext(scene, physics)
    made = make_behaviours(context, {"robot": "rescue", "operator": "cleanup"}, {"operator": "push"})
    assert [type(b) for b in made] == [PickCarry, Push] and made[1].robots == ("operator",)
    with pytest.raises(SitrobotError, match="unknown behaviour"):
        make_behaviours(context, {"robot": "rescue"}, {"robot": "fly"})


def test_a_trial_config_names_each_roles_behaviour():
    assert "behaviours" not in TrialConfig().to_dict()
    config = TrialConfig(behaviours={"operator": "push"})
    assert config.behaviours == ("auto", "push") and config.to_dict()["behaviours"] == ["auto", "push"]
    with pytest.raises(UsageError, match="unknown behaviour 'fly'"):
        TrialConfig(behaviours="fly")


def test_a_trial_whose_operator_pushes_its_hazard_in():
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    config = TrialConfig(condition="independent", strategy="rescue", operator="cleanup", victims=1, hazards=1,
                         behaviours={"operator": "push"})
    result = run_trial(config, np.random.SeedSequence(3))
    assert result["behaviour_names"] == ["auto", "push"]
    assert result["delivered"] == {"victims": 1, "hazards": 1}, result["failures"]
    assert "push" in [t["to"] for t in result["behaviours"]["operator"]["transitions"]]
    assert result["behaviours"]["robot"]["grasp_attempts"] >= 1  # the robot's own pick-carry
