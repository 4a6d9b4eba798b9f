"""How high a robot's top grasp reaches, measured on its own compiled model with the behaviours' IK.

A top grasp approaches straight down with the fingers closing across the base's y axis (as the
behaviours grasp a handle); a point (distance ahead of the base origin, height above the floor) counts as
reached when mink's IK, solved to convergence on the robot's model as built
(`sitrobot.adapters.robot_io.arm_model`: a variant's edits included), puts the grasp site there
within 1 mm and 0.01 rad. `handle_ceiling_m` is the highest handle a robot parked `distance_m` from it
can take: the handle and the pre-grasp pose `above_m` over it both reached. A behaviour that checks it
skips what its robot cannot take instead of trying (the unequal-robots variant, docs/symmetry.md).
"""

from __future__ import annotations

import numpy as np

from sitrobot.adapters.robot_io import arm_model
from sitrobot.skills.ik import ArmIK

TOP_GRASP_IN_BASE = np.diag([-1.0, 1.0, -1.0])  # approach -z_base, fingers closing along y_base
POSITION_TOLERANCE_M = 1e-3
ROTATION_TOLERANCE_RAD = 1e-2
STEP_M = 0.005  # the ceiling is found to this resolution [m]
_CEILINGS: dict[tuple[object, float, float], float] = {}


def reach_ik(robot) -> ArmIK:
    """An IK solved to convergence on `robot`'s (a WheeledManipulator entity's) robot-only model."""
    spec = robot.spec
    return ArmIK(arm_model(robot), spec.grasp_site, spec.arm_joints, spec.base_body,
                 posture=spec.ik_posture, posture_cost=1e-8, max_iterations=300, tol_m=1e-5, tol_rad=1e-4,
                 warm_start=False)


def reaches(ik: ArmIK, spec, distance_m: float, height_m: float) -> bool:
    """Whether a top grasp at (distance_m ahead, 0, height_m) [m] in the base frame is reached."""
    target = np.eye(4)
    target[:3, :3] = TOP_GRASP_IN_BASE
    target[:3, 3] = (distance_m, 0.0, height_m)
    result = ik.solve(np.array(spec.ik_posture), target, np.eye(4))
    return bool(result.position_error_m < POSITION_TOLERANCE_M
                and result.rotation_error_rad < ROTATION_TOLERANCE_RAD)


def handle_ceiling_m(robot, distance_m: float, above_m: float, top_m: float = 1.5) -> float:
    """[m] the highest handle (to STEP_M) that `robot` parked `distance_m` [m] from it reaches together
    with the pre-grasp pose `above_m` [m] over it; -inf where none is. Bisection on the heights (the
    reached heights at one distance are one band from the floor up: sitrobot.bench.reach); computed once
    per robot model, distance and height."""
    key = (robot.spec, round(float(distance_m), 6), round(float(above_m), 6))
    if key in _CEILINGS:
        return _CEILINGS[key]
    ik = reach_ik(robot)

    def takes(height: float) -> bool:
        return reaches(ik, robot.spec, distance_m, height) and reaches(ik, robot.spec, distance_m,
                                                                       height + above_m)

    low, high = 0.0, float(top_m)
    if not takes(low):
        ceiling = float("-inf")
    else:
        while high - low > STEP_M:
            middle = 0.5 * (low + high)
            low, high = (middle, high) if takes(middle) else (low, middle)
        ceiling = low
    _CEILINGS[key] = ceiling
    return ceiling


def within_reach(robot, handle_heights_m, distance_m: float, above_m: float) -> bool:
    """Whether every handle height [m] is at most `robot`'s `handle_ceiling_m` at `distance_m` [m]."""
    ceiling = handle_ceiling_m(robot, distance_m, above_m)
    return all(float(h) <= ceiling for h in handle_heights_m)


__all__ = ["POSITION_TOLERANCE_M", "ROTATION_TOLERANCE_RAD", "TOP_GRASP_IN_BASE", "handle_ceiling_m",
           "reach_ik", "reaches", "within_reach"]
