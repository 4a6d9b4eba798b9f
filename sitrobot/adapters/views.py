"""The MjData arrays a behaviour reads and writes every control step, as numpy views taken once.

Reaching an array through dm_control's `physics.data` wrapper costs ~0.5 us a time (3 us for a contact
field), and a behaviour step touches them dozens of times; the raw `mujoco.MjData` arrays are views of
the buffer MuJoCo steps in place, valid for as long as that MjData lives: for a composer episode, from
`initialize_episode` (where the behaviours are built) to its end.
"""

from __future__ import annotations

import weakref

import mujoco
import numpy as np

# compiled model -> {MJCF element: the ids of the geoms under it}: an entity's MJCF does not change once
# compiled, and a reused environment builds its RobotIO and PropIO objects again every episode (walking
# the MJCF tree for them cost ~10 ms of a trial's reset)
_GEOM_IDS: weakref.WeakKeyDictionary[mujoco.MjModel, dict[object, np.ndarray]] = weakref.WeakKeyDictionary()


def geom_ids(physics, element) -> np.ndarray:
    """The ids in `physics` of every geom of the MJCF `element` and its descendants (element order)
    that its model has, as a read-only int array: ``physics.bind(element.find_all("geom")).element_id``,
    less the draw-only geoms a physics-only model leaves out (`sitrobot.world.physics_only`); kept per
    compiled model."""
    model = physics.model.ptr
    per_model = _GEOM_IDS.setdefault(model, {})
    ids = per_model.get(element)
    if ids is None:
        geoms = [geom for geom in element.find_all("geom")
                 if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, geom.full_identifier) >= 0]
        ids = np.array(physics.bind(geoms).element_id, dtype=int).ravel() if geoms else np.zeros(0, dtype=int)
        ids.flags.writeable = False
        per_model[element] = ids
    return ids


class DataViews:
    """Views of one physics' pose, joint, control and contact arrays (world frame, MuJoCo's units).

    Args:
        physics: a dm_control Physics; the views follow its MjData as it steps.
    """

    __slots__ = ("data", "xpos", "xmat", "site_xpos", "site_xmat", "qpos", "ctrl", "_sets", "_by_array",
                 "_pairs", "_pairs_at", "_touching", "_touching_from")

    def __init__(self, physics):
        data = physics.data.ptr
        self.data = data
        self.xpos, self.xmat = data.xpos, data.xmat
        self.site_xpos, self.site_xmat = data.site_xpos, data.site_xmat
        self.qpos, self.ctrl = data.qpos, data.ctrl
        self._sets: dict[bytes, frozenset[int]] = {}
        self._by_array: dict[int, tuple[np.ndarray, frozenset[int]]] = {}  # read-only arrays asked for
        self._pairs: list[list[int]] = []
        self._pairs_at: tuple[float, int] | None = None
        self._touching: dict[int, list[int]] = {}
        self._touching_from: list[list[int]] | None = None

    def geom_set(self, geoms: np.ndarray) -> frozenset[int]:
        """`geoms` (ids) as a set; cached, since callers ask for a few fixed sets."""
        kept = self._by_array.get(id(geoms))
        if kept is not None and kept[0] is geoms:  # the same array object as before (callers keep theirs)
            return kept[1]
        key = np.asarray(geoms, dtype=np.int64).tobytes()
        found = self._sets.get(key)
        if found is None:
            found = self._sets[key] = frozenset(int(g) for g in np.ravel(geoms))
        if isinstance(geoms, np.ndarray) and not geoms.flags.writeable:
            self._by_array[id(geoms)] = (geoms, found)  # (it holds the array: its id stays its own)
        return found

    def contact_pairs(self) -> list[list[int]]:
        """The geom pairs (geom1, geom2) in contact now, as lists of ints (read-only by convention).

        Read once per physics time: contacts change only when the physics steps, and every check of
        one control step (pads on a handle, a prop lifted, for each robot) then scans the same list.
        (After changing the state by hand without stepping, call `physics.forward()` and step, or
        build a new DataViews.)"""
        data = self.data
        key = (float(data.time), int(data.ncon))
        if key != self._pairs_at:
            self._pairs = data.contact.geom.tolist() if data.ncon else []
            self._pairs_at = key
        return self._pairs

    def touching(self) -> dict[int, list[int]]:
        """geom id -> the geoms it is in contact with now (only geoms with a contact are keys), built
        from `contact_pairs` once per physics time."""
        pairs = self.contact_pairs()
        if self._touching_from is not pairs:
            table: dict[int, list[int]] = {}
            for a, b in pairs:
                table.setdefault(a, []).append(b)
                table.setdefault(b, []).append(a)
            self._touching, self._touching_from = table, pairs
        return self._touching
