"""`run_trial`: one physical cleanup-and-rescue interaction, from a config and a seed to a JSON result.

The seed fixes everything random in the trial through children of its SeedSequence: child 0 draws
how many victims and hazards are spawned (within the config's ranges), child 1 seeds the environment's
random_state (where they are placed), child 2 a learned robot's posterior samples. The environment is
built here, inside whatever process runs the trial (composer environments cannot be pickled).
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, Any, TextIO

import numpy as np

from sitrobot.tasks.cleanup_rescue.domain import OPERATOR, ROBOT, ROLES
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

if TYPE_CHECKING:
    from sitrobot.behaviours.protocol import Behaviour

# Children of the trial's SeedSequence, by purpose (never reorder: results depend on them).
_COUNTS, _SCENE, _DECISION = 0, 1, 2


def child_seed(seed: np.random.SeedSequence, index: int) -> np.random.SeedSequence:
    """The index-th child of `seed`, without advancing `seed`'s spawn counter (spawn() would)."""
    return np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, index), pool_size=seed.pool_size)


def decision_seed(seed: np.random.SeedSequence) -> np.random.SeedSequence:
    """The seed of a learned robot's posterior samples in the trial of `seed`."""
    return child_seed(seed, _DECISION)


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
):
    """The composer Environment of one trial (and its task): counts and placements from `seed`.
    operator: the console operator of the "web" operators (see CleanupRescue)."""
    from sitrobot.tasks.cleanup_rescue.learned_choice import learned_situation
    from sitrobot.tasks.cleanup_rescue.task import CleanupRescue
    from sitrobot.tasks.environment import Environment

    victims, hazards = draw_counts(config, seed)
    learned = learned_situation(config, decision_seed(seed))
    task = CleanupRescue(config, victims, hazards, stdin=stdin, stdout=stdout, operator=operator,
                         learned=learned)
    random_state = np.random.RandomState(child_seed(seed, _SCENE).generate_state(4))
    env = Environment(
        task, time_limit=config.time_limit_s, random_state=random_state, strip_singleton_obs_buffer_dim=True,
        raise_exception_on_physics_error=True, recompile_mjcf_every_episode=False,
    )
    return env, task


def run_trial(
    config: TrialConfig,
    seed: np.random.SeedSequence | int,
    recorder=None,
    *,
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
    operator=None,
) -> dict[str, Any]:
    """Run one interaction and return the result of `sitrobot trial` (JSON-serialisable).

    recorder: a `sitrobot.render.video.VideoRecorder` (or anything with ``capture(physics, overlay)``),
        called once per control step.
    stdin, stdout: the prompt operator's input and output (default standard input / error).
    operator: for the "web" operators, the person at the console (`sitrobot.console.operator.WebOperator`):
        it answers at the decision point, sees every control step (``capture(physics, task)``) and adds
        ``operator_inputs`` and ``operator_console`` to the result.
    A physically failed trial (an unstable simulation) returns ``status = "failed"`` and its reason.
    """
    from dm_control.rl.control import PhysicsError

    if not isinstance(seed, np.random.SeedSequence):
        seed = np.random.SeedSequence(int(seed))
    start = time.perf_counter()
    env, task = make_environment(config, seed, stdin=stdin, stdout=stdout, operator=operator)
    status, reason = "ok", ""
    try:
        timestep = env.reset()
        _capture(recorder, env.physics, task, operator)
        while not timestep.last():
            timestep = env.step(np.zeros(0))
            _capture(recorder, env.physics, task, operator)
    except PhysicsError as error:
        status, reason = "failed", f"unstable simulation: {error}"
    physics = env.physics
    result = trial_result(config, seed, task, physics)
    result.update(status=status, wall_time_s=time.perf_counter() - start)
    if reason:
        result["reason"] = reason
    if operator is not None:
        result.update(operator.result_fields())
    return result


def trial_result(config: TrialConfig, seed: np.random.SeedSequence, task, physics) -> dict[str, Any]:
    """The JSON result of a finished (or stopped) episode."""
    episode = task.episode
    choice = episode.choice
    decision = choice.decision if choice is not None else None
    outcomes = task.outcomes(physics)
    behaviours = episode.behaviours
    result = {
        "condition": config.condition,
        "strategy": config.strategy,
        "operator_strategy": config.operator,
        "perception": config.perception,
        "seed": _seed_json(seed),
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
        "joint_carry": episode.joint_carry,
        "targets": {name: _name(task.target(name)) for name in ROLES},
        "delivered": task.delivered(physics),
        "arrived": {name: task.arrived(physics, name) for name in ROLES},
        "outcome": {name: outcomes[name] for name in ROLES},
        "failures": task.failures(),
        "behaviours": {name: _summary(behaviours.get(name)) for name in ROLES},
        "sim_time_s": float(physics.data.time),
    }
    result.update(learning_parts(config, task, physics))
    return result


def learning_parts(config: TrialConfig, task, physics) -> dict[str, Any]:
    """What a delivery posterior learns from the trial (`sent_for`: each robot's object, its class,
    whether it arrived), and with a learned situation what the robot believed (`learned`)."""
    from sitrobot.tasks.cleanup_rescue.experience import sent_for

    parts: dict[str, Any] = {"situation": config.situation, "sent_for": sent_for(task, physics)}
    choice = task.episode.choice
    if task.learned is not None and choice is not None and choice.learned is not None:
        parts["learned"] = {"posterior": task.learned.describe(), **_strict_json(choice.learned.to_dict())}
    return parts


def _seed_json(seed: np.random.SeedSequence) -> int | dict[str, Any]:
    """The seed as the result records it: its entropy, with the spawn key when it has one."""
    entropy = seed.entropy
    assert isinstance(entropy, int)  # a trial's seed descends from one integer
    return entropy if not seed.spawn_key else {"entropy": entropy, "spawn_key": list(seed.spawn_key)}


def _name(prop) -> str | None:
    from sitrobot.tasks.cleanup_rescue.task import prop_name

    return None if prop is None else prop_name(prop)


def _summary(behaviour: Behaviour | None) -> dict[str, Any] | None:
    """The behaviour's own JSON summary (object, success, failure, attempts, slip, transitions)."""
    return None if behaviour is None else _strict_json(behaviour.summary())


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
        for name, action in ((ROBOT, choice.robot_action), (OPERATOR, choice.operator_action)):
            behaviour = episode.behaviours.get(name)
            state = behaviour.state if behaviour is not None else ""
            lines[name] = f"{action} ({state})"
        outcomes = task.outcomes(physics)
        lines["outcomes"] = f"robot {outcomes[ROBOT]:g}, operator {outcomes[OPERATOR]:g}"
    return lines


def _fmt(value) -> str:
    return "undefined" if value is None else f"{float(value):.2f}"
