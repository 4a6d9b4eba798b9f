"""Trial environments compiled once per process and reused from trial to trial.

Building a trial's environment from its MJCF (PyMJCF parsing 13 model files, writing the scene's XML,
compiling it, composer's setup of the observables) costs ~0.3 s of CPU, a tenth of a whole trial, and
the scene differs between trials only in how many victims and hazards it holds. So each process keeps
one environment per condition's props (light or heavy) and time limit: its scene holds `MAX_PER_KIND`
slots of each category, a trial puts its counts in play and parks the rest (`sitrobot.world.parking`),
the task is set up for the trial (`CleanupRescue.prepare`) and the environment's random state reseeded
from the trial's seed. A composer episode starts from MjData reset to the model's initial state, so a
reused environment steps bit for bit as a new one (tests/test_trajectory_fingerprints.py checks both,
and that the slots out of play change nothing).

The environments are kept per thread: a Dask worker running trials in several threads gives each
thread its own (a MuJoCo scene stepped by two threads at once would mix their trials), and each
thread pays the build once, as a loky worker process does.

A kept environment and what its first trial set up (PyMJCF's element trees, composer's observables,
dm_control's bindings: some 3 x 10^5 objects) live as long as the process. CPython's full garbage
collection walks every one of them each time it runs (0.1-0.2 s of CPU here, every few trials, and up
to 0.5 s in a process holding more). So at an environment's first reuse the process collects its
garbage once and freezes what is left (`gc.freeze`): later full collections walk only what was made
since. `forget` unfreezes it.
"""

from __future__ import annotations

import gc
import threading
from collections import OrderedDict
from typing import Any, TextIO

import numpy as np

from sitrobot.tasks.cleanup_rescue.trial_config import MAX_PER_KIND, TrialConfig

MAX_KEPT = 4  # environments kept per thread (a Figure 8 worker needs two: light and heavy props)

_local = threading.local()


def _kept() -> OrderedDict[tuple[Any, ...], tuple[Any, Any]]:
    """This thread's kept environments, by (props' weight, trial time limit [s])."""
    kept = getattr(_local, "kept", None)
    if kept is None:
        kept = _local.kept = OrderedDict()
    return kept


def trial_environment(
    config: TrialConfig,
    victims: int,
    hazards: int,
    random_state: np.random.RandomState,
    *,
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
    chooser: Any = None,
    operator_seed: np.random.SeedSequence | None = None,
    operator: Any = None,
    learned: Any = None,
    reuse: bool = True,
    lazy_observations: bool = False,
    raised: tuple[int, int] | None = None,
    visuals: bool = True,
) -> tuple[Any, Any]:
    """(environment, task) set up for one trial with `victims` and `hazards` in play, its random state
    a copy of `random_state`'s; chooser, operator_seed, operator, learned as for `CleanupRescue`.

    reuse: take this thread's environment for the config's props and trial time limit (built at
        its first use); False builds a new one (and keeps none).
    lazy_observations: the environment's steps return observations computed only when read
        (`Environment`).
    raised: the platform layout's (victims, hazards) on the platform (`CleanupRescue`).
    visuals: False compiles the scene without its draw-only geoms (`sitrobot.world.physics_only`: the
        same trajectories, cheaper steps, nothing to render); kept True for the camera perception,
        which renders."""
    from sitrobot.tasks.cleanup_rescue.task import CleanupRescue, _weight
    from sitrobot.tasks.environment import Environment

    visuals = bool(visuals) or config.perception == "camera"
    key = (_weight(config), float(config.trial_time_limit_s), tuple(config.robots),
           config.layout, visuals)  # all that is compiled
    kept = _kept()
    found = kept.get(key) if reuse else None
    if found is not None and found[0].closed:  # closed by whoever used it last: build anew
        found = None
    if found is None:
        task = CleanupRescue(config, victims, hazards, stdin=stdin, stdout=stdout, chooser=chooser,
                             operator_seed=operator_seed, operator=operator, learned=learned,
                             slots=MAX_PER_KIND, raised=raised)
        env = Environment(
            task, time_limit=config.trial_time_limit_s, random_state=np.random.RandomState(),
            strip_singleton_obs_buffer_dim=True, raise_exception_on_physics_error=True,
            recompile_mjcf_every_episode=False, visuals=visuals,
        )
        if reuse:
            kept[key] = (env, task)
            while len(kept) > MAX_KEPT:
                kept.popitem(last=False)
    else:
        env, task = found
        kept.move_to_end(key)
        _settle(env)
        task.prepare(config, victims, hazards, stdin=stdin, stdout=stdout, chooser=chooser,
                     operator_seed=operator_seed, operator=operator, learned=learned, raised=raised)
    env.random_state.set_state(random_state.get_state())
    env.lazy_observations = lazy_observations
    return env, task


def _settle(env: Any) -> None:
    """At a kept environment's first reuse: collect the garbage once, then freeze every object left
    (see the module doc), so later full collections skip the long-lived ones."""
    if getattr(env, "_sitrobot_settled", False):
        return
    env._sitrobot_settled = True
    gc.collect()
    gc.freeze()


def forget() -> None:
    """Drop the environments this thread keeps (its next trial builds anew); what was frozen is
    unfrozen, so that the garbage collector can free them."""
    _kept().clear()
    gc.unfreeze()


__all__ = ["trial_environment", "forget", "MAX_KEPT"]
