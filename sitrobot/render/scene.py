"""The render benchmark's scene: the cleanup-and-rescue arena with both robots and its props.

Built with MuJoCo's MjSpec from the committed models (models/arena, models/wheeled_manipulator,
models/victim, models/hazard): the arena, two robots at their start poses, and victims and hazards laid
out in the disaster zone, so what is drawn matches a trial's scene. `drive(physics, t)` turns the
robots' wheels so frames change from one to the next.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

MODELS = Path(__file__).resolve().parents[2] / "models"


def _attach(spec: Any, path: Path, prefix: str, pos: tuple[float, float, float], yaw: float = 0.0) -> None:
    import mujoco

    child = mujoco.MjSpec.from_file(str(path))
    frame = spec.worldbody.add_frame(pos=list(pos), quat=[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)])
    frame.attach_body(child.worldbody.first_body(), prefix, "")


def arena_scene(victims: int = 4, hazards: int = 4, seed: int = 0):
    """A dm_control Physics of the arena with two robots, `victims` victims and `hazards` hazards.

    The props are placed on a jittered grid in the disaster zone (seeded by `seed`).
    """
    import mujoco
    from dm_control.mujoco import Physics, wrapper

    spec = mujoco.MjSpec.from_file(str(MODELS / "arena" / "arena.xml"))
    robot = MODELS / "wheeled_manipulator" / "wheeled_manipulator.xml"
    _attach(spec, robot, "robot/", (-3.9, -2.9, 0.0), yaw=np.pi / 2)
    _attach(spec, robot, "operator/", (-3.9, -2.1, 0.0), yaw=np.pi / 2)
    rng = np.random.default_rng(np.random.SeedSequence(seed))
    slots = [(x, y) for y in (0.0, 1.2, 2.2) for x in (-2.0, -0.8, 0.4, 1.6)]
    order = rng.permutation(len(slots))
    props = [("victim", "victim_light.xml")] * victims + [("hazard", "hazard_light.xml")] * hazards
    for k, (kind, file) in enumerate(props[: len(slots)]):
        x, y = slots[order[k]]
        jitter = rng.uniform(-0.15, 0.15, size=2)
        _attach(spec, MODELS / kind / file, f"{kind}_{k}/", (x + jitter[0], y + jitter[1], 0.0),
                yaw=float(rng.uniform(0, np.pi)))
    return Physics.from_model(wrapper.MjModel(spec.compile()))


def drive(physics: Any, time: float) -> None:
    """Set both robots' wheel speeds for simulated `time` [s]: forward, curving, so the view changes."""
    model = physics.model
    for prefix, turn in (("robot/", 0.6), ("operator/", -0.4)):
        left = model.name2id(f"{prefix}left_wheel", "actuator")
        right = model.name2id(f"{prefix}right_wheel", "actuator")
        base = 5.0
        swing = turn * np.sin(0.5 * time)
        physics.data.ctrl[left] = base * (1 - swing)
        physics.data.ctrl[right] = base * (1 + swing)
