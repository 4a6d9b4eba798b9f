"""The MjData arrays a behaviour reads and writes every control step, as numpy views taken once.

Reaching an array through dm_control's `physics.data` wrapper costs ~0.5 us a time (3 us for a contact
field), and a behaviour step touches them dozens of times; the raw `mujoco.MjData` arrays are views of
the buffer MuJoCo steps in place, valid for as long as that MjData lives: for a composer episode, from
`initialize_episode` (where the behaviours are built) to its end.
"""

from __future__ import annotations

import numpy as np


class DataViews:
    """Views of one physics' pose, joint, control and contact arrays (world frame, MuJoCo's units).

    Args:
        physics: a dm_control Physics; the views follow its MjData as it steps.
    """

    __slots__ = ("data", "xpos", "xmat", "site_xpos", "site_xmat", "qpos", "ctrl", "ngeom", "_masks")

    def __init__(self, physics):
        data = physics.data.ptr
        self.data = data
        self.xpos, self.xmat = data.xpos, data.xmat
        self.site_xpos, self.site_xmat = data.site_xpos, data.site_xmat
        self.qpos, self.ctrl = data.qpos, data.ctrl
        self.ngeom = int(physics.model.ngeom)
        self._masks: dict[bytes, np.ndarray] = {}

    def contacts(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(geom1, geom2) ids of the active contacts, or None when there are none."""
        if self.data.ncon == 0:
            return None
        contact = self.data.contact
        return contact.geom1, contact.geom2

    def mask(self, geoms: np.ndarray) -> np.ndarray:
        """Boolean (ngeom,) array, True at `geoms` (ids); cached, since callers ask for a few fixed sets."""
        key = np.asarray(geoms, dtype=np.int64).tobytes()
        mask = self._masks.get(key)
        if mask is None:
            mask = np.zeros(self.ngeom, dtype=bool)
            mask[np.asarray(geoms, dtype=int)] = True
            mask.flags.writeable = False
            self._masks[key] = mask
        return mask
