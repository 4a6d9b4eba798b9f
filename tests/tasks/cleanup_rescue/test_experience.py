"""What a physical trial teaches the delivery posterior: each robot's object, its class, whether it arrived.

The physical tests are small real trials (one victim and one hazard, scripted robots) in which the
physics, not a rule, decides what is delivered: a lone robot cannot lift a heavy object, a pair can.
"""

from __future__ import annotations

import numpy as np
import pytest

from sitrobot.situation import ACTIONS, CONDITIONS, OBJECT_CLASSES, DeliveryPosterior
from sitrobot.tasks.cleanup_rescue.experience import deliveries, learn
from sitrobot.tasks.cleanup_rescue.trial import run_trial
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig


def _cell(condition, robot_action, operator_action, object_class):
    return (CONDITIONS.index(condition), ACTIONS.index(robot_action), ACTIONS.index(operator_action),
            OBJECT_CLASSES.index(object_class))


def _record(condition, robot_action, operator_action, sent_for, status="ok"):
    return {"condition": condition, "robot_action": robot_action, "operator_action": operator_action,
            "sent_for": sent_for, "status": status}


def test_a_joint_carry_is_one_object_and_a_robot_with_no_object_teaches_nothing():
    both = {"object": "hazard_heavy_0", "class": "hazard", "delivered": True}
    joint = deliveries(_record("dependent", "cleanup", "cleanup", {"robot": both, "operator": dict(both)}))
    assert joint.objects == (("hazard_heavy_0", "hazard", True),)
    alone = deliveries(_record("independent", "rescue", "rescue", {
        "robot": {"object": "victim_light_0", "class": "victim", "delivered": True}, "operator": None}))
    assert alone.objects == (("victim_light_0", "victim", True),)


def test_learn_skips_trials_that_did_not_complete():
    record = _record("dependent", "cleanup", "rescue", {
        "robot": {"object": "hazard_heavy_0", "class": "hazard", "delivered": False},
        "operator": {"object": "victim_heavy_0", "class": "victim", "delivered": False}})
    model = DeliveryPosterior()
    assert learn(model, [record, {**record, "status": "failed"}, {"status": "error"}]) == 1
    for object_class in OBJECT_CLASSES:
        cell = _cell("dependent", "cleanup", "rescue", object_class)
        assert (model.a[cell], model.b[cell]) == (0.5, 1.5)  # Jeffreys' prior and one failure
    assert model.trials.sum() == 1


def _scripted(condition, robot_action, operator_action, seed=3):
    config = TrialConfig(condition=condition, strategy=robot_action, operator=operator_action,
                         victims=(1, 1), hazards=(1, 1), time_limit_s=80.0)
    return run_trial(config, np.random.SeedSequence(seed))


def test_the_physics_teaches_the_dependence_of_heavy_objects():
    # different actions: each robot goes alone for its heavy object and cannot lift it
    apart = _scripted("dependent", "cleanup", "rescue")
    assert (apart["robot_action"], apart["operator_action"]) == ("cleanup", "rescue")
    robot, operator = apart["sent_for"]["robot"], apart["sent_for"]["operator"]
    assert (robot["class"], operator["class"]) == ("hazard", "victim")
    assert not apart["sent_for"]["robot"]["delivered"] and not apart["sent_for"]["operator"]["delivered"]
    assert "lift" in apart["failures"]["robot"]
    # the same action: the pair carries the one heavy hazard together
    together = _scripted("dependent", "cleanup", "cleanup")
    assert together["joint_carry"]
    assert together["sent_for"]["robot"] == together["sent_for"]["operator"]
    assert together["sent_for"]["robot"]["delivered"], together["failures"]
    assert together["delivered"]["hazards"] == 1
    model = DeliveryPosterior()
    assert learn(model, [apart, together]) == 2
    mean = model.mean()
    assert mean[_cell("dependent", "cleanup", "cleanup", "hazard")] == pytest.approx(3 / 4)  # Beta(3/2, 1/2)
    assert mean[_cell("dependent", "cleanup", "rescue", "hazard")] == pytest.approx(1 / 4)
    assert mean[_cell("dependent", "cleanup", "rescue", "victim")] == pytest.approx(1 / 4)
    # the matrix the robot now believes pays the matching pair more than the lone cleanup
    robot = model.mean_matrix("dependent", victims=1, hazards=1).robot
    assert robot[0, 0] > robot[0, 1]


def test_a_light_object_arrives_whatever_the_partner_does():
    result = _scripted("independent", "rescue", "cleanup")
    sent_for = result["sent_for"]
    assert sent_for["robot"] == {"object": "victim_light_0", "class": "victim", "delivered": True}
    assert sent_for["operator"] == {"object": "hazard_light_0", "class": "hazard", "delivered": True}
    assert result["delivered"] == {"victims": 1, "hazards": 1}
    # the scripted pair is what the trial took; the robot's Figure 1 analysis is still reported
    assert result["strategy"] == "rescue" and result["location"] == "l_l"
