"""Grasp contact forces during a physical trial: the peak normal force a finger pad puts on a handle.

Read at one consistent point of every physics step: right after `mj_step2`, when `data.contact` and
`data.efc_force` both belong to the constraint solve that just moved the state. `physics.step()`
(dm_control's legacy stepping) ends with `mj_step1`, which makes the next step's contacts and
constraint rows but solves nothing: `mj_contactForce` read after it pairs new contacts with the rows
of the last solve, which after a change of the contact set (a sleeping prop woken by a bump adds
contacts and shifts every later row) are another constraint's forces (docs/behaviours.md).
`GraspForceMonitor.step` therefore runs dm_control's legacy sequence itself (mj_step2, measure,
mj_step1): the trajectory is bit-identical to `physics.step()`.

Bound (docs/behaviours.md, Grasp contact forces): one pad's normal force on a handle is at most the
gripper's tendon force limit (52 N: the equality coupling lets one pad take the whole squeeze when
the other is unloaded) plus the weight of the heaviest prop (9.0 kg x 9.81 m/s^2 = 88 N, were it to
rest on one pad), 140 N.
"""

from __future__ import annotations

import logging

import mujoco
import numpy as np
from dm_control.rl import control

GRAVITY_M_S2 = 9.81
GRIPPER_FORCE_LIMIT_N = 52.0  # the `gripper` actuator's forcerange on the tendon (models/wheeled_manipulator)


def grasp_force_bound_n(heaviest_prop_kg: float) -> float:
    """[N] the largest normal force one pad can put on a prop in quasi-static physics."""
    return GRIPPER_FORCE_LIMIT_N + heaviest_prop_kg * GRAVITY_M_S2


class GraspForceMonitor:
    """Steps `physics` as `physics.step()` does and keeps the peak pad-on-prop normal force.

    Args:
        physics: the trial's dm_control Physics.
        pad_geoms: geom ids of every robot's finger pads.
        prop_geoms: geom ids of the props' parts to watch (the bench: their handle bars).
    """

    def __init__(self, physics, pad_geoms: np.ndarray, prop_geoms: np.ndarray) -> None:
        self.physics = physics
        self.model, self.data = physics.model.ptr, physics.data.ptr
        ngeom = self.model.ngeom
        self.pad_of = np.full(ngeom, -1, dtype=int)  # geom id -> index of the pad, -1 if not a pad
        self.pad_of[np.asarray(pad_geoms, dtype=int)] = np.arange(len(pad_geoms))
        self.is_prop = np.zeros(ngeom, dtype=bool)
        self.is_prop[np.asarray(prop_geoms, dtype=int)] = True
        self.per_pad = np.zeros(len(pad_geoms))
        self.peak_n = 0.0  # [N] largest normal force of one pad on the props, summed over its contacts
        self.peak_time_s = 0.0  # [s] simulated time of that step
        self.last_n = 0.0  # [N] the largest pad force of the last step
        self._wrench = np.zeros(6)
        self.warnings = physics.data.warning.number  # a view that follows the counters
        self.rk4 = self.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4

    def measure(self) -> float:
        """The largest pad normal force [N] of the solve that just ran; updates the peak."""
        data = self.data
        ncon = data.ncon
        if not ncon:
            return 0.0
        geom = data.contact.geom[:ncon]
        pad_a, pad_b = self.pad_of[geom[:, 0]], self.pad_of[geom[:, 1]]
        hits = np.flatnonzero(((pad_a >= 0) & self.is_prop[geom[:, 1]]) |
                              ((pad_b >= 0) & self.is_prop[geom[:, 0]]))
        if not hits.size:
            return 0.0
        per_pad = self.per_pad
        per_pad[:] = 0.0
        for i in hits.tolist():
            if data.contact.efc_address[i] < 0:
                continue  # excluded or inactive this step
            mujoco.mj_contactForce(self.model, data, i, self._wrench)
            pad = pad_a[i] if pad_a[i] >= 0 else pad_b[i]
            per_pad[pad] += self._wrench[0]
        largest = float(per_pad.max())
        if largest > self.peak_n:
            self.peak_n, self.peak_time_s = largest, float(data.time)
        return largest

    def step(self) -> None:
        """One physics step, as `physics.step()` (mj_step2, mj_step1), measured in between."""
        before = self.warnings.copy()
        if self.rk4:
            mujoco.mj_step(self.model, self.data)
        else:
            mujoco.mj_step2(self.model, self.data)
        self.last_n = self.measure()
        mujoco.mj_step1(self.model, self.data)
        if (self.warnings > before).any():
            names = [n for n, new in zip(mujoco.mjtWarning.__members__, self.warnings > before, strict=False)
                     if new]
            message = f"Physics state is invalid. Warning(s) raised: {', '.join(names)}"
            if getattr(self.physics, "_warnings_cause_exception", True):
                raise control.PhysicsError(message)
            logging.warning(message)
