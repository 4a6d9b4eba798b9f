"""A robot base's footprint, read from the model compiled into the scene for that robot.

The footprint is the rectangle the planner tests by the robot's true shape where its bounding disc is too
coarse (`GridPlanner.footprint_occupancy`: the joint carry's formation, a carry leg's start, a push's
stand-off): half the base's length along its x axis and half its width along y, about the base origin.
It bounds the chassis box and the tyres, each wheel's widest cylinder, as the compiled model places them
(`geom_aabb` turned by the geom's and its bodies' frames). The arm is left out: it folds over the chassis
when the robot drives empty, and a carry adds its prop to the footprint itself. So are the wheels'
collision spheres, a contact shape of the tyre's radius that stands 6 cm proud of the tyre's face.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from sitrobot.errors import SitrobotError


def base_footprint_half_m(model: mujoco.MjModel, base_body: int, chassis_geom: int,
                          wheel_bodies: Sequence[int]) -> tuple[float, float]:
    """(half length [m], half width [m]) of the rectangle about the base origin, in the base's frame,
    that bounds the chassis geom and each wheel body's tyre (its cylinder of the largest radius).

    model: the compiled model (a scene's or a robot's own); base_body, chassis_geom, wheel_bodies: ids in
    it. SitrobotError if a wheel has no cylinder, or a part does not hang below the base body.
    """
    parts = [chassis_geom] + [_tyre(model, body) for body in wheel_bodies]
    half_length = half_width = 0.0
    for geom in parts:
        centre, half = _extent_in_base(model, base_body, geom)
        half_length = max(half_length, abs(float(centre[0])) + float(half[0]))
        half_width = max(half_width, abs(float(centre[1])) + float(half[1]))
    return half_length, half_width


def _tyre(model: mujoco.MjModel, body: int) -> int:
    """The wheel body's cylinder of the largest radius (a hub is narrower, its collision shape a sphere)."""
    cylinders = [g for g in range(model.ngeom)
                 if model.geom_bodyid[g] == body and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER]
    if not cylinders:
        raise SitrobotError(f"wheel body {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body)!r} "
                            f"has no cylinder to take as its tyre")
    return max(cylinders, key=lambda g: float(model.geom_size[g, 0]))


def _extent_in_base(model: mujoco.MjModel, base_body: int, geom: int) -> tuple[np.ndarray, np.ndarray]:
    """The geom's axis-aligned box in the base body's frame at the model's reference pose: (centre, half
    sizes) [m]."""
    position = np.array(model.geom_pos[geom], dtype=float)
    rotation = _matrix(model.geom_quat[geom])
    body = int(model.geom_bodyid[geom])
    while body != base_body:
        if body == 0:
            raise SitrobotError(f"geom {geom} does not hang below the base body {base_body}")
        frame = _matrix(model.body_quat[body])
        position = np.array(model.body_pos[body], dtype=float) + frame @ position
        rotation = frame @ rotation
        body = int(model.body_parentid[body])
    aabb = np.asarray(model.geom_aabb[geom], dtype=float)  # centre (3) and half sizes (3), geom frame
    return position + rotation @ aabb[:3], np.abs(rotation) @ aabb[3:]


def _matrix(quat: np.ndarray) -> np.ndarray:
    out = np.zeros(9)
    mujoco.mju_quat2Mat(out, np.asarray(quat, dtype=float))
    return out.reshape(3, 3)


__all__ = ["base_footprint_half_m"]
