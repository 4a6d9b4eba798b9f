"""`rescue_one`: one robot, a few light victims; it brings the nearest one to triage. The worked example
of a task (docs/extending.md), registered in `sitrobot.tasks.registry` and run by name:

    sitrobot task rescue_one --seed 3 --video rescue.mp4
    sitrobot run tasks/rescue_one.toml             # the job kind "task": streamed, resumable trials

It is built only on what every task shares: the world (a scene with its one role, the spawn zone, the
clocks), a behaviour chosen by name (`sitrobot.behaviours.registry`: `pick_carry` by default, or `push`),
a dm_control composer Task, and the shared runner through `sitrobot.tasks.jobs`.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from dm_control import composer
from dm_env import specs

from sitrobot.errors import UsageError
from sitrobot.world.arena import GOAL_ZONES, SPAWN_ZONE, zone_of
from sitrobot.world.scene import build_scene
from sitrobot.world.timing import CONTROL_TIMESTEP_S, PHYSICS_TIMESTEP_S

NAME = "rescue_one"
ROLES = ("robot",)  # its one robot, by name in the scene and in the result
ERRANDS = {"rescue": "victim"}  # its one action fetches a victim (to its goal zone, triage)
MAX_VICTIMS = 6


def check(params: dict[str, Any]) -> dict[str, Any]:
    """The parameters with their defaults (`victims`, `behaviour`, `robot`, `time_limit_s`), checked."""
    from sitrobot.behaviours.registry import behaviour_factory
    from sitrobot.errors import SitrobotError
    from sitrobot.tasks.registry import task_spec
    from sitrobot.world.robots import robot_spec

    defaults = dict(task_spec(NAME).defaults)
    unknown = set(params) - set(defaults)
    if unknown:
        raise UsageError(f"task {NAME!r}: unknown parameter(s) {sorted(unknown)}; "
                         f"known: {', '.join(defaults)}")
    merged = {**defaults, **params}
    victims = merged["victims"]
    if isinstance(victims, bool) or not isinstance(victims, int) or not 1 <= victims <= MAX_VICTIMS:
        raise UsageError(f"task {NAME!r}: victims must be a whole number within 1..{MAX_VICTIMS}, "
                         f"got {victims!r}")
    limit = merged["time_limit_s"]
    if isinstance(limit, bool) or not isinstance(limit, (int, float)) or not 0 < limit < 3600:
        raise UsageError(f"task {NAME!r}: time_limit_s must be a number of seconds in (0, 3600), "
                         f"got {limit!r}")
    try:
        behaviour_factory(merged["behaviour"])
        robot_spec(merged["robot"])
    except SitrobotError as error:
        raise UsageError(f"task {NAME!r}: {error}") from None
    return merged


class RescueOne(composer.Task):
    """One episode: the victims spawned in the disaster area, the robot at home; its behaviour brings the
    nearest victim to triage and returns; the episode ends when it is done (or at the time limit)."""

    def __init__(self, params: dict[str, Any]):
        self.params = params
        self.scene = build_scene({"victim_light": params["victims"]}, robots=ROLES, spawn_zone=SPAWN_ZONE,
                                 models=(params["robot"],))
        self.set_timesteps(control_timestep=CONTROL_TIMESTEP_S, physics_timestep=PHYSICS_TIMESTEP_S)
        self.behaviour: Any = None

    @property
    def root_entity(self):
        return self.scene.arena

    def action_spec(self, physics):
        del physics
        return specs.BoundedArray(shape=(0,), dtype=np.float64, minimum=(), maximum=(), name="none")

    def initialize_episode(self, physics, random_state):
        from sitrobot.behaviours import BehaviourContext, make_behaviours

        self.scene.reset(physics, random_state)
        context = BehaviourContext(self.scene, physics, errands=ERRANDS, goal_zones=GOAL_ZONES)
        named = {ROLES[0]: self.params["behaviour"]}
        (self.behaviour,) = make_behaviours(context, {ROLES[0]: "rescue"}, named)

    def before_step(self, physics, action, random_state):
        del action, random_state
        self.behaviour.step(physics)

    def should_terminate_episode(self, physics):
        del physics
        return bool(self.behaviour is not None and self.behaviour.done)

    def get_reward(self, physics):
        del physics
        return 0.0

    def delivered(self, physics) -> int:
        """Victims lying in their goal zone (triage) now."""
        return sum(zone_of(p.position(physics)) == GOAL_ZONES["victim"] for p in self.scene.props)


def run_trial(params: dict[str, Any], seed: np.random.SeedSequence | int, recorder=None) -> dict[str, Any]:
    """One episode from `seed` (child 0 places the victims); the JSON result. `recorder`: a
    `VideoRecorder` captured once per control step."""
    from dm_control.rl.control import PhysicsError

    params = check(dict(params))
    if not isinstance(seed, np.random.SeedSequence):
        seed = np.random.SeedSequence(int(seed))
    start = time.perf_counter()
    placements = np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, 0))
    task = RescueOne(params)
    env = composer.Environment(task, time_limit=float(params["time_limit_s"]),
                               random_state=np.random.RandomState(placements.generate_state(4)),
                               strip_singleton_obs_buffer_dim=True, raise_exception_on_physics_error=True)
    status, reason = "ok", ""
    try:
        timestep = env.reset()
        _capture(recorder, env.physics, task)
        while not timestep.last():
            timestep = env.step(np.zeros(0))
            _capture(recorder, env.physics, task)
    except PhysicsError as error:
        status, reason = "failed", f"unstable simulation: {error}"
    physics = env.physics
    summary = task.behaviour.summary()
    target = next((p for p in task.scene.props if p.mjcf_model.model == task.behaviour.object_name), None)
    result = {
        "task": NAME, "params": params, "seed": {"entropy": seed.entropy, "spawn_key": list(seed.spawn_key)},
        "victims": params["victims"], "delivered": task.delivered(physics),
        "arrived": target is not None and zone_of(target.position(physics)) == GOAL_ZONES["victim"],
        "behaviour": summary, "sim_time_s": float(physics.data.time), "status": status,
        "wall_time_s": time.perf_counter() - start,
    }
    if reason:
        result["reason"] = reason
    return result


def describe(result: dict[str, Any]) -> str:
    """One trial's result in a line for people."""
    behaviour = result.get("behaviour", {})
    return (f"status {result.get('status')}; delivered {result.get('delivered')}; behaviour "
            f"{behaviour.get('behaviour')} success {behaviour.get('success')} "
            f"{behaviour.get('failure_reason') or ''}").rstrip()


def totals(records: list[dict[str, Any]]) -> dict[str, int]:
    """Victims delivered to triage, summed over the trials."""
    return {"delivered": sum(int(r["delivered"]) for r in records)}


def _capture(recorder, physics, task: RescueOne) -> None:
    if recorder is not None:
        state = task.behaviour.state if task.behaviour is not None else "-"
        recorder.capture(physics, {"task": NAME, "behaviour": task.params["behaviour"], "state": state})


__all__ = ["NAME", "RescueOne", "check", "describe", "run_trial", "totals"]
