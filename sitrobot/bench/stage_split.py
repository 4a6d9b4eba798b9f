"""Where raw `mj_step` spends its time in Figure 8 trials: MuJoCo's stage timers on sampled states.

Seeded Figure 8 trials run as an experiment's worker runs them; every `every`-th control step a copy of
MjData is kept. Afterwards each kept state is stepped `steps` times in raw ``mujoco.mj_step`` with
MuJoCo's stage timers on (``mujoco.set_mjcb_time``, a Python callback: it inflates the absolute time
per step, so the figures are shares of a step, not microseconds). The timers are off again before this
returns, so nothing else pays for them.

Shares of a step, the sum of its disjoint stages (position, velocity, actuation, constraint, advance):
- `collision`: broad and narrow phase (`mjTIMER_POS_COLLISION`);
- `constraint_solve`: the constraint solver (`mjTIMER_CONSTRAINT`);
- `rest`: everything else (kinematics, inertia, making the constraints, velocity, actuation, advance).
Beside them, medians over the sampled states of contacts, constraint rows and awake dofs.
"""

from __future__ import annotations

import statistics
import time
from typing import Any

import mujoco
import numpy as np

# The disjoint stages a step is made of (their sum is the step), then the parts of them reported.
_STAGES = ("POSITION", "VELOCITY", "ACTUATION", "CONSTRAINT", "ADVANCE")
_TIMERS = (*_STAGES, "POS_COLLISION", "COL_BROAD", "COL_NARROW")


class _Sampler:
    """A trial recorder keeping a copy of MjData at the first control step and every `every`-th after."""

    renders = False  # the trial runs on the physics-only scene, as an experiment's trials do

    def __init__(self, every: int) -> None:
        self.every = every
        self.count = 0
        self.model: Any = None
        self.states: list[Any] = []

    def capture(self, physics, overlay) -> None:
        del overlay
        self.count += 1
        if self.count % self.every == 1 % self.every:
            self.model = physics.model.ptr
            copy = mujoco.MjData(self.model)
            mujoco.mj_copyData(copy, self.model, physics.data.ptr)
            self.states.append(copy)


def stage_split(k: int = 4, seed: int = 2008, every: int = 25, steps: int = 20,
                time_limit_s: float | None = None) -> dict[str, Any]:
    """Stage shares of raw mj_step over `steps` steps from every `every`-th control step of the first
    `k` Figure 8 trials of `seed`; see the module doc for the figures."""
    from sitrobot.bench.trial_overhead import planned_trials
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    samples: list[tuple[Any, Any]] = []
    for trial in planned_trials(k, seed, time_limit_s):
        sampler = _Sampler(every)
        run_trial(trial.config, trial.seed, sampler)
        samples += [(sampler.model, state) for state in sampler.states]
    timers = {name: int(getattr(mujoco.mjtTimer, f"mjTIMER_{name}")) for name in _TIMERS}
    totals = dict.fromkeys(timers, 0.0)
    contacts, rows, awake = [], [], []
    previous = mujoco.get_mjcb_time()
    mujoco.set_mjcb_time(time.perf_counter)
    try:
        for model, state in samples:
            data = mujoco.MjData(model)
            mujoco.mj_copyData(data, model, state)
            mujoco.mj_step(model, data, steps)
            for name, index in timers.items():
                totals[name] += data.timer[index].duration
            contacts.append(data.ncon)
            rows.append(data.nefc)
            awake.append(data.nv_awake)
    finally:
        mujoco.set_mjcb_time(previous)
    step = sum(totals[name] for name in _STAGES) or 1.0
    collision, solve = totals["POS_COLLISION"] / step, totals["CONSTRAINT"] / step
    return {
        "stage_collision_share": collision,
        "stage_broad_phase_share": totals["COL_BROAD"] / step,
        "stage_narrow_phase_share": totals["COL_NARROW"] / step,
        "stage_constraint_solve_share": solve,
        "stage_rest_share": max(0.0, 1.0 - collision - solve),
        "stage_samples": len(samples),
        "stage_contacts_median": float(np.median(contacts)) if contacts else 0.0,
        "stage_constraint_rows_median": float(statistics.median(rows)) if rows else 0.0,
        "stage_awake_dofs_median": float(statistics.median(awake)) if awake else 0.0,
        "stage_dofs": int(samples[0][0].nv) if samples else 0,
        "stage_geoms": int(samples[0][0].ngeom) if samples else 0,
    }
