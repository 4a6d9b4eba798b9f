"""Friction grasps on a prop's handles: grasp poses and slip.

Friction only: the fingers squeeze a handle bar and MuJoCo's contact friction carries the load; no
weld, no kinematic attachment, and no code here ever writes a prop's pose. A grasp counts as made when
both finger pads touch the handle (`RobotIO.pad_contacts`); a lift counts when no geom of the prop
touches anything but the robots' grippers (`PropIO.supported`); slip is how far the handle moved in the
grasp site's frame since the grasp was made (`SlipMonitor`).
"""

from __future__ import annotations

import math

import numpy as np

# A top grasp: grasp_site at the handle site, grasp z = -handle z, grasp y = -handle y (prop docs).
TOP_GRASP = np.diag([1.0, -1.0, -1.0])
TOP_GRASP_FLIPPED = np.diag([-1.0, 1.0, -1.0])  # the same grasp turned by pi about the vertical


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
        """The slip now [m], from the 4x4 world poses of the grasp site and the handle."""
        return self.update_at(site[:3, :3], site[:3, 3], handle[:3, 3])

    def update_at(self, site_rotation: np.ndarray, site_position: np.ndarray,
                  handle_position: np.ndarray) -> float:
        """`update` from the site's rotation (3, 3) and position [m] and the handle's position [m] as
        they lie in MjData (no 4x4 poses built: a carry asks at every control step)."""
        if self.reference is None:
            return 0.0
        # numpy's arithmetic on floats (three elements: its per-call overhead was most of the cost):
        # R.T @ d sums R[k, i] d[k] over k in order, and o @ o sums o[i] o[i] in order, as numpy does
        r = site_rotation.ravel().tolist()
        hx, hy, hz = handle_position.tolist()
        sx, sy, sz = site_position.tolist()
        dx, dy, dz = hx - sx, hy - sy, hz - sz
        rx, ry, rz = self.reference.tolist()
        ox = r[0] * dx + r[3] * dy + r[6] * dz - rx
        oy = r[1] * dx + r[4] * dy + r[7] * dz - ry
        oz = r[2] * dx + r[5] * dy + r[8] * dz - rz
        self.last_slip_m = math.sqrt(ox * ox + oy * oy + oz * oz)
        self.max_slip_m = max(self.max_slip_m, self.last_slip_m)
        return self.last_slip_m

    def stop(self) -> None:
        self.reference = None
