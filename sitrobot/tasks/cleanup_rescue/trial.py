"""`run_trial`: one physical cleanup-and-rescue interaction, from a config and a seed to a JSON result.

The seed fixes everything random in the trial through two children of its SeedSequence: child 0 draws
how many victims and hazards are spawned (within the config's ranges), child 1 seeds the environment's
random_state (where they are placed). The environment is built here, inside whatever process runs the
trial (composer environments cannot be pickled).
"""

from __future__ import annotations

import math
import time
from typing import Any, TextIO

import numpy as np

from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

# Children of the trial's SeedSequence, by purpose (never reorder: results depend on them).
_COUNTS, _SCENE = 0, 1


def child_seed(seed: np.random.SeedSequence, index: int) -> np.random.SeedSequence:
    """The index-th child of `seed`, without advancing `seed`'s spawn counter (spawn() would)."""
    return np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, index), pool_size=seed.pool_size)


def draw_counts(config: TrialConfig, seed: np.random.SeedSequence) -> tuple[int, int]:
    """(victims, hazards) for this trial, uniform within the config's inclusive ranges."""
    rng = np.random.default_rng(child_seed(seed, _COUNTS))
    victims = int(rng.integers(config.victims[0], config.victims[1] + 1))
    hazards = int(rng.integers(config.hazards[0], config.hazards[1] + 1))
    return victims, hazards


def make_environment(
    config: TrialConfig,
    seed: np.random.SeedSequence,
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
    operator=None,
    reuse: bool = False,
    lazy_observations: bool = False,
):
    """The composer Environment of one trial (and its task): counts and placements from `seed`.
    operator: the console operator of the "web" operators (see CleanupRescue). reuse: hand out this
    process's environment for the config's condition (`environments`: compiled once per process,
    shared by every later call, so use it before asking for the next) rather than a new one; both give
    the same trial. lazy_observations: its steps' observations are computed only when read."""
    from sitrobot.tasks.cleanup_rescue.environments import trial_environment

    victims, hazards = draw_counts(config, seed)
    random_state = np.random.RandomState(child_seed(seed, _SCENE).generate_state(4))
    return trial_environment(config, victims, hazards, random_state, stdin=stdin, stdout=stdout,
                             operator=operator, reuse=reuse, lazy_observations=lazy_observations)


def run_trial(
    config: TrialConfig,
    seed: np.random.SeedSequence | int,
    recorder=None,
    *,
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
    operator=None,
    reuse: bool = True,
    timings: dict[str, float] | None = None,
) -> dict[str, Any]:
    """Run one interaction and return the result of `sitrobot trial` (JSON-serialisable).

    recorder: a `sitrobot.render.video.VideoRecorder` (or anything with ``capture(physics, overlay)``),
        called once per control step.
    stdin, stdout: the prompt operator's input and output (default standard input / error).
    operator: for the "web" operators, the person at the console (`sitrobot.console.operator.WebOperator`):
        it answers at the decision point, sees every control step (``capture(physics, task)``) and adds
        ``operator_inputs`` and ``operator_console`` to the result.
    reuse: run on this process's environment for the condition (`make_environment`), as every trial
        of an experiment in one worker does; False builds a new one. Both give the same result.
    timings: when given, receives ``build_cpu_s``, the CPU time [s] of getting the environment ready
        (`make_environment`), and ``cpu_s``, that of the whole trial (benchmarks: `sitrobot.bench`).
    A physically failed trial (an unstable simulation) returns ``status = "failed"`` and its reason.
    """
    from dm_control.rl.control import PhysicsError

    if not isinstance(seed, np.random.SeedSequence):
        seed = np.random.SeedSequence(int(seed))
    start, cpu_start = time.perf_counter(), time.process_time()
    # Nothing here reads the observations (the behaviours read the physics): lazy ones cost nothing.
    env, task = make_environment(config, seed, stdin=stdin, stdout=stdout, operator=operator, reuse=reuse,
                                 lazy_observations=True)
    build_cpu_s = time.process_time() - cpu_start
    status, reason = "ok", ""
    action = np.zeros(0)
    try:
        # No time step is kept: one still held when the next step is taken gets its observation computed.
        last = env.reset().last()
        _capture(recorder, env.physics, task, operator)
        while not last:
            last = env.step(action).last()
            _capture(recorder, env.physics, task, operator)
    except PhysicsError as error:
        status, reason = "failed", f"unstable simulation: {error}"
    physics = env.physics
    result = trial_result(config, seed, task, physics)
    result.update(status=status, wall_time_s=time.perf_counter() - start)
    if timings is not None:
        timings.update(build_cpu_s=build_cpu_s, cpu_s=time.process_time() - cpu_start)
    if reason:
        result["reason"] = reason
    if operator is not None:
        result.update(operator.result_fields())
    return result


def trial_result(config: TrialConfig, seed: np.random.SeedSequence, task, physics) -> dict[str, Any]:
    """The JSON result of a finished (or stopped) episode."""
    from sitrobot.tasks.cleanup_rescue.task import OPERATOR, ROBOT

    episode = task.episode
    choice = episode.choice
    decision = choice.decision if choice is not None else None
    outcomes = task.outcomes(physics)
    behaviours = episode.behaviours
    return {
        "condition": config.condition,
        "strategy": config.strategy,
        "operator_strategy": config.operator,
        "perception": config.perception,
        "seed": int(seed.entropy) if not seed.spawn_key else {"entropy": int(seed.entropy),
                                                                 "spawn_key": list(seed.spawn_key)},
        "victims": task.counts["victim"],
        "hazards": task.counts["hazard"],
        "spawn_clearance_m": episode.clearance_m,
        "perceived": {"victims": episode.perceived.get("victim"), "hazards": episode.perceived.get("hazard")},
        "matrices": {
            "figure1": choice.matrix.to_dict() if choice else None,
            "effective": decision.effective.tolist() if decision is not None else None,
        },
        "location_tuple": decision.location.to_dict() if decision is not None else None,
        "location": decision.area if decision is not None else None,
        "transformation": decision.transformation if decision is not None else None,
        "robot_action": choice.robot_action if choice else None,
        "operator_action": choice.operator_action if choice else None,
        "joint_carry": bool(
            config.condition == "dependent" and choice and choice.robot_action == choice.operator_action
        ),
        "targets": {
            "robot": _name(task.target(ROBOT)),
            "operator": _name(task.target(OPERATOR)),
        },
        "delivered": task.delivered(physics),
        "arrived": {"robot": task.arrived(physics, ROBOT), "operator": task.arrived(physics, OPERATOR)},
        "outcome": {"robot": outcomes[ROBOT], "operator": outcomes[OPERATOR]},
        "failures": task.failures(),
        "behaviours": {
            "robot": _summary(behaviours.get(ROBOT)),
            "operator": _summary(behaviours.get(OPERATOR)),
        },
        "sim_time_s": float(physics.data.time),
    }


def _name(prop) -> str | None:
    from sitrobot.tasks.cleanup_rescue.task import prop_name

    return None if prop is None else prop_name(prop)


def _summary(behaviour) -> dict[str, Any] | None:
    """The behaviour's own JSON summary (object, success, failure, attempts, slip, transitions)."""
    if behaviour is None or not hasattr(behaviour, "summary"):
        return None
    return _strict_json(behaviour.summary())


def _strict_json(value: Any) -> Any:
    """`value` with NaN and infinities as None (strict JSON has no NaN; e.g. an unfinished time)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _strict_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_strict_json(v) for v in value]
    return value


def _capture(recorder, physics, task, operator=None) -> None:
    if operator is not None:
        operator.capture(physics, task)
    if recorder is not None:
        recorder.capture(physics, overlay_text(task, physics))


def overlay_text(task, physics) -> dict[str, str]:
    """The heads-up lines of a trial video: situation, choices, behaviour states, outcomes so far."""
    from sitrobot.tasks.cleanup_rescue.task import OPERATOR, ROBOT

    episode = task.episode
    lines = {
        "condition": task.config.condition,
        "V, H": f"{task.counts['victim']}, {task.counts['hazard']}",
        "t": f"{physics.data.time:5.1f} s",
    }
    choice = episode.choice
    if choice is not None:
        location = choice.decision.location
        alpha = getattr(location, "alpha_robot", None)
        beta = getattr(location, "beta", None)
        lines["alpha_R, beta"] = f"{_fmt(alpha)}, {_fmt(beta)}"
        lines["area"] = str(choice.decision.area)
        lines["transformation"] = str(choice.decision.transformation)
        roles = (("robot", ROBOT, choice.robot_action), ("operator", OPERATOR, choice.operator_action))
        for key, name, action in roles:
            state = getattr(episode.behaviours.get(name), "state", "")
            lines[key] = f"{action} ({state})"
        outcomes = task.outcomes(physics)
        lines["outcomes"] = f"robot {outcomes[ROBOT]:g}, operator {outcomes[OPERATOR]:g}"
    return lines


def _fmt(value) -> str:
    return "undefined" if value is None else f"{float(value):.2f}"
