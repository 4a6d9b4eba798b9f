"""A robot's reach, measured on its own model: where its IK puts the grasp site for a top grasp.

A top grasp approaches straight down with the fingers closing across the base's y axis (as the
behaviours grasp a handle); a point (distance ahead of the base origin, height above the floor) counts as
reached when the behaviours' mink IK, solved to convergence on the robot's model as built
(`sitrobot.adapters.robot_io.robot_only_model`: a variant's edits included), puts the grasp site there
within 1 mm and 0.01 rad. The model cards (models/*/README.md) quote these figures.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sitrobot.adapters.robot_io import robot_only_model
from sitrobot.skills.ik import ArmIK
from sitrobot.world.robot import RobotSpec, WheeledManipulator

TOP_GRASP_IN_BASE = np.diag([-1.0, 1.0, -1.0])  # approach -z_base, fingers closing along y_base
POSITION_TOLERANCE_M = 1e-3
ROTATION_TOLERANCE_RAD = 1e-2


@dataclass(frozen=True)
class ReachBand:
    """The heights [m] a top grasp reaches at one distance ahead of the base: (lowest, highest) of the
    heights tried, or None where none is reached."""

    distance_m: float
    heights_m: tuple[float, float] | None


def reaches(ik: ArmIK, spec: RobotSpec, distance_m: float, height_m: float) -> bool:
    """Whether a top grasp at (distance_m ahead, 0, height_m) [m] in the base frame is reached."""
    target = np.eye(4)
    target[:3, :3] = TOP_GRASP_IN_BASE
    target[:3, 3] = (distance_m, 0.0, height_m)
    result = ik.solve(np.array(spec.ik_posture), target, np.eye(4))
    return bool(result.position_error_m < POSITION_TOLERANCE_M
                and result.rotation_error_rad < ROTATION_TOLERANCE_RAD)


def reach_bands(spec: RobotSpec, distances_m, heights_m) -> list[ReachBand]:
    """The band of heights reached at each distance (the heights tried in steps, lowest first)."""
    robot = WheeledManipulator(spec=spec)
    ik = ArmIK(robot_only_model(robot), spec.grasp_site, spec.arm_joints, spec.base_body,
               posture=spec.ik_posture, posture_cost=1e-8, max_iterations=300, tol_m=1e-5, tol_rad=1e-4,
               warm_start=False)
    bands = []
    for distance in distances_m:
        hit = [float(h) for h in heights_m if reaches(ik, spec, float(distance), float(h))]
        bands.append(ReachBand(float(distance), (min(hit), max(hit)) if hit else None))
    return bands


def farthest_reach_m(spec: RobotSpec, height_m: float, step_m: float = 0.01) -> float:
    """[m] the farthest distance ahead of the base at which a top grasp reaches `height_m`, to `step_m`."""
    robot = WheeledManipulator(spec=spec)
    ik = ArmIK(robot_only_model(robot), spec.grasp_site, spec.arm_joints, spec.base_body,
               posture=spec.ik_posture, posture_cost=1e-8, max_iterations=300, tol_m=1e-5, tol_rad=1e-4,
               warm_start=False)
    distance, best = 0.2, 0.0
    while distance < 1.5:
        if reaches(ik, spec, distance, height_m):
            best = distance
        distance = round(distance + step_m, 6)
    return best


__all__ = ["ReachBand", "farthest_reach_m", "reach_bands", "reaches"]
