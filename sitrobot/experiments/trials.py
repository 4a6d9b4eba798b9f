"""The trials of an experiment: which to run, with which seed, and the JSON record each one leaves.

Trial k of every condition gets the seed ``SeedSequence(seed).spawn(n)[k]`` (a child's seed depends only
on k, never on n or on the worker that runs it), so any number of workers and any backend give the same
results and all conditions see the same random scenes (a paired design, as in the paper, where one
matrix was tested with both situation analysis and the control strategy).
"""

from __future__ import annotations

import math
import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.errors import UsageError

TrialFunction = Callable[[Any, np.random.SeedSequence], dict[str, Any]]

KEY = "condition_name"  # the record key naming the experiment's condition (trial results may use "condition")
MAX_TRIALS = 100_000  # per condition: more only exhausts memory spawning seeds (1e10 hung the command)


@dataclass(frozen=True)
class Trial:
    """One trial to run: which condition, its index k within the condition, its config and seed."""

    condition: str
    index: int
    config: Any
    seed: np.random.SeedSequence

    @property
    def key(self) -> tuple[str, int]:
        """(condition, index): what identifies the trial in results.jsonl."""
        return (self.condition, self.index)


def check_trial_count(n_trials: Any, what: str = "the number of trials") -> int:
    """`n_trials` if it is a whole number within 1..MAX_TRIALS, else UsageError naming `what`."""
    if isinstance(n_trials, bool) or not isinstance(n_trials, int):
        raise UsageError(f"{what} must be a whole number, got {n_trials!r}")
    if not 1 <= n_trials <= MAX_TRIALS:
        raise UsageError(f"{what} must lie within 1..{MAX_TRIALS}, got {n_trials}")
    return n_trials


def check_seed(value: Any, what: str) -> int:
    """A seed for numpy's SeedSequence: a non-negative whole number; refuses the rest naming `what`."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise UsageError(f"{what} must be a non-negative integer, got {value!r}")
    return value


def check_time_limit(value: Any, what: str) -> float:
    """A trial's simulated time limit in [s]: a positive finite number; refuses the rest naming `what` (no
    infinity: a stuck robot would then run forever, and JSON has no infinity for the manifest and results)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value < math.inf:
        raise UsageError(f"{what} must be a positive number of seconds, got {value!r}")
    return float(value)


def plan(conditions: Mapping[str, Any], n_trials: int, seed: int) -> list[Trial]:
    """All trials, interleaved by index (k=0 of every condition first) so a partial run stays balanced."""
    check_trial_count(n_trials)
    if not conditions:
        raise UsageError("an experiment needs at least one condition")
    children = np.random.SeedSequence(seed).spawn(n_trials)
    # a fresh SeedSequence object per trial: spawning from a shared one would advance its counter and make
    # one condition's draws depend on whether another condition ran first in the same process
    return [
        Trial(name, k, config, np.random.SeedSequence(children[k].entropy, spawn_key=children[k].spawn_key))
        for k in range(n_trials)
        for name, config in conditions.items()
    ]


def seed_record(seed: np.random.SeedSequence) -> dict[str, Any]:
    """The seed as JSON: entropy and spawn key reproduce it with SeedSequence(entropy, spawn_key=...)."""
    entropy = seed.entropy
    assert isinstance(entropy, int)  # a trial's seed descends from one integer
    return {"entropy": entropy, "spawn_key": [int(k) for k in seed.spawn_key]}


def _stamp(record: dict[str, Any], trial: Trial) -> dict[str, Any]:
    # the runner's keys (which condition of the experiment, which trial) win over the trial's own
    record.update({KEY: trial.condition, "trial": trial.index, "seed_sequence": seed_record(trial.seed)})
    return record


def error_record(trial: Trial, reason: str, wall_time_s: float = 0.0) -> dict[str, Any]:
    """The record of a trial that could not run: status "error" and why."""
    return _stamp({"status": "error", "reason": reason, "wall_time_s": wall_time_s}, trial)


def execute(trial_fn: TrialFunction, trial: Trial) -> dict[str, Any]:
    """Run one trial in whatever process holds it; its JSON record (never raises Exception).

    The record is the trial's result plus ``condition_name``, ``trial``, ``status`` ("ok" unless the trial
    says otherwise, "error" when it raised), ``wall_time_s`` and ``seed_sequence``.
    """
    start = time.perf_counter()
    try:
        result = trial_fn(trial.config, trial.seed)
    except Exception as error:  # a failed trial is data: record why and let the run go on
        frame = traceback.extract_tb(error.__traceback__)[-1]
        reason = f"{type(error).__name__}: {error} (at {Path(frame.filename).name}:{frame.lineno})"
        return error_record(trial, reason, time.perf_counter() - start)
    record = dict(result)
    record.setdefault("status", "ok")
    record.setdefault("wall_time_s", time.perf_counter() - start)
    return _stamp(record, trial)


def name_lists(config: dict, keys: tuple[str, ...]) -> dict[str, tuple[str, ...]]:
    """The entries of `config` under `keys` that a spec gives as lists of names, as tuples (changed in
    `config` too); UsageError naming the first that is not a list of strings."""
    from sitrobot.errors import UsageError

    for what in keys:
        if what in config:
            value = config[what]
            if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
                raise UsageError(f"{what} must be a list of names, got {value!r}")
            config[what] = tuple(value)
    return {k: config[k] for k in keys if k in config}
