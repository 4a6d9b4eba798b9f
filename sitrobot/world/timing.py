"""The clocks every physical task shares: the arena's physics timestep and the behaviours' control period.

World data (not one task's): the behaviours, the skills and every task step on this control period, so
it lives in the lowest layer they all import.
"""

from __future__ import annotations

CONTROL_TIMESTEP_S = 0.05  # [s] the behaviours' control period (20 Hz)
PHYSICS_TIMESTEP_S = 0.002  # [s] the arena MJCF's <option timestep> (tests/world/test_arena.py checks)
PHYSICS_STEPS_PER_CONTROL_STEP = round(CONTROL_TIMESTEP_S / PHYSICS_TIMESTEP_S)  # 25

__all__ = ["CONTROL_TIMESTEP_S", "PHYSICS_STEPS_PER_CONTROL_STEP", "PHYSICS_TIMESTEP_S"]
