"""`task_over_raw`: what the CleanupRescue task costs on top of MuJoCo's own stepping.

The task's stepping (composer's environment loop, the behaviours with their navigation and mink IK, the
observables) runs one trial for a stretch of simulated time; then raw ``mujoco.mj_step`` runs the same
model from the same start state for the same number of physics steps, fed the same controls the
behaviours wrote at each control step (so both do the same physics: the same contacts, the same
sleeping bodies). The ratio of the two wall times is ``task_over_raw`` (the issue's target: <= 1.3).
"""

from __future__ import annotations

import time
from typing import Any

import mujoco
import numpy as np

from sitrobot.sim.trial import make_environment
from sitrobot.sim.trial_config import TrialConfig


def task_over_raw(
    sim_seconds: float = 20.0,
    seed: int = 2008,
    condition: str = "dependent",
    strategy: str = "situation",
) -> dict[str, Any]:
    """Time `sim_seconds` of a trial through the task and through raw mj_step; the figures as a dict."""
    config = TrialConfig(condition=condition, strategy=strategy, time_limit_s=max(sim_seconds, 1.0) + 1.0)
    env, task = make_environment(config, np.random.SeedSequence(seed))
    timestep = env.reset()
    physics = env.physics
    model, data = physics.model.ptr, physics.data.ptr
    start = mujoco.MjData(model)
    mujoco.mj_copyData(start, model, data)
    substeps = task.physics_steps_per_control_step
    controls = []
    empty = np.zeros(0)
    began = time.perf_counter()
    while not timestep.last() and physics.data.time < sim_seconds:
        timestep = env.step(empty)
        controls.append(physics.data.ctrl.copy())
    task_s = time.perf_counter() - began
    raw = start
    began = time.perf_counter()
    for ctrl in controls:
        raw.ctrl[:] = ctrl
        for _ in range(substeps):
            mujoco.mj_step(model, raw)
    raw_s = time.perf_counter() - began
    steps = len(controls) * substeps
    return {
        "task_over_raw": task_s / raw_s if raw_s > 0 else float("nan"),
        "task_physics_steps": steps,
        "task_sim_time_s": steps * float(physics.model.opt.timestep),
        "task_steps_per_s": steps / task_s if task_s > 0 else float("nan"),
        "raw_steps_per_s": steps / raw_s if raw_s > 0 else float("nan"),
        "task_condition": condition,
        "task_episode_ended": bool(timestep.last()),
    }
