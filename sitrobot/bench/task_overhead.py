"""`task_over_raw`: what the CleanupRescue task costs on top of MuJoCo's own stepping.

A trial runs through the task for a stretch of simulated time, as `run_trial` runs it: on this
process's environment for the condition (compiled once, `make_environment(reuse=True)`), its
observations computed only when read (none are: the behaviours read the physics), no time step held
from one control step to the next. At every control step the state before
the step is copied aside; the task's step is timed (composer's environment step, the behaviours with
their planning, navigation and mink IK, the observables), then raw ``mujoco.mj_step`` is timed from the
copied state for the same number of physics steps with the controls the behaviours just wrote, so both
do the same physics (the same contacts, the same sleeping bodies). ``task_over_raw`` is the ratio of
the summed times (the target: <= 1.15). Timing the two back to back, step by step, in this
process's CPU time (`time.process_time`) keeps other load on a shared machine from tilting the ratio;
the best of `repeats` runs is kept.
"""

from __future__ import annotations

import time
from typing import Any

import mujoco
import numpy as np

from sitrobot.tasks.cleanup_rescue.trial import make_environment
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig


def _one_run(config: TrialConfig, seed: int, sim_seconds: float) -> dict[str, float]:
    # the scene an experiment's trial runs on: compiled without its draw-only geoms
    env, task = make_environment(config, np.random.SeedSequence(seed), reuse=True, lazy_observations=True,
                                 visuals=False)
    last = env.reset().last()
    physics = env.physics
    model, data = physics.model.ptr, physics.data.ptr
    shadow = mujoco.MjData(model)
    substeps = task.physics_steps_per_control_step
    empty = np.zeros(0)
    task_cpu = raw_cpu = task_wall = raw_wall = 0.0
    steps = 0
    while not last and physics.data.time < sim_seconds:
        mujoco.mj_copyData(shadow, model, data)
        wall, cpu = time.perf_counter(), time.process_time()
        last = env.step(empty).last()  # the time step is not kept: its lazy observation is never computed
        task_wall += time.perf_counter() - wall
        task_cpu += time.process_time() - cpu
        shadow.ctrl[:] = data.ctrl
        wall, cpu = time.perf_counter(), time.process_time()
        mujoco.mj_step(model, shadow, substeps)
        raw_wall += time.perf_counter() - wall
        raw_cpu += time.process_time() - cpu
        steps += substeps
    return {
        "steps": float(steps), "task_wall": task_wall, "task_cpu": task_cpu, "raw_wall": raw_wall,
        "raw_cpu": raw_cpu, "timestep": float(physics.model.opt.timestep),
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
    best = min(runs, key=lambda run: run["task_cpu"] / run["raw_cpu"])
    steps = best["steps"]
    return {
        "task_over_raw": best["task_cpu"] / best["raw_cpu"],
        "task_over_raw_wall": best["task_wall"] / best["raw_wall"],
        "task_steps_per_cpu_s": steps / best["task_cpu"],
        "raw_steps_per_cpu_s": steps / best["raw_cpu"],
        "task_sim_time_s": steps * runs[0]["timestep"],
        "task_condition": condition,
    }


def task_figures(args) -> dict[str, Any]:
    """`sitrobot bench physics`'s task figures: `--seconds` of a seeded trial in each condition (the
    dependent one runs joint carries); `task_over_raw` is the larger of the two."""
    figures: dict[str, Any] = {}
    for condition in ("independent", "dependent"):
        result = task_over_raw(sim_seconds=float(args.seconds), seed=int(args.seed), condition=condition)
        figures[f"task_over_raw_{condition}"] = result["task_over_raw"]
        figures[f"task_over_raw_wall_{condition}"] = result["task_over_raw_wall"]
        figures[f"task_steps_per_cpu_s_{condition}"] = result["task_steps_per_cpu_s"]
        figures[f"raw_steps_per_cpu_s_{condition}"] = result["raw_steps_per_cpu_s"]
        figures[f"task_sim_time_s_{condition}"] = result["task_sim_time_s"]
    figures["task_over_raw"] = max(figures["task_over_raw_independent"], figures["task_over_raw_dependent"])
    return figures
