"""A composer Environment that advances a control step's physics in one MuJoCo call when it may.

`composer.Environment.step` runs the physics substeps of a control step one by one in Python, calling
the substep hooks and the observation updater between them; that costs ~15-20 us per substep (25
substeps per 50 ms control step here), about a quarter of what the physics itself costs. When nothing
needs to run between substeps, that is when no task or entity overrides ``before_substep`` /
``after_substep``, no extra substep hooks were added, and every enabled observable is sampled only at
the end of the control step (the default update_interval 1, delay 0, buffer_size 1), the same result
comes from the identical sequence of mj_step2 / mj_step(n - 1) / mj_step1 that ``physics.step(n)``
runs, called here on the raw MuJoCo structs (dm_control's wrapper and its check for warnings cost
~30 us a control step), and the observation updater's substep count advances by n - 1 at once, since
none of its observables is scheduled before the last substep (the test suite checks trajectories and
observations are bit-identical). Otherwise, or for any other configuration, `step` is composer's own.

With ``lazy_observations`` a batched step returns a `LazyObservation`, computed when first read: a
trial that reads none of its observations (the cleanup-and-rescue trials drive their robots from
the physics) then never pays for them.

This relies on composer.Environment's internals (dm_control 1.0.x): `_hooks`, `_observation_updater`,
`_physics`, `_physics_proxy`, `_n_sub_steps`, `_reset_next_step`, `_time_limit`, and the updater's
`_step_counter`; `batched` is False
whenever one of them is missing, and composer's step runs. With ``visuals=False`` its compilation
(`_recompile_physics`) goes through `sitrobot.world.physics_only`, and needs `_task` and `_legacy_step`.
"""

from __future__ import annotations

import logging
import weakref
from collections.abc import Callable, Iterator, Mapping
from typing import Any

import dm_env
import mujoco
import numpy as np
from dm_control import composer
from dm_control.rl import control

from sitrobot.errors import UsageError
from sitrobot.world.physics_only import compile_physics

_INTERNALS = ("_hooks", "_observation_updater", "_physics", "_physics_proxy", "_n_sub_steps",
              "_reset_next_step", "_time_limit", "_raise_exception_on_physics_error")


class Environment(composer.Environment):
    """`composer.Environment` with batched substeps where they cannot be told apart (see module doc).

    It also skips the second compilation composer does at the first reset when no task or entity
    overrides ``initialize_episode_mjcf`` (the model cannot have changed since the constructor compiled
    it) and ``recompile_mjcf_every_episode`` is False: building a trial then compiles its scene once.
    `step` refuses (UsageError, a ValueError) an action whose shape, dtype, finiteness or bounds do not
    match the action spec, where composer would pass it on unchecked.

    lazy_observations: batched steps return observations computed when read (`LazyObservation`);
        the observables must then be pure functions of the physics. An attribute: may be changed
        between steps.
    visuals: False compiles the task's model without the geoms that only draw
        (`sitrobot.world.physics_only`): the same trajectories, cheaper steps, nothing to render.
    """

    def __init__(self, task, *args, lazy_observations: bool = False, visuals: bool = True, **kwargs):
        self.closed = False
        self.lazy_observations = lazy_observations
        self.visuals = bool(visuals)  # read by `_recompile_physics`, which composer's constructor calls
        self._held: weakref.ref | None = None
        super().__init__(task, *args, **kwargs)
        static = type(task).initialize_episode_mjcf is composer.Task.initialize_episode_mjcf and all(
            type(entity).initialize_episode_mjcf is composer.Entity.initialize_episode_mjcf
            for entity in task.root_entity.iter_entities()
        )
        if static and not getattr(self, "_recompile_mjcf_every_episode", True):
            self._mjcf_never_compiled = False  # composer's constructor compiled this very model

    def _recompile_physics(self):
        """composer's `_recompile_physics`; without `visuals`, the same from a model without its
        draw-only geoms (`compile_physics`)."""
        if self.visuals:
            return super()._recompile_physics()
        physics = getattr(self, "_physics", None)
        if physics:
            physics.free()
        self._physics = compile_physics(self._task.root_entity.mjcf_model, visuals=False)
        self._physics.legacy_step = self._legacy_step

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

    _reset_next_step: bool  # composer.Environment's own flag (set by its reset and step)

    def close(self):
        self.closed = True  # its physics is freed: whoever keeps environments must build anew
        super().close()

    def reset(self):
        self._observe_held()
        timestep = super().reset()
        self._batched = self.batched  # hooks and observables are fixed once the episode is compiled
        self._checked_spec = self.action_spec()  # so is the action spec (building it costs ~40 us)
        # the raw MuJoCo structs behind the physics: the same until the model is compiled again (reset)
        self._stepper = _Stepper(self._physics)
        return timestep

    def step(self, action):
        spec = getattr(self, "_checked_spec", None) if not self._reset_next_step else None
        _check_action(spec if spec is not None else self.action_spec(), action)
        self._observe_held()
        if self._reset_next_step or not getattr(self, "_batched", False):
            return super().step(action)
        proxy, updater = self._physics_proxy, self._observation_updater
        n = self._n_sub_steps
        self._hooks.before_step(proxy, action, self._random_state)
        try:
            self._stepper.step(n)
            divergent = False
        except control.PhysicsError as error:
            if self._raise_exception_on_physics_error:
                raise
            logging.warning(error)
            divergent = True
        self._hooks.after_step(proxy, self._random_state)
        updater._step_counter += n  # the control step's substeps, unsampled: `_observe` samples its end
        if self.lazy_observations:
            observation: Any = LazyObservation(self._observe)
            self._held = weakref.ref(observation)
        else:
            observation = self._observe()
        if divergent:
            reward, discount, terminating = 0.0, 0.0, True
        else:
            reward = self._task.get_reward(proxy)
            discount = self._task.get_discount(proxy)
            # (the raw MjData's time: `physics.time()` through dm_control's wrapper costs ~1 us)
            terminating = (self._task.should_terminate_episode(proxy)
                           or self._stepper.data.time >= self._time_limit)
        if not terminating:
            return dm_env.TimeStep(dm_env.StepType.MID, reward, discount, observation)
        self._reset_next_step = True
        return dm_env.TimeStep(dm_env.StepType.LAST, reward, discount, observation)

    def _observe(self) -> dict:
        """The observation at the end of the control step just taken (updater counter at its end)."""
        updater = self._observation_updater
        # Nothing is scheduled before the last substep (each observable samples once, at the end of
        # the control step), so the substeps' updates would only count: count them at once.
        updater._step_counter -= self._n_sub_steps
        updater.prepare_for_next_control_step()
        updater._step_counter += self._n_sub_steps - 1
        updater.update()
        return updater.get_observation()

    def _observe_held(self) -> None:
        """Compute the last lazy observation now if anyone still holds it: the physics is about to move."""
        held = self._held() if self._held is not None else None
        self._held = None
        if held is not None:
            held.materialise()


class _Stepper:
    """``physics.step(n)`` as dm_control's legacy stepping runs it (mj_step2, n - 1 mj_step, mj_step1,
    so that positions, velocities and sensors match the new state) on the raw MuJoCo structs, with
    its check for new MuJoCo warnings (a PhysicsError, unless inside the physics'
    ``suppress_physics_errors``) done on a view of the warning counters: dm_control's wrapper and its
    checking context cost ~30 us a control step, ~2 % of the physics here."""

    def __init__(self, physics) -> None:
        self.physics = physics
        self.model, self.data = physics.model.ptr, physics.data.ptr
        self.rk4 = self.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
        self.warnings = physics.data.warning.number  # a view: it follows the counters as MuJoCo steps

    def step(self, n: int) -> None:
        model, data, warnings = self.model, self.data, self.warnings
        # the counters only grow: any change is a new warning (comparing bytes costs ~0.3 us, a numpy
        # comparison of the strided view ~2 us)
        before = warnings.tobytes()
        if self.rk4:
            mujoco.mj_step(model, data, n)
        else:
            mujoco.mj_step2(model, data)
            if n > 1:
                mujoco.mj_step(model, data, n - 1)
        mujoco.mj_step1(model, data)
        if warnings.tobytes() != before:
            grown = warnings > np.frombuffer(before, dtype=warnings.dtype)
            names = [name for name, new in zip(mujoco.mjtWarning.__members__, grown, strict=False) if new]
            message = f"Physics state is invalid. Warning(s) raised: {', '.join(names)}"
            if getattr(self.physics, "_warnings_cause_exception", True):
                raise control.PhysicsError(message)
            logging.warning(message)


class LazyObservation(Mapping):
    """One control step's observation (a read-only mapping), computed from the physics when first
    read. Computing it reads the physics as it is then: the environment computes it before it steps
    or resets again if anyone still holds it (a weak reference tells), so it is the state at the end
    of its step unless the physics was changed by hand in between; one nobody holds is never
    computed. The observables must be pure functions of the physics."""

    __slots__ = ("_compute", "_values", "__weakref__")

    def __init__(self, compute: Callable[[], dict]):
        self._compute: Callable[[], dict] | None = compute
        self._values: dict | None = None

    def materialise(self) -> None:
        """Compute the observation now (if it is not yet)."""
        self._get()

    def _get(self) -> dict:
        if self._values is None:
            assert self._compute is not None
            self._values, self._compute = self._compute(), None
        return self._values

    def __getitem__(self, key):
        return self._get()[key]

    def __iter__(self) -> Iterator:
        return iter(self._get())

    def __len__(self) -> int:
        return len(self._get())

    def __repr__(self) -> str:
        return f"LazyObservation({self._get()!r})"


def _check_action(spec, action) -> None:
    """Refuse an action that does not match `spec` (composer passes any value on unchecked)."""
    if (type(action) is np.ndarray and not action.size and action.shape == spec.shape
            and action.dtype == spec.dtype):
        return  # the task with no action (the cleanup-and-rescue trials): nothing to bound
    value = np.asarray(action)
    problem = None
    if value.shape != spec.shape or value.dtype != spec.dtype:
        problem = f"shape {value.shape} and dtype {value.dtype}, the spec wants {spec.shape} and {spec.dtype}"
    elif value.size:
        if value.dtype.kind in "fc" and not np.isfinite(value).all():
            problem = "it is not finite"
        else:
            try:
                spec.validate(value)  # bounds
            except ValueError as error:
                problem = str(error)
    if problem is not None:
        raise UsageError(f"step(): the action {action!r} does not match the action spec {spec.name!r}: "
                         f"{problem}")
