"""What a robot's drives (`sitrobot.skills.legs`) read of the scene they drive in, as protocols.

A skill takes what it needs, not a behaviour's context: a drive needs the robots and props (their
MjData views), the grid planner, which robot holds which prop aloft, who carries with whom, the
obstacles for planning, and the numbers of `LegParams`. `sitrobot.behaviours.BehaviourContext` (with
`BehaviourParams`) is one such surroundings; a test or another planner may give its own.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Protocol

from sitrobot.adapters.prop_io import PropIO
from sitrobot.adapters.robot_io import RobotIO
from sitrobot.skills.planner import Disc, GridPlanner, Rect


class LegParams(Protocol):
    """The drives' numbers (lengths [m], speeds [m/s], rates [rad/s], times [s]); what each means is
    documented where they are set (`sitrobot.behaviours.params.BehaviourParams`)."""

    @property
    def approach_back_m(self) -> float: ...

    @property
    def approach_gain(self) -> float: ...

    @property
    def approach_min_speed_m_s(self) -> float: ...

    @property
    def approach_speed_m_s(self) -> float: ...

    @property
    def arm_half_width_m(self) -> float: ...

    @property
    def back_off_s(self) -> float: ...

    @property
    def back_off_speed_m_s(self) -> float: ...

    @property
    def carry_lattice_blend_rad(self) -> float: ...

    @property
    def carry_lattice_clearance_m(self) -> float: ...

    @property
    def carry_lattice_lookahead_m(self) -> float: ...

    @property
    def carry_lattice_replan_s(self) -> float: ...

    @property
    def carry_lattice_turn_cost(self) -> float: ...

    @property
    def carry_lookahead_m(self) -> float: ...

    @property
    def carry_min_offset_m(self) -> float: ...

    @property
    def carry_off_path_m(self) -> float: ...

    @property
    def drive_speed_m_s(self) -> float: ...

    @property
    def lattice_escape_m(self) -> float: ...

    @property
    def leg_lattice_tolerance_m(self) -> float: ...

    @property
    def leg_lookahead_m(self) -> float: ...

    @property
    def pair_goal_tolerance_m(self) -> float: ...

    @property
    def pair_lattice_expansions(self) -> int: ...

    @property
    def park_leave_max_m(self) -> float: ...

    @property
    def park_align_rad(self) -> float: ...

    @property
    def park_approach_stall_s(self) -> float: ...

    @property
    def park_back_up_s(self) -> float: ...

    @property
    def park_back_up_speed_m_s(self) -> float: ...

    @property
    def park_failed_plans(self) -> int: ...

    @property
    def park_give_up_s(self) -> float: ...

    @property
    def park_near_m(self) -> float: ...

    @property
    def park_path_s(self) -> float: ...

    @property
    def park_redos(self) -> int: ...

    @property
    def park_settle_s(self) -> float: ...

    @property
    def park_tolerance_m(self) -> float: ...

    @property
    def park_turn_rate_rad_s(self) -> float: ...

    @property
    def park_yaw_tolerance_rad(self) -> float: ...

    @property
    def parked_m(self) -> float: ...

    @property
    def progress_m(self) -> float: ...

    @property
    def rear_reach_m(self) -> float: ...

    @property
    def replan_s(self) -> float: ...

    @property
    def safety_gap_m(self) -> float: ...

    @property
    def stall_s(self) -> float: ...

    @property
    def standing_speed_m_s(self) -> float: ...

    @property
    def sweep_clearance_m(self) -> float: ...

    @property
    def yield_carry_gap_m(self) -> float: ...

    @property
    def yield_gap_m(self) -> float: ...


class Surroundings(Protocol):
    """The scene as a drive sees it."""

    @property
    def params(self) -> LegParams: ...

    @property
    def robots(self) -> Mapping[str, RobotIO]: ...

    @property
    def props(self) -> Sequence[PropIO]: ...

    @property
    def planner(self) -> GridPlanner: ...

    @property
    def carried(self) -> Mapping[str, PropIO]:
        """robot name -> the prop it moves now (held aloft or pushed): part of its footprint."""
        ...

    @property
    def partners(self) -> Mapping[str, frozenset[str]]:
        """robot name -> the robots it carries with."""
        ...

    def obstacles(self, exclude_props: Iterable[str] = (), exclude_robots: Iterable[str] = (),
                  grow: float = 0.05) -> tuple[list[Rect], list[Disc]]:
        """(rectangles of props, discs of robots) for planning [m], leaving out the named ones."""
        ...


__all__ = ["LegParams", "Surroundings"]
