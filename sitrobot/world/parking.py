"""Props out of play: one compiled scene serves trials with fewer props than it holds.

A scene built with a slot for every prop a trial may use (`build_scene` with the most of each kind)
compiles once; each trial puts the props it uses in play and parks the rest. A parked prop lies still
under the floor, out of every camera's view (its geoms in group 5, which MuJoCo's default visual
options do not draw), collides with nothing (its geoms' and bodies' contype and conaffinity are 0) and floats
(gravity compensation 1), so it never moves and MuJoCo's sleeping puts
it to sleep after its minimum awake steps (mjMINAWAKE, 10 physics steps). Sleeping bodies take no part
in the pipeline, and an unconstrained tree belongs to no constraint island, so the objects in play step
bit for bit as in a scene compiled without the parked ones (tests/test_trajectory_fingerprints.py
checks it).

`Parking` remembers each slot's collision flags, geom groups and gravity compensation as compiled,
so a prop parked in one trial is back exactly as built when a later trial puts it in play.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

PARK_DEPTH_M = 2.0  # [m] below the floor: cameras look down on the floor, never through it
PARK_SPACING_M = 1.2  # [m] between parked props along x (they cannot collide; this keeps them apart)
HIDDEN_GROUP = 5  # a geom group MuJoCo's default mjvOption leaves undrawn (it draws groups 0, 1, 2)


class Parking:
    """The slots of one compiled physics, to park and unpark them.

    Args:
        physics: the compiled physics of the scene.
        slots: every prop attached to the scene (`Scene.slots`), each a free entity.
    """

    def __init__(self, physics, slots: Sequence) -> None:
        model = physics.model.ptr
        self._slots = list(slots)
        self._compiled: list[_Slot] = []
        for prop in self._slots:
            # every body of the prop's tree: the attachment frame (free joint) and the bodies in it
            root = int(model.body_rootid[int(physics.bind(prop.body).element_id)])
            bodies = np.flatnonzero(model.body_rootid == root)
            geoms = np.flatnonzero(np.isin(model.geom_bodyid, bodies))
            self._compiled.append(_Slot(
                geoms, bodies, model.geom_contype[geoms].copy(), model.geom_conaffinity[geoms].copy(),
                model.geom_group[geoms].copy(), model.body_gravcomp[bodies].copy(),
                model.body_contype[bodies].copy(), model.body_conaffinity[bodies].copy(),
            ))

    def apply(self, physics, in_play: Sequence) -> list:
        """Put `in_play` (props among the slots) back as compiled and park every other slot at rest
        under the floor, each at a spot of its own. Returns the parked props. Call before placing the
        props in play and before ``physics.forward()``."""
        model = physics.model.ptr
        playing = {id(prop) for prop in in_play}
        parked = []
        first_x = -0.5 * PARK_SPACING_M * (len(self._slots) - 1)
        for k, (prop, slot) in enumerate(zip(self._slots, self._compiled, strict=True)):
            playing_now = id(prop) in playing
            model.geom_contype[slot.geoms] = slot.contype if playing_now else 0
            model.geom_conaffinity[slot.geoms] = slot.conaffinity if playing_now else 0
            model.geom_group[slot.geoms] = slot.group if playing_now else HIDDEN_GROUP
            model.body_gravcomp[slot.bodies] = slot.gravcomp if playing_now else 1.0
            # the bodies' flags (the OR of their geoms', compiled) keep the broad phase from even
            # bounding a parked prop
            model.body_contype[slot.bodies] = slot.body_contype if playing_now else 0
            model.body_conaffinity[slot.bodies] = slot.body_conaffinity if playing_now else 0
            if not playing_now:
                position = (first_x + PARK_SPACING_M * k, 0.0, -PARK_DEPTH_M)
                prop.set_pose(physics, position=position, quaternion=(1.0, 0.0, 0.0, 0.0))
                prop.set_velocity(physics, velocity=np.zeros(3), angular_velocity=np.zeros(3))
                parked.append(prop)
        return parked


@dataclass(frozen=True)
class _Slot:
    """One slot's element ids and its compiled values of what parking changes."""

    geoms: np.ndarray
    bodies: np.ndarray
    contype: np.ndarray
    conaffinity: np.ndarray
    group: np.ndarray
    gravcomp: np.ndarray
    body_contype: np.ndarray
    body_conaffinity: np.ndarray


__all__ = ["Parking", "PARK_DEPTH_M"]
