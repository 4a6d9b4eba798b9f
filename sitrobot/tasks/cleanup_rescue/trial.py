"""`run_trial`: one physical cleanup-and-rescue interaction, from a config and a seed to a JSON result.

The seed fixes everything random in the trial through children of its SeedSequence: child 0 draws
how many victims and hazards are spawned (within the config's ranges), child 1 seeds the environment's
random_state (where they are placed), child 2 a learned robot's posterior samples. The environment is
built here, inside whatever process runs the trial (composer environments cannot be pickled).
"""

from __future__ import annotations

import time
from typing import Any, TextIO

import numpy as np

from sitrobot.tasks.cleanup_rescue.domain import OPERATOR, ROBOT
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

# Children of the trial's SeedSequence, by purpose (never reorder: results depend on them).
_COUNTS, _SCENE, _OPERATOR, _DECISION, _RAISED = 0, 1, 2, 3, 4
RAISED_SHARE = 0.5  # in the platform layout, each victim and hazard stands on the platform with this chance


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


def draw_raised(config: TrialConfig, seed: np.random.SeedSequence, victims: int,
                hazards: int) -> tuple[int, int] | None:
    """In the platform layout, (victims, hazards) of the trial's that stand on the platform: each one with
    probability RAISED_SHARE, drawn again until they fit its capacity; None in the open arena."""
    if config.layout != "platform":
        return None
    from sitrobot.world.platform import PLATFORM

    rng = np.random.default_rng(child_seed(seed, _RAISED))
    while True:
        up = int(rng.binomial(victims, RAISED_SHARE)), int(rng.binomial(hazards, RAISED_SHARE))
        if sum(up) <= PLATFORM.capacity:
            return up


def make_environment(
    config: TrialConfig,
    seed: np.random.SeedSequence,
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
    chooser=None,
    operator=None,
    reuse: bool = False,
    lazy_observations: bool = False,
    visuals: bool = True,
):
    """The composer Environment of one trial (and its task): counts and placements from `seed`.

    chooser: both robots' decider (`sitrobot.interaction.choosers`); default the config's strategy and
        operator, the operator seeded by a child of `seed`.
    operator: the console operator of the "web" operators (see CleanupRescue).
    reuse: hand out this process's environment for the config's condition (`environments`: compiled
        once per process, shared by every later call, so use it before asking for the next) rather
        than a new one; both give the same trial.
    lazy_observations: its steps' observations are computed only when read.
    visuals: False: a scene without its draw-only geoms, for runs that render nothing (`trial_environment`).
    """
    from sitrobot.tasks.cleanup_rescue.environments import trial_environment
    from sitrobot.tasks.cleanup_rescue.learned_choice import learned_situation

    victims, hazards = draw_counts(config, seed)
    raised = draw_raised(config, seed, victims, hazards)
    learned = learned_situation(config, decision_seed(seed))
    random_state = np.random.RandomState(child_seed(seed, _SCENE).generate_state(4))
    return trial_environment(config, victims, hazards, random_state, stdin=stdin, stdout=stdout,
                             chooser=chooser, operator_seed=child_seed(seed, _OPERATOR), operator=operator,
                             learned=learned, reuse=reuse, lazy_observations=lazy_observations,
                             visuals=visuals,
                             **({} if raised is None else {"raised": raised}))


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
    visuals: bool | None = None,
) -> dict[str, Any]:
    """Run one interaction and return the result of `sitrobot trial` (JSON-serialisable).

    recorder: a `sitrobot.render.video.VideoRecorder` (or anything with ``capture(physics, overlay)``),
        called once per control step; one that only reads the state sets ``renders = False``.
    stdin, stdout: the prompt operator's input and output (default standard input / error).
    operator: for the "web" operators, the person at the console (`sitrobot.console.operator.WebOperator`):
        it answers at the decision point, sees every control step (``capture(physics, task)``) and adds
        ``operator_inputs`` and ``operator_console`` to the result.
    reuse: run on this process's environment for the condition (`make_environment`), as every trial
        of an experiment in one worker does; False builds a new one. Both give the same result.
    timings: when given, receives ``build_cpu_s``, the CPU time [s] of getting the environment ready
        (`make_environment`), and ``cpu_s``, that of the whole trial (benchmarks: `sitrobot.bench`).
    visuals: whether the scene keeps its draw-only geoms (`make_environment`); default: only when
        something may render it, an operator at the console or a recorder that does not say
        ``renders = False``. Either gives the same trajectory.
    A physically failed trial (an unstable simulation) returns ``status = "failed"`` and its reason.
    """
    from dm_control.rl.control import PhysicsError

    if not isinstance(seed, np.random.SeedSequence):
        seed = np.random.SeedSequence(int(seed))
    start, cpu_start = time.perf_counter(), time.process_time()
    # Nothing here reads the observations (the behaviours read the physics): lazy ones cost nothing.
    if visuals is None:
        visuals = operator is not None or (recorder is not None and getattr(recorder, "renders", True))
    env, task = make_environment(config, seed, stdin=stdin, stdout=stdout, operator=operator, reuse=reuse,
                                 lazy_observations=True, visuals=visuals)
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
    """The JSON result of a finished (or stopped) episode: round 1 at the top level, as the paper's
    single interaction, and every round in `rounds` (`sitrobot.interaction.record`)."""
    from sitrobot.interaction.record import (
        FIRST_ROUND_KEYS,
        OPTIONAL_FIRST_ROUND_KEYS,
        lists_rounds,
        round_record,
        totals,
    )

    episode = task.episode
    records = [state.record or round_record(task, physics, state) for state in episode.rounds]
    first = records[0] if records else round_record(task, physics, _no_round())
    result = {
        "condition": config.condition,
        "strategy": config.strategy,
        "operator_strategy": config.operator,
        "perception": config.perception,
        "seed": _seed_json(seed),
        "victims": task.counts["victim"],
        "hazards": task.counts["hazard"],
        "spawn_clearance_m": episode.clearance_m,
        **{key: first[key] for key in FIRST_ROUND_KEYS},
        **{key: first[key] for key in OPTIONAL_FIRST_ROUND_KEYS if key in first},
        "sim_time_s": float(physics.data.time),
    }
    result.update(learning_parts(config, task, physics))
    if "robots" in config.to_dict():  # robots other than the paper's (whose results stay as they were)
        result["robots"] = list(config.robots)
    if "behaviours" in config.to_dict():
        result["behaviour_names"] = list(config.behaviours)
    if lists_rounds(config):
        result.update(rounds=records, totals=totals(records), ended=episode.ended or "stopped")
    return result


def learning_parts(config: TrialConfig, task, physics) -> dict[str, Any]:
    """What a delivery posterior learns from the trial's first round (`sent_for`: each robot's object,
    its class, whether it arrived), and with a learned situation what the robot believed (`learned`)."""
    from sitrobot.interaction.record import strict_json
    from sitrobot.tasks.cleanup_rescue.experience import sent_for

    first = task.episode.rounds[0] if task.episode.rounds else None
    parts: dict[str, Any] = {"situation": config.situation, "sent_for": sent_for(task, physics, first)}
    choice = first.choice if first is not None else None
    if task.learned is not None and choice is not None and choice.learned is not None:
        parts["learned"] = {"posterior": task.learned.describe(), **strict_json(choice.learned.to_dict())}
    return parts


def _no_round():
    """An empty round, for a result of an episode stopped before its first decision."""
    from sitrobot.interaction.rounds import RoundState

    return RoundState(0, 0.0, {}, {}, None)


def _seed_json(seed: np.random.SeedSequence) -> int | dict[str, Any]:
    """The seed as the result records it: its entropy, with the spawn key when it has one."""
    entropy = seed.entropy
    assert isinstance(entropy, int)  # a trial's seed descends from one integer
    return entropy if not seed.spawn_key else {"entropy": entropy, "spawn_key": list(seed.spawn_key)}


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
    current = episode.current
    if task.config.rounds > 1 and current is not None:
        left = f"{current.perceived['victim']}, {current.perceived['hazard']}"
        lines["round"] = f"{current.number} of {task.config.rounds} (V, H left: {left})"
    choice = episode.choice
    if choice is not None:
        if choice.decision is not None:  # an outside agent's choice has no analysis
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
        if task.config.rounds > 1:
            earlier = [r.record["outcome"] for r in episode.rounds[:-1] if r.record is not None]
            robot = outcomes[ROBOT] + sum(o["robot"] for o in earlier)
            operator = outcomes[OPERATOR] + sum(o["operator"] for o in earlier)
            lines["all rounds"] = f"robot {robot:g}, operator {operator:g}"
    return lines


def _fmt(value) -> str:
    return "undefined" if value is None else f"{float(value):.2f}"
