"""The facts of the cleanup-and-rescue domain (the paper's section 4.1), each defined once.

The task, its trial runner, its experiments and the benchmarks import them from here; nothing below the
task layer does (the world, the skills, the behaviours and `sitrobot.interaction` take what they need as
data). What every physical task shares (zones, the control period) is the world's, re-exported here.

Roles. Two robots interact: the autonomous robot, which chooses the rows of the Figure 1 matrix by
situation analysis (the situation module calls it "robot"), and the teleoperated robot, whose human
operator chooses the columns (the situation module's "human"). In the simulation, in the results and in
this code they are `ROBOT` and `OPERATOR`; each names its robot entity in the scene too.
"""

from __future__ import annotations

from sitrobot.situation.figure1 import ACTIONS, CONDITIONS, TARGET_CLASS
from sitrobot.world.arena import GOAL_ZONES, SPAWN_ZONE
from sitrobot.world.timing import CONTROL_TIMESTEP_S, PHYSICS_STEPS_PER_CONTROL_STEP, PHYSICS_TIMESTEP_S

ROBOT = "robot"  # the autonomous robot: the row chooser
OPERATOR = "operator"  # the teleoperated robot: its operator is the column chooser
ROLES: tuple[str, str] = (ROBOT, OPERATOR)

CATEGORIES: tuple[str, str] = ("victim", "hazard")
# What each action fetches: "locate the closest attractor, pickup the attractor, transport the attractor
# to a disposal area where it is dropped off and finally return to a staging area".
ACTION_CATEGORY: dict[str, str] = dict(TARGET_CLASS)  # Figure 1's: cleanup -> hazard, rescue -> victim
GOAL_ZONE: dict[str, str] = GOAL_ZONES  # where each category must arrive (the arena's data)
SEARCH_ZONE = SPAWN_ZONE  # where the victims and hazards wait (and are counted)
# The control period and the physics timestep are the world's (sitrobot.world.timing), shared by tasks.


def destination(action: str) -> tuple[str, str]:
    """(prop category, goal zone name) of an action; KeyError for an unknown one (callers name the
    known actions in their own error)."""
    category = ACTION_CATEGORY[action]
    return category, GOAL_ZONE[category]


__all__ = [
    "ACTIONS", "ACTION_CATEGORY", "CATEGORIES", "CONDITIONS", "CONTROL_TIMESTEP_S", "GOAL_ZONE", "OPERATOR",
    "PHYSICS_STEPS_PER_CONTROL_STEP", "PHYSICS_TIMESTEP_S", "ROBOT", "ROLES", "SEARCH_ZONE", "destination",
]
