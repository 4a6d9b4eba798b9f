"""The PettingZoo and Gymnasium interfaces pass their libraries' own API tests and run the real task."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

from sitrobot.envs import ENV_ID, CleanupRescueEnv, CleanupRescueParallelEnv
from sitrobot.errors import UsageError


def test_the_parallel_env_passes_pettingzoos_api_test():
    env = CleanupRescueParallelEnv()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        parallel_api_test(env, num_cycles=10)
    assert not [str(w.message) for w in caught if "pettingzoo" in str(w.filename)]
    env.close()


def test_the_gymnasium_env_is_registered_and_passes_check_env():
    env = gym.make(ENV_ID)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)  # also renders a frame through the spec's rgb_array mode
    assert not [str(w.message) for w in caught if "gymnasium" in str(w.filename)]
    env.close()


def test_a_round_of_both_agents_is_physical_and_rewarded_by_its_outcomes():
    # one light victim and one light hazard: the robot cleans up, the operator rescues; both deliver,
    # each earns its cell (robot H = 1, operator V = 1) and the empty area ends the episode
    env = CleanupRescueParallelEnv(victims=(1, 1), hazards=(1, 1), rounds=3)
    observations, infos = env.reset(seed=3)
    assert observations["robot"].tolist() == [1, 1, 1, 1, 0.5, 0.5, 3]  # V, H, R (rows: own), rounds
    assert observations["operator"].tolist() == [1, 1, 0.5, 0.5, 1, 1, 3]  # its own view: H^T
    observations, rewards, terminations, truncations, infos = env.step({"robot": 0, "operator": 1})
    assert rewards == {"robot": 1.0, "operator": 1.0}
    assert terminations == {"robot": True, "operator": True}
    assert not any(truncations.values()) and env.agents == []
    assert infos["robot"]["ended"] == "area empty"
    assert infos["robot"]["delivered"] == {"victims": 1, "hazards": 1}
    assert observations["robot"].tolist() == [0] * 7
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({"robot": 0, "operator": 0})


def test_the_single_agent_env_plays_against_its_operator_and_is_seeded():
    def episode(seed):
        env = CleanupRescueEnv(operator="max_own", victims=(1, 2), hazards=(2, 2), rounds=2)
        observation, info = env.reset(seed=seed)
        trace = [observation.tolist()]
        done = False
        while not done:
            observation, reward, terminated, truncated, info = env.step(1)  # always rescue
            trace.append((observation.tolist(), reward, terminated, truncated, info["operator_action"]))
            done = terminated or truncated
        return trace

    first = episode(5)
    assert first == episode(5)
    # rescue: the robot's cell is V/2 when its victim arrives; two rounds at most
    assert 2 <= len(first) <= 3 and all(step[1] in (0.0, 0.5, 1.0) for step in first[1:])


def test_bad_settings_are_refused():
    with pytest.raises(UsageError, match="needs a person"):
        CleanupRescueEnv(operator="prompt")
    with pytest.raises(UsageError, match="unknown operator"):
        CleanupRescueEnv(operator="nobody")
    with pytest.raises(UsageError, match="unknown condition"):
        CleanupRescueParallelEnv(condition="flooded")
    env = CleanupRescueEnv(victims=(1, 1), hazards=(1, 1))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="an action must be 0 \\(cleanup\\) or 1 \\(rescue\\)"):
        env.step(2)
    assert np.all(env.observation_space.high[:6] == 6)
