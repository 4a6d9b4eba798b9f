"""A robot's reach, measured on its own model: where its IK puts the grasp site for a top grasp.

A top grasp approaches straight down with the fingers closing across the base's y axis (as the
behaviours grasp a handle); a point (distance ahead of the base origin, height above the floor) counts as
reached when the behaviours' mink IK, solved to convergence on the robot's model as built
(`sitrobot.adapters.robot_io.arm_model`: a variant's edits included), puts the grasp site there
within 1 mm and 0.01 rad. The model cards (models/*/README.md) quote these figures.
"""

from __future__ import annotations

from dataclasses import dataclass

from sitrobot.skills.reach import reach_ik, reaches
from sitrobot.world.robot import RobotSpec, WheeledManipulator


@dataclass(frozen=True)
class ReachBand:
    """The heights [m] a top grasp reaches at one distance ahead of the base: (lowest, highest) of the
    heights tried, or None where none is reached."""

    distance_m: float
    heights_m: tuple[float, float] | None


def reach_bands(spec: RobotSpec, distances_m, heights_m) -> list[ReachBand]:
    """The band of heights reached at each distance (the heights tried in steps, lowest first)."""
    ik = reach_ik(WheeledManipulator(spec=spec))
    bands = []
    for distance in distances_m:
        hit = [float(h) for h in heights_m if reaches(ik, spec, float(distance), float(h))]
        bands.append(ReachBand(float(distance), (min(hit), max(hit)) if hit else None))
    return bands


def farthest_reach_m(spec: RobotSpec, height_m: float, step_m: float = 0.01) -> float:
    """[m] the farthest distance ahead of the base at which a top grasp reaches `height_m`, to `step_m`."""
    ik = reach_ik(WheeledManipulator(spec=spec))
    distance, best = 0.2, 0.0
    while distance < 1.5:
        if reaches(ik, spec, distance, height_m):
            best = distance
        distance = round(distance + step_m, 6)
    return best


__all__ = ["ReachBand", "farthest_reach_m", "reach_bands", "reaches"]
