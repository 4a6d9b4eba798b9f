"""`trial_over_raw`: what a whole trial costs on top of MuJoCo's own stepping of its trajectory.

K seeded trials of Figure 8 (the first of each of its four conditions, then the second..., with the
experiment's seed) run as an experiment's worker runs them (`run_trial` on this process's environment
per condition). Each trial runs twice:

1. timed whole, in this process's CPU time: getting the environment ready (`build_s`), the reset
   (spawning, perception, the choice, the behaviours), every control step with the behaviours and
   the observables, and the result;
2. again, the same seed giving the same trajectory, with a recorder that replays it in raw
   ``mujoco.mj_step``: after every control step it takes a copy of MjData made before the step (the
   same model, state, sleeping bodies and warm start), gives it the controls the behaviours wrote,
   and times ``mj_step`` over the control step's physics steps. `replay_exact` says that the raw
   replay reached the trial's state bit for bit at every step (so the raw time is that of the same
   physics), `same_result` that the second run ended as the first.

``trial_over_raw`` is the ratio of the summed CPU times (summed over the K trials). Of the timed
whole runs, the lattice planner's part (`sitrobot.skills.lattice.CLOCK`): ``planner_cpu_s_per_trial``
and ``lattice_plans_per_trial``, and ``planner_share`` of the trials' CPU time. Times are CPU
time of this process (`time.process_time`), which other load on a shared machine tilts much less than
wall time; the two runs of a trial are back to back, in alternating order. Before the timed trials,
each condition's environment is built once (`first_build_s`: what a worker pays once per condition)
and the first trial of each of the four conditions runs untimed (imports and first allocations, also
paid once per worker).
"""

from __future__ import annotations

import statistics
import time
from typing import Any

import mujoco
import numpy as np

INPUTS = ("ctrl", "qfrc_applied", "xfrc_applied", "mocap_pos", "mocap_quat", "eq_active")


class RawReplay:
    """A trial recorder that replays each control step in raw mj_step on a copy of MjData and times it."""

    renders = False  # the trial runs on the physics-only scene, as an experiment's trials do

    def __init__(self) -> None:
        self.raw_cpu_s = 0.0
        self.raw_wall_s = 0.0
        self.steps = 0
        self.exact = True
        self._model: Any = None
        self._shadow: Any = None

    def capture(self, physics, overlay) -> None:
        del overlay
        model, data = physics.model.ptr, physics.data.ptr
        if self._shadow is None or self._model is not model:
            self._model, self._shadow = model, mujoco.MjData(model)
        else:
            shadow = self._shadow
            for name in INPUTS:
                getattr(shadow, name)[...] = getattr(data, name)
            n = int(round((data.time - shadow.time) / model.opt.timestep))
            wall, cpu = time.perf_counter(), time.process_time()
            mujoco.mj_step(model, shadow, n)
            self.raw_cpu_s += time.process_time() - cpu
            self.raw_wall_s += time.perf_counter() - wall
            self.steps += n
            self.exact = self.exact and bool(
                np.array_equal(shadow.qpos, data.qpos) and np.array_equal(shadow.qvel, data.qvel)
                and np.array_equal(shadow.act, data.act)
            )
        mujoco.mj_copyData(self._shadow, model, data)  # the next control step starts where the trial is


def planned_trials(k: int, seed: int, time_limit_s: float | None = None):
    """The first `k` trials of Figure 8's plan (trial 0 of its four conditions, then trial 1, ...)."""
    from sitrobot.experiments.cleanup import figure8_conditions
    from sitrobot.experiments.runner import plan

    extra: dict[str, Any] = {} if time_limit_s is None else {"time_limit_s": float(time_limit_s)}
    return plan(figure8_conditions(**extra), -(-k // 4), seed)[:k]


def trial_over_raw(k: int = 8, seed: int = 2008, time_limit_s: float | None = None) -> dict[str, Any]:
    """Time `k` whole trials and their raw replays; the figures as a dict (see the module doc).
    Both conditions need to be among them: k >= 3."""
    from sitrobot.skills.lattice import CLOCK
    from sitrobot.tasks.cleanup_rescue.environments import forget
    from sitrobot.tasks.cleanup_rescue.trial import make_environment, run_trial

    trials = planned_trials(k, seed, time_limit_s)
    forget()
    first_builds = []
    for condition in ("independent", "dependent"):  # the environments a worker builds once
        trial = next(t for t in trials if t.config.condition == condition)
        cpu = time.process_time()
        make_environment(trial.config, trial.seed, reuse=True, visuals=False)  # as `run_trial` builds it
        first_builds.append(time.process_time() - cpu)
    for trial in trials[:4]:  # and what a worker's first trials import and allocate once
        run_trial(trial.config, trial.seed)
    per: dict[str, dict[str, float]] = {}
    builds, exact, same = [], True, True
    plans, planner_cpu = 0, 0.0
    for index, trial in enumerate(trials):
        timings: dict[str, float] = {}
        replay = RawReplay()
        if index % 2:  # alternate which run comes first: neither gains from the other's warm caches
            again = run_trial(trial.config, trial.seed, replay)
        clock = (CLOCK.plans, CLOCK.cpu_s)
        result = run_trial(trial.config, trial.seed, timings=timings)
        plans, planner_cpu = plans + CLOCK.plans - clock[0], planner_cpu + CLOCK.cpu_s - clock[1]
        if not index % 2:
            again = run_trial(trial.config, trial.seed, replay)
        exact &= replay.exact
        same &= {**result, "wall_time_s": 0} == {**again, "wall_time_s": 0}
        builds.append(timings["build_cpu_s"])
        sums = per.setdefault(trial.config.condition, dict.fromkeys(
            ("trial_cpu", "trial_wall", "raw_cpu", "raw_wall", "sim_s", "steps"), 0.0))
        sums["trial_cpu"] += timings["cpu_s"]
        sums["trial_wall"] += result["wall_time_s"]
        sums["raw_cpu"] += replay.raw_cpu_s
        sums["raw_wall"] += replay.raw_wall_s
        sums["sim_s"] += result["sim_time_s"]
        sums["steps"] += replay.steps
    total = {key: sum(s[key] for s in per.values()) for key in next(iter(per.values()))}
    figures: dict[str, Any] = {
        "trial_over_raw": total["trial_cpu"] / total["raw_cpu"],
        "trial_over_raw_wall": total["trial_wall"] / total["raw_wall"],
        "build_s": statistics.median(builds),
        "first_build_s": statistics.mean(first_builds) if first_builds else 0.0,
        "trial_cpu_s_per_sim_s": total["trial_cpu"] / total["sim_s"],
        "raw_cpu_s_per_sim_s": total["raw_cpu"] / total["sim_s"],
        "trial_sim_time_s": total["sim_s"],
        "trials": len(trials),
        "trial_replay_exact": bool(exact),
        "trial_same_result": bool(same),
        "planner_cpu_s_per_trial": planner_cpu / len(trials),
        "lattice_plans_per_trial": plans / len(trials),
        "planner_share": planner_cpu / total["trial_cpu"],
    }
    for condition, sums in per.items():
        figures[f"trial_over_raw_{condition}"] = sums["trial_cpu"] / sums["raw_cpu"]
    return figures


def trial_figures(args) -> dict[str, Any]:
    """`sitrobot bench physics`'s whole-trial figures: the first `--trials` trials of Figure 8 (its seed
    2008), each cut at `--trial-time-limit` simulated seconds if given."""
    from sitrobot.experiments.cleanup import DEFAULT_SEED

    return trial_over_raw(int(args.trials), DEFAULT_SEED, args.trial_time_limit)
