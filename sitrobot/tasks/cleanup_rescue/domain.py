"""The facts of the cleanup-and-rescue domain (the paper's section 4.1), each defined once.

The world (the scene's robots by role), the behaviours (which category an action fetches and where
it goes), the task, the trial runner and the benchmarks all import them from here. This module imports
nothing but the situation module's Figure 1 vocabulary, so any layer may import it.

Roles. Two robots interact: the autonomous robot, which chooses the rows of the Figure 1 matrix by
situation analysis (the situation module calls it "robot"), and the teleoperated robot, whose human
operator chooses the columns (the situation module's "human"). In the simulation, in the results and in
this code they are `ROBOT` and `OPERATOR`; each names its robot entity in the scene too.
"""

from __future__ import annotations

from sitrobot.situation.figure1 import ACTIONS, CONDITIONS

ROBOT = "robot"  # the autonomous robot: the row chooser
OPERATOR = "operator"  # the teleoperated robot: its operator is the column chooser
ROLES: tuple[str, str] = (ROBOT, OPERATOR)

CATEGORIES: tuple[str, str] = ("victim", "hazard")
# What each action fetches: "locate the closest attractor, pickup the attractor, transport the attractor
# to a disposal area where it is dropped off and finally return to a staging area".
ACTION_CATEGORY: dict[str, str] = {"cleanup": "hazard", "rescue": "victim"}
GOAL_ZONE: dict[str, str] = {"victim": "triage", "hazard": "disposal"}  # where each category must arrive
SEARCH_ZONE = "disaster"  # where the victims and hazards wait (and are counted)

CONTROL_TIMESTEP_S = 0.05  # [s] the behaviours' control period (20 Hz)
PHYSICS_TIMESTEP_S = 0.002  # [s] the arena MJCF's <option timestep> (tests/world/test_arena.py checks)
PHYSICS_STEPS_PER_CONTROL_STEP = round(CONTROL_TIMESTEP_S / PHYSICS_TIMESTEP_S)  # 25


def destination(action: str) -> tuple[str, str]:
    """(prop category, goal zone name) of an action; KeyError for an unknown one (callers name the
    known actions in their own error)."""
    category = ACTION_CATEGORY[action]
    return category, GOAL_ZONE[category]


__all__ = [
    "ACTIONS", "ACTION_CATEGORY", "CATEGORIES", "CONDITIONS", "CONTROL_TIMESTEP_S", "GOAL_ZONE", "OPERATOR",
    "PHYSICS_STEPS_PER_CONTROL_STEP", "PHYSICS_TIMESTEP_S", "ROBOT", "ROLES", "SEARCH_ZONE", "destination",
]
