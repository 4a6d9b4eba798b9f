"""The CleanupRescue composer task: dm_env conformance, seeding, choices and outcome bookkeeping."""

from __future__ import annotations

import unittest

import numpy as np
from dm_env import test_utils

from sitrobot.tasks.cleanup_rescue.trial import draw_counts, make_environment
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig
from sitrobot.world.arena import zone

SMALL = TrialConfig(
    condition="dependent", strategy="situation", victims=(1, 2), hazards=(1, 2), time_limit_s=1.0
)


class CleanupRescueConformance(test_utils.EnvironmentTestMixin, unittest.TestCase):
    """dm_env's own conformance tests on a small, short episode."""

    def make_object_under_test(self):
        env, _ = make_environment(SMALL, np.random.SeedSequence(1))
        return env


def test_the_same_seed_builds_the_same_scene_and_choices():
    seed = np.random.SeedSequence(7)
    first, task_a = make_environment(SMALL, seed)
    second, task_b = make_environment(SMALL, np.random.SeedSequence(7))
    first.reset()
    second.reset()
    np.testing.assert_array_equal(first.physics.data.qpos, second.physics.data.qpos)
    assert task_a.episode.choice.robot_action == task_b.episode.choice.robot_action
    assert draw_counts(SMALL, seed) == (task_a.counts["victim"], task_a.counts["hazard"])


def test_outcomes_follow_where_the_target_lies():
    """The bookkeeping of outcomes: a target moved (by hand, here) into its zone earns the cell."""
    config = TrialConfig(condition="independent", strategy="max_own", victims=(3, 3), hazards=(2, 2))
    env, task = make_environment(config, np.random.SeedSequence(3))
    env.reset()
    env.step(np.zeros(0))  # the behaviours locate their objects in their first control step
    physics = env.physics
    choice = task.episode.choice
    assert (choice.robot_action, choice.operator_action) == ("cleanup", "rescue")  # H=2 vs V/2; V=3 vs H/2
    assert task.outcomes(physics) == {"robot": 0.0, "operator": 0.0}
    robot_target = task.target("robot")
    assert robot_target.category == "hazard" and task.target("operator").category == "victim"
    robot_target.set_pose(physics, position=(*zone("disposal").center, 0.0))
    physics.forward()
    assert task.delivered(physics) == {"victims": 0, "hazards": 1}
    assert task.outcomes(physics) == {"robot": choice.cell()[0], "operator": 0.0}


def test_the_reward_is_the_robots_outcome_at_the_last_step():
    config = TrialConfig(condition="independent", strategy="max_own", victims=(1, 1), hazards=(1, 1),
                         time_limit_s=0.5)
    env, task = make_environment(config, np.random.SeedSequence(4))
    timestep = env.reset()
    rewards = []
    while not timestep.last():
        timestep = env.step(np.zeros(0))
        rewards.append(timestep.reward)
    assert len(rewards) == 10 and rewards[:-1] == [0.0] * 9
    assert rewards[-1] == task.outcomes(env.physics)["robot"] == 0.0  # nothing delivered in 0.5 s
    assert timestep.discount == 1.0  # truncated by the time limit, not terminated
    assert task.failures()["robot"].startswith("time limit (0.5 s) reached in state")
