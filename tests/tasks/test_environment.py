"""The batched-substep Environment gives exactly composer.Environment's trajectory, or steps as it."""

from __future__ import annotations

import numpy as np
import pytest
from dm_control import composer
from dm_control.composer.observation import observable
from dm_control.rl import control

from sitrobot.errors import UsageError
from sitrobot.tasks.cleanup_rescue.task import CleanupRescue
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig
from sitrobot.tasks.environment import Environment

CONFIG = TrialConfig(condition="independent", strategy="max_own", time_limit_s=30.0)


def _run(environment_class, task_class=CleanupRescue, steps=60):
    task = task_class(CONFIG, 2, 2)
    env = environment_class(task, time_limit=CONFIG.time_limit_s, random_state=np.random.RandomState(3),
                            strip_singleton_obs_buffer_dim=True)
    timestep = env.reset()
    observations, rewards = [timestep.observation], []
    for _ in range(steps):  # 3 s: the behaviours plan, drive and start reaching
        timestep = env.step(np.zeros(0))
        observations.append(timestep.observation)
        rewards.append(timestep.reward)
    return env, observations, rewards


def test_batched_steps_are_bit_identical_to_composer():
    reference, ref_obs, ref_rewards = _run(composer.Environment)
    batched, obs, rewards = _run(Environment)
    assert batched.batched
    np.testing.assert_array_equal(batched.physics.data.qpos, reference.physics.data.qpos)
    np.testing.assert_array_equal(batched.physics.data.qvel, reference.physics.data.qvel)
    assert batched.physics.data.time == reference.physics.data.time
    assert rewards == ref_rewards
    for mine, theirs in zip(obs, ref_obs, strict=True):
        assert mine.keys() == theirs.keys()
        for key in mine:
            np.testing.assert_array_equal(mine[key], theirs[key])


class _WithSubstepHook(CleanupRescue):
    def before_substep(self, physics, action, random_state):
        self.substeps = getattr(self, "substeps", 0) + 1


def test_a_substep_hook_gets_composers_own_stepping():
    env, _, _ = _run(Environment, _WithSubstepHook, steps=2)
    assert not env.batched
    assert env.task.substeps == 2 * env.task.physics_steps_per_control_step


def test_a_static_model_is_compiled_once_and_episodes_still_reset():
    task = CleanupRescue(CONFIG, 1, 1)
    env = Environment(task, time_limit=1.0, random_state=np.random.RandomState(2),
                      recompile_mjcf_every_episode=False)
    physics = env.physics
    env.reset()
    assert env.physics is physics  # the constructor's compilation serves the first episode
    first = env.physics.data.qpos.copy()
    for _ in range(3):
        env.step(np.zeros(0))
    env.reset()  # a second episode: new placements from the same random_state stream
    assert env.physics.data.time == 0.0
    assert not np.array_equal(env.physics.data.qpos, first)


class _Counted(CleanupRescue):
    """The task with one more observable, counting how often it is computed."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.computed = 0

        def clock(physics):
            self.computed += 1
            return np.array([physics.data.time])

        self._task_observables["clock"] = observable.Generic(clock)
        self._task_observables["clock"].enabled = True


def test_lazy_observations_are_those_of_their_step_and_only_computed_when_read():
    eager, eager_obs, eager_rewards = _run(Environment, steps=8)
    task = _Counted(CONFIG, 2, 2)
    env = Environment(task, time_limit=CONFIG.time_limit_s, random_state=np.random.RandomState(3),
                      strip_singleton_obs_buffer_dim=True, lazy_observations=True)
    env.reset()
    computed = task.computed
    for _ in range(3):
        env.step(np.zeros(0))  # nobody keeps these steps' observations
    assert task.computed == computed
    kept = env.step(np.zeros(0))  # step 4, kept while the environment steps on
    for _ in range(3):
        env.step(np.zeros(0))
    latest = env.step(np.zeros(0))  # step 8
    assert task.computed == computed + 1  # step 4's, computed before step 5 moved the physics
    for mine, theirs in ((kept.observation, eager_obs[4]), (latest.observation, eager_obs[8])):
        assert set(mine) == set(theirs) | {"clock"}
        for key in theirs:
            np.testing.assert_array_equal(mine[key], theirs[key])
    assert task.computed == computed + 2  # and step 8's, when read
    np.testing.assert_array_equal(env.physics.data.qpos, eager.physics.data.qpos)


def test_a_batched_step_raises_on_an_invalid_physics_state_as_composers_does():
    messages = []
    for environment_class in (composer.Environment, Environment):
        task = CleanupRescue(CONFIG, 1, 1)
        env = environment_class(task, time_limit=CONFIG.time_limit_s, random_state=np.random.RandomState(2),
                                raise_exception_on_physics_error=True)
        env.reset()
        env.physics.data.qvel[0] = np.nan  # MuJoCo warns of the bad state (and resets it)
        with pytest.raises(control.PhysicsError) as raised:
            env.step(np.zeros(0))
        messages.append(str(raised.value))
    assert messages[0] == messages[1]


def test_step_refuses_an_action_that_does_not_match_the_spec():
    task = CleanupRescue(CONFIG, 1, 1)
    env = Environment(task, time_limit=CONFIG.time_limit_s, random_state=np.random.RandomState(3),
                      strip_singleton_obs_buffer_dim=True)
    env.reset()
    for bad in (np.zeros(3), None, [np.nan], np.zeros(0, dtype=np.float32), "cleanup"):
        with pytest.raises(UsageError, match="^step\\(\\): the action .* does not match the action spec"):
            env.step(bad)
    assert env.step(np.zeros(0)).mid() and env.step([]).mid()  # what the spec describes still steps


def test_step_refuses_a_non_finite_or_out_of_bounds_action_of_a_real_spec():
    from dm_env import specs

    from sitrobot.tasks.environment import _check_action

    spec = specs.BoundedArray(shape=(2,), dtype=np.float64, minimum=-1.0, maximum=1.0, name="wheels")
    _check_action(spec, np.array([0.5, -1.0]))
    for bad, problem in (([np.nan, 0.0], "not finite"), ([np.inf, 0.0], "not finite"), ([2.0, 0.0], "")):
        with pytest.raises(UsageError, match=f"action spec 'wheels': .*{problem}"):
            _check_action(spec, np.array(bad))
