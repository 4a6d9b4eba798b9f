"""Push trials: one robot pushes one light prop into its zone (`sitrobot.behaviours.push.Push`), under
physics alone, in a one-robot scene whose prop is placed by the seed.

A trial counts as delivered when the prop lies in the action's zone once the robot is home again (the
task's own test, from where the prop lies), and the behaviour's own `success` is reported beside it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sitrobot.world.arena import GOAL_ZONES, ZONES

KINDS = {"hazard_light": "cleanup", "victim_light": "rescue"}


def push_trial(kind: str, seed: int, limit_s: float = 200.0) -> dict[str, Any]:
    """One push of a `kind` (hazard_light or victim_light) placed from `seed`; its JSON figures."""
    from sitrobot.behaviours import BehaviourContext
    from sitrobot.behaviours.push import Push
    from sitrobot.world.scene import build_scene

    scene = build_scene([kind], robots=("robot",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(seed))
    push = Push(BehaviourContext(scene, physics), "robot", KINDS[kind])
    while not push.done and physics.data.time < limit_s:
        push.step(physics)
        physics.step(25)
    prop = scene.props[0]
    zone = ZONES[GOAL_ZONES[prop.category]]
    return {"kind": kind, "seed": seed, "delivered": bool(zone.contains(prop.position(physics))),
            "success": push.success, "failure_reason": push.failure_reason, "approaches": push.approaches,
            "sim_time_s": round(float(physics.data.time), 2),
            "warnings": int(np.sum(physics.data.warning.number))}


def push_benchmark(kind: str, seeds: list[int]) -> dict[str, Any]:
    """Push trials over `seeds`: the share delivered, the behaviour's own success, the failures."""
    trials = [push_trial(kind, seed) for seed in seeds]
    return {
        "kind": kind, "trials": len(trials),
        "delivered": sum(t["delivered"] for t in trials),
        "behaviour_success": sum(bool(t["success"]) for t in trials),
        "mean_sim_time_s": round(float(np.mean([t["sim_time_s"] for t in trials])), 1),
        "warnings": sum(t["warnings"] for t in trials),
        "failures": [f"seed {t['seed']}: {t['failure_reason']}" for t in trials if not t["success"]],
    }


__all__ = ["KINDS", "push_benchmark", "push_trial"]
