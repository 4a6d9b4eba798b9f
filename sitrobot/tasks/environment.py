"""A composer Environment that advances a control step's physics in one MuJoCo call when it may.

`composer.Environment.step` runs the physics substeps of a control step one by one in Python, calling
the substep hooks and the observation updater between them; that costs ~15-20 us per substep (25
substeps per 50 ms control step here), about a quarter of what the physics itself costs. When nothing
needs to run between substeps, that is when no task or entity overrides ``before_substep`` /
``after_substep``, no extra substep hooks were added, and every enabled observable is sampled only at
the end of the control step (the default update_interval 1, delay 0, buffer_size 1), the same result
comes from ``physics.step(n)``: one call that runs the identical sequence of mj_step2 / mj_step /
mj_step1, and the observation updater's substep count advances by n - 1 at once, since none of its
observables is scheduled before the last substep (the test suite checks trajectories and
observations are bit-identical). Otherwise, or for
any other configuration, `step` is composer's own.

This relies on composer.Environment's internals (dm_control 1.0.x): `_hooks`, `_observation_updater`,
`_physics`, `_physics_proxy`, `_n_sub_steps`, `_reset_next_step`, `_time_limit`, and the updater's
`_step_counter`; `batched` is False
whenever one of them is missing, and composer's step runs.
"""

from __future__ import annotations

import logging

import dm_env
from dm_control import composer
from dm_control.rl import control

_INTERNALS = ("_hooks", "_observation_updater", "_physics", "_physics_proxy", "_n_sub_steps",
              "_reset_next_step", "_time_limit", "_raise_exception_on_physics_error")


class Environment(composer.Environment):
    """`composer.Environment` with batched substeps where they cannot be told apart (see module doc).

    It also skips the second compilation composer does at the first reset when no task or entity
    overrides ``initialize_episode_mjcf`` (the model cannot have changed since the constructor compiled
    it) and ``recompile_mjcf_every_episode`` is False: building a trial then compiles its scene once.
    """

    def __init__(self, task, *args, **kwargs):
        self.closed = False
        super().__init__(task, *args, **kwargs)
        static = type(task).initialize_episode_mjcf is composer.Task.initialize_episode_mjcf and all(
            type(entity).initialize_episode_mjcf is composer.Entity.initialize_episode_mjcf
            for entity in task.root_entity.iter_entities()
        )
        if static and not getattr(self, "_recompile_mjcf_every_episode", True):
            self._mjcf_never_compiled = False  # composer's constructor compiled this very model

    @property
    def batched(self) -> bool:
        """Whether `step` advances the substeps of a control step in one physics call."""
        if not all(hasattr(self, name) for name in _INTERNALS):
            return False
        if not hasattr(self._observation_updater, "_step_counter"):
            return False
        task = self.task
        for name in ("before_substep", "after_substep"):
            if getattr(type(task), name) is not getattr(composer.Task, name):
                return False
            for entity in task.root_entity.iter_entities():
                if getattr(type(entity), name) is not getattr(composer.Entity, name):
                    return False
            if getattr(self._hooks, f"_{name}").extra_hooks:
                return False
        for observable in task.observables.values():
            if observable.enabled and (
                observable.update_interval not in (1, None) or observable.delay not in (0, None)
                or observable.buffer_size not in (1, None)
            ):
                return False
        return True

    def close(self):
        self.closed = True  # its physics is freed: whoever keeps environments must build anew
        super().close()

    def reset(self):
        timestep = super().reset()
        self._batched = self.batched  # hooks and observables are fixed once the episode is compiled
        return timestep

    def step(self, action):
        if self._reset_next_step or not getattr(self, "_batched", False):
            return super().step(action)
        physics, proxy, updater = self._physics, self._physics_proxy, self._observation_updater
        self._hooks.before_step(proxy, action, self._random_state)
        updater.prepare_for_next_control_step()
        try:
            physics.step(self._n_sub_steps)
            divergent = False
        except control.PhysicsError as error:
            if self._raise_exception_on_physics_error:
                raise
            logging.warning(error)
            divergent = True
        # Nothing is scheduled before the last substep (each observable samples once, at the end of
        # the control step), so the substeps' updates would only count: count them at once.
        updater._step_counter += self._n_sub_steps - 1
        self._hooks.after_step(proxy, self._random_state)
        updater.update()
        if divergent:
            reward, discount, terminating = 0.0, 0.0, True
        else:
            reward = self._task.get_reward(proxy)
            discount = self._task.get_discount(proxy)
            terminating = self._task.should_terminate_episode(proxy) or physics.time() >= self._time_limit
        observation = updater.get_observation()
        if not terminating:
            return dm_env.TimeStep(dm_env.StepType.MID, reward, discount, observation)
        self._reset_next_step = True
        return dm_env.TimeStep(dm_env.StepType.LAST, reward, discount, observation)
