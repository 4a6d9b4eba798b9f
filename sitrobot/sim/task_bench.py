"""`task_over_raw`: what the CleanupRescue task costs on top of MuJoCo's own stepping.

The task's stepping (composer's environment loop, the behaviours with their planning, navigation and
mink IK, the observables) runs a trial for a stretch of simulated time; then raw ``mujoco.mj_step``
runs the same model from the same start state for the same number of physics steps, fed the controls
the behaviours wrote at each control step (so both do the same physics: the same contacts, the same
sleeping bodies). ``task_over_raw`` is the ratio of the two times (the issue's target: <= 1.3).

Times are this process's CPU time (`time.process_time`), which other processes on a shared machine
disturb far less than wall time; each side's best of `repeats` runs is kept. Wall-time figures are
reported beside them.
"""

from __future__ import annotations

import time
from typing import Any

import mujoco
import numpy as np

from sitrobot.sim.trial import make_environment
from sitrobot.sim.trial_config import TrialConfig


def _one_run(config: TrialConfig, seed: int, sim_seconds: float) -> dict[str, float]:
    env, task = make_environment(config, np.random.SeedSequence(seed))
    timestep = env.reset()
    physics = env.physics
    model, data = physics.model.ptr, physics.data.ptr
    start = mujoco.MjData(model)
    mujoco.mj_copyData(start, model, data)
    substeps = task.physics_steps_per_control_step
    controls = []
    empty = np.zeros(0)
    wall, cpu = time.perf_counter(), time.process_time()
    while not timestep.last() and physics.data.time < sim_seconds:
        timestep = env.step(empty)
        controls.append(physics.data.ctrl.copy())
    task_wall, task_cpu = time.perf_counter() - wall, time.process_time() - cpu
    wall, cpu = time.perf_counter(), time.process_time()
    for ctrl in controls:
        start.ctrl[:] = ctrl
        mujoco.mj_step(model, start, substeps)
    raw_wall, raw_cpu = time.perf_counter() - wall, time.process_time() - cpu
    return {
        "steps": float(len(controls) * substeps),
        "task_wall": task_wall, "task_cpu": task_cpu, "raw_wall": raw_wall, "raw_cpu": raw_cpu,
        "timestep": float(physics.model.opt.timestep),
    }


def task_over_raw(
    sim_seconds: float = 20.0,
    seed: int = 2008,
    condition: str = "independent",
    strategy: str = "situation",
    repeats: int = 2,
) -> dict[str, Any]:
    """Time `sim_seconds` of a trial through the task and through raw mj_step; the figures as a dict."""
    config = TrialConfig(condition=condition, strategy=strategy, time_limit_s=sim_seconds + 1.0)
    runs = [_one_run(config, seed, sim_seconds) for _ in range(max(1, repeats))]
    best = {key: min(run[key] for run in runs) for key in ("task_wall", "task_cpu", "raw_wall", "raw_cpu")}
    steps = runs[0]["steps"]
    return {
        "task_over_raw": best["task_cpu"] / best["raw_cpu"],
        "task_over_raw_wall": best["task_wall"] / best["raw_wall"],
        "task_steps_per_cpu_s": steps / best["task_cpu"],
        "raw_steps_per_cpu_s": steps / best["raw_cpu"],
        "task_sim_time_s": steps * runs[0]["timestep"],
        "task_condition": condition,
    }


def task_figures(args) -> dict[str, Any]:
    """`sitrobot bench physics`'s task figures: `--seconds` of a seeded independent-condition trial."""
    return task_over_raw(sim_seconds=float(args.seconds), seed=int(args.seed))
