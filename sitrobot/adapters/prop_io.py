"""One prop's body, handles, geoms and footprint in a built scene, as flat indices into MuJoCo's arrays.

Read every control step by the behaviours (positions, handle poses, the lift check's contacts) through
views of the MjData arrays taken once (`DataViews`); nothing here ever writes a prop's state.
"""

from __future__ import annotations

import math

import numpy as np

from sitrobot.adapters.views import DataViews, geom_ids
from sitrobot.skills.ik import pose_matrix
from sitrobot.skills.planner import Rect


class PropIO:
    """One prop (a `Prop` entity) in `physics`: its body, handles, geoms and footprint. Its methods read
    views of the MjData arrays taken when it is built (`DataViews`), so they take no `physics`: they read
    the one it was built for."""

    def __init__(self, physics, prop, views: DataViews | None = None):
        self.prop = prop
        self.name = prop.mjcf_model.model
        self.category = prop.category
        self.heavy = prop.heavy
        bind = physics.bind
        self.body_id = int(bind(prop.body).element_id)
        self.handle_site_ids = [int(i) for i in np.ravel(bind(list(prop.handle_sites)).element_id)]
        self.handle_geom_ids = np.array(bind(list(prop.handle_geoms)).element_id, dtype=int).ravel()
        self.geoms = geom_ids(physics, prop.mjcf_model)
        # only geoms that collide matter for contact checks
        model = physics.model
        self.geoms = np.array(
            [g for g in self.geoms if model.geom_contype[g] or model.geom_conaffinity[g]], dtype=int
        )
        # fixed for the physics' life: read-only, so the contact checks may keep their sets by array
        self.geoms.flags.writeable = self.handle_geom_ids.flags.writeable = False
        geometry = prop.geometry
        self.half_x, self.half_y = geometry.half_x_m, geometry.half_y_m
        self.mass_kg = geometry.mass_kg
        self.views = views if views is not None else DataViews(physics)

    def position(self) -> np.ndarray:
        return self.views.xpos[self.body_id].copy()

    def yaw(self) -> float:
        xmat = self.views.xmat[self.body_id]
        return math.atan2(xmat[3], xmat[0])

    def rect(self, grow: float = 0.0) -> Rect:
        """The footprint (handles included) as a planner rectangle, grown by `grow` [m]."""
        x, y, _ = self.views.xpos[self.body_id]
        return Rect(float(x), float(y), self.yaw(), self.half_x + grow, self.half_y + grow)

    def handle_matrix(self, handle: int) -> np.ndarray:
        """4x4 world pose of handle site `handle` (0 or 1)."""
        site = self.handle_site_ids[handle]
        return pose_matrix(self.views.site_xpos[site], self.views.site_xmat[site])

    def handle_position(self, handle: int) -> np.ndarray:
        """World position [m] of handle site `handle` (0 or 1): a view of MjData, valid until the
        physics steps."""
        return self.views.site_xpos[self.handle_site_ids[handle]]

    def supported(self, holders: np.ndarray) -> bool:
        """Whether any geom of the prop touches a geom not in `holders` (the grippers holding it):
        the floor, a wall, another prop or a robot's body. False means the prop is lifted."""
        mine, held_by = self.views.geom_set(self.geoms), self.views.geom_set(holders)
        # the few pairs in contact now, not each of the prop's geoms (asked every control step of a carry)
        for a, b in self.views.contact_pairs():
            if a in mine:
                other = b
            elif b in mine:
                other = a
            else:
                continue
            if other not in mine and other not in held_by:
                return True
        return False
