"""Friction grasps on a prop's handles: grasp poses, park poses, contact and lift checks, slip.

Friction only: the fingers squeeze a handle bar and MuJoCo's contact friction carries the load; no
weld, no kinematic attachment, and no code here ever writes a prop's pose. A grasp counts as made when
both finger pads touch the handle; a lift counts when no geom of the prop touches anything but the
robots' grippers; slip is how far the handle moved in the grasp site's frame since the grasp was made.
"""

from __future__ import annotations

import math

import numpy as np

from sitrobot.sim.behaviours.ik import pose_matrix
from sitrobot.sim.behaviours.planner import Rect
from sitrobot.sim.behaviours.views import DataViews

# A top grasp: grasp_site at the handle site, grasp z = -handle z, grasp y = -handle y (prop docs).
TOP_GRASP = np.diag([1.0, -1.0, -1.0])
TOP_GRASP_FLIPPED = np.diag([-1.0, 1.0, -1.0])  # the same grasp turned by pi about the vertical


class PropIO:
    """One prop (a `Prop` entity) in `physics`: its body, handles, geoms and footprint. Its methods read
    views of the MjData arrays taken when it is built (`DataViews`): pass the physics it was built for."""

    def __init__(self, physics, prop, views: DataViews | None = None):
        self.prop = prop
        self.name = prop.mjcf_model.model
        self.category = prop.category
        self.heavy = prop.heavy
        bind = physics.bind
        self.body_id = int(bind(prop.body).element_id)
        self.handle_site_ids = [int(i) for i in np.ravel(bind(list(prop.handle_sites)).element_id)]
        self.handle_geom_ids = np.array(bind(list(prop.handle_geoms)).element_id, dtype=int).ravel()
        self.geoms = np.array(bind(prop.mjcf_model.find_all("geom")).element_id, dtype=int).ravel()
        # only geoms that collide matter for contact checks
        model = physics.model
        self.geoms = np.array(
            [g for g in self.geoms if model.geom_contype[g] or model.geom_conaffinity[g]], dtype=int
        )
        geometry = prop.geometry
        self.half_x, self.half_y = geometry.half_x_m, geometry.half_y_m
        self.mass_kg = geometry.mass_kg
        self.views = views if views is not None else DataViews(physics)

    def position(self, physics) -> np.ndarray:
        return self.views.xpos[self.body_id].copy()

    def yaw(self, physics) -> float:
        xmat = self.views.xmat[self.body_id]
        return math.atan2(xmat[3], xmat[0])

    def rect(self, physics, grow: float = 0.0) -> Rect:
        """The footprint (handles included) as a planner rectangle, grown by `grow` [m]."""
        x, y, _ = self.views.xpos[self.body_id]
        return Rect(float(x), float(y), self.yaw(physics), self.half_x + grow, self.half_y + grow)

    def handle_matrix(self, physics, handle: int) -> np.ndarray:
        """4x4 world pose of handle site `handle` (0 or 1)."""
        site = self.handle_site_ids[handle]
        return pose_matrix(self.views.site_xpos[site], self.views.site_xmat[site])

    def tilt(self, physics) -> float:
        """Angle [rad] between the prop's z axis and the vertical."""
        return math.acos(max(-1.0, min(1.0, float(self.views.xmat[self.body_id][8]))))

    def supported(self, physics, holders: np.ndarray) -> bool:
        """Whether any geom of the prop touches a geom not in `holders` (the grippers holding it):
        the floor, a wall, another prop or a robot's body. False means the prop is lifted."""
        touching = self.views.touching()
        mine, held_by = self.views.geom_set(self.geoms), self.views.geom_set(holders)
        return any(
            other not in mine and other not in held_by
            for geom in mine for other in touching.get(geom, ())
        )


def grasp_target(handle: np.ndarray, current_site: np.ndarray) -> np.ndarray:
    """The grasp site's 4x4 target for a top grasp of `handle` (4x4), of the two mirror-image grasps the
    one needing less wrist roll from the current grasp site pose."""
    options = [handle.copy(), handle.copy()]
    options[0][:3, :3] = handle[:3, :3] @ TOP_GRASP
    options[1][:3, :3] = handle[:3, :3] @ TOP_GRASP_FLIPPED
    current_y = current_site[:3, 1]
    return max(options, key=lambda t: float(np.dot(t[:3, 1], current_y)))


def lifted(target: np.ndarray, dz: float) -> np.ndarray:
    """`target` (4x4) raised by dz [m]."""
    out = target.copy()
    out[2, 3] += dz
    return out


class SlipMonitor:
    """Tracks where a grasped handle sits in the grasp site's frame; slip = its largest displacement [m]."""

    def __init__(self):
        self.reference: np.ndarray | None = None
        self.max_slip_m = 0.0
        self.last_slip_m = 0.0

    @staticmethod
    def _in_site_frame(site: np.ndarray, handle: np.ndarray) -> np.ndarray:
        """The handle's position in the site's frame [m] (site and handle: 4x4 world poses)."""
        return site[:3, :3].T @ (handle[:3, 3] - site[:3, 3])

    def start(self, site: np.ndarray, handle: np.ndarray) -> None:
        self.reference = self._in_site_frame(site, handle)
        self.last_slip_m = 0.0

    def update(self, site: np.ndarray, handle: np.ndarray) -> float:
        if self.reference is None:
            return 0.0
        offset = self._in_site_frame(site, handle) - self.reference
        self.last_slip_m = math.sqrt(float(offset @ offset))
        self.max_slip_m = max(self.max_slip_m, self.last_slip_m)
        return self.last_slip_m

    def stop(self) -> None:
        self.reference = None
