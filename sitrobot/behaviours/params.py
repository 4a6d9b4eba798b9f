"""`BehaviourParams`: every speed, distance, time and limit the behaviours and their legs use.

One frozen dataclass, shared by all behaviours built from one `BehaviourContext`; the defaults are
tuned for the wheeled_manipulator model (wheel speed limit 0.8 m/s, arm reach ~0.55 m, a 3 cm handle
bar). Units are in the names: _m [m], _s [s], _m_s [m/s], _rad [rad], _rad_s [rad/s].
"""

from __future__ import annotations

from dataclasses import dataclass

from sitrobot.skills.traffic import SAFETY_GAP_M


@dataclass(frozen=True)
class BehaviourParams:
    """Speeds, distances, times and limits of the behaviours (see each field's comment)."""

    # --- driving -------------------------------------------------------------------------------
    drive_speed_m_s: float = 0.8  # driving empty: the wheels' limit (10 rad/s x 0.08 m)
    carry_speed_m_s: float = 0.6  # a lone carrier's cruise speed with a prop
    approach_speed_m_s: float = 0.22  # the final straight approach to a park pose
    carry_turn_rad_s: float = 0.6  # a lone carrier's turn rate limit with a prop
    carry_accel: tuple[float, float] = (0.4, 0.8)  # [m/s^2], [rad/s^2] limits while carrying
    turn_rate_rad_s: float = 1.5  # a lone robot's turns in place and line following (PickCarry)
    replan_s: float = 2.0  # a leg plans its path afresh this often
    max_control_period_s: float = 0.5  # a longer gap between two steps is not a control period
    stall_s: float = 3.0  # without `progress_m` of progress toward a goal this long counts as stuck
    progress_m: float = 0.05  # what counts as progress toward a goal
    yield_gap_m: float = 0.4  # the later robot waits while the earlier one is this close ahead
    yield_carry_gap_m: float = 0.7  # the same when either carries a prop (props swing wide in turns)
    safety_gap_m: float = SAFETY_GAP_M  # no robot drives closer to one ahead; its planner keeps it too
    standing_speed_m_s: float = 0.05  # a robot slower than this stands: plan around it, do not wait
    sweep_clearance_m: float = 0.1  # a prop swinging round its carrier keeps this clear of the other
    leg_lookahead_m: float = 0.45  # pure-pursuit lookahead of a leg's base
    carry_lookahead_m: float = 0.5  # pure-pursuit lookahead of a carried prop's centre
    carry_min_offset_m: float = 0.3  # least offset of the steered prop ahead of the axle
    back_off_speed_m_s: float = 0.15  # a stuck leg backs off at this speed for `back_off_s` (times
    back_off_s: float = 1.5  # one more for each robot listed before it: breaks a symmetric deadlock)
    rear_reach_m: float = 0.15  # anything this close behind the base stops a back-off
    # --- parking beside a handle -------------------------------------------------------------
    # (how far from a handle a robot parks is its own: `RobotSpec.reach_m`, `joint_reach_m`)
    approach_back_m: float = 0.35  # the final straight approach starts this far behind the park pose
    park_near_m: float = 0.3  # a park leg this close to its start point after `park_give_up_s` ...
    park_give_up_s: float = 20.0  # ... starts the straight approach anyway (its goal may be wedged in)
    park_tolerance_m: float = 0.08  # the park leg ends this close to the approach's start point
    park_turn_rate_rad_s: float = 1.5  # turning to the park heading and following the park line
    park_align_rad: float = 0.04  # the park heading counts as reached this closely
    approach_gain: float = 1.5  # [1/s] the straight approach's speed per metre still to go ...
    approach_min_speed_m_s: float = 0.03  # ... but at least this
    parked_m: float = 0.01  # the approach ends this short of the park pose (along the park line)
    park_yaw_tolerance_rad: float = 0.07  # (4 deg) a park pose reached more askew is approached again ...
    park_redos: int = 2  # ... at most this many times
    park_back_up_speed_m_s: float = 0.15  # backing out along the park line for another approach ...
    park_back_up_s: float = 4.0  # ... for at most this long
    park_leave_max_m: float = 0.8  # a park that starts inside grown footprints backs out at most this far
    park_settle_s: float = 0.3  # parked: the base stands still this long before the arm reaches
    repark_attempts: int = 4  # a robot that cannot park, or whose arm cannot reach the pre-grasp pose,
    # re-parks at most this often (both handles, each closer, then the next-nearest prop)
    repark_closer_m: float = 0.06  # a re-park may stand this much closer to the handle than `reach_m`
    # a pair that cannot park (or reach) tries the other side, then the next-nearest heavy prop: every
    # side of up to 6 props (the most of a kind a trial spawns) before it gives up
    pair_repark_attempts: int = 11
    pair_park_checks: int = 6  # places (prop, side) a pair checks it can park at and leave, before it drives
    park_failed_plans: int = 4  # a park leg whose planner found no way this often cannot park ...
    park_path_s: float = 30.0  # ... nor one still short of its approach after this long ...
    park_approach_stall_s: float = 6.0  # ... nor one whose straight approach gains nothing this long
    # --- the arm and the grasp ---------------------------------------------------------------
    joint_speed_rad_s: float = 2.0  # rate limit on arm commands
    pre_grasp_height_m: float = 0.12  # the hand waits this far above the handle before descending
    pre_grasp_tolerance_m: float = 0.015  # grasp site this close to the pre-grasp pose: reached ...
    ik_tolerance_m: float = 0.01  # ... when the IK solution is this close to it too
    reopen_s: float = 0.6  # after a failed attempt, the hand opens and rises this long first
    descend_speed_m_s: float = 0.25  # the hand's descent onto the handle
    grasp_tolerance_m: float = 0.012  # grasp site this close to the handle: close the fingers
    grasp_gap_min_m: float = 0.02  # a gap below this after closing means the fingers missed the bar
    grasp_settle_s: float = 0.4  # both pads on the handle this long: the grasp is made
    grasp_attempts: int = 3  # a failed grasp or lift is retried up to this many attempts in all
    lift_m: float = 0.15  # how high the grasp point is raised to carry
    lift_speed_m_s: float = 0.2  # a lone robot's lift
    joint_lift_speed_m_s: float = 0.1  # a pair's lift (half as fast: two grips on one rigid prop)
    lift_check_s: float = 0.3  # the prop touches nothing but grippers this long: it is lifted
    # --- carrying ----------------------------------------------------------------------------
    carry_corridor_margin_m: float = 0.05  # a carry leg's corridor: the prop's half-width plus this
    back_out_speed_m_s: float = 0.2  # backing out along the approach line with a prop ...
    back_out_s: float = 8.0  # ... for at most this long
    back_out_max_m: float = 1.5  # the farthest a carrier backs out before turning with a prop
    back_out_step_m: float = 0.1  # the spacing of the spots tried while looking for turning room
    drag_s: float = 1.0  # a carried prop touching the floor this long drags: set it down, grasp again
    drop_contact_s: float = 0.3  # both pads off the handle this long: the prop was dropped ...
    drop_slip_m: float = 0.05  # ... or the handle slid this far in the grasp
    pair_regrasp_slip_m: float = 0.03  # a pair whose handle slid this far sets its prop down, grasps again
    drop_tolerance_m: float = 0.05  # a carry leg brings the prop's centre this close to its drop point
    arrive_margin_m: float = 0.1  # a prop counts as inside its zone half its radius plus this inside
    zone_margin_m: float = 0.35  # a dropped prop's footprint stays this far inside the zone
    drop_spacing_m: float = 0.5  # free space kept between a drop point and props already there
    # a long prop in a narrow zone lies this clear of the props there (no robot passes between them) [m]
    slot_spacing_m: float = 0.3
    slot_yaw_tolerance_rad: float = 0.26  # (15 deg) ... its path ends at headings this near its slot's yaw
    slot_put_down_rad: float = 0.1  # ... near the drop point put down once this near (or at the end)
    # --- putting down, letting go, backing away, going home --------------------------------------
    place_extra_m: float = 0.02  # the hand lowers `lift_m` plus this (the prop surely touches down)
    place_speed_m_s: float = 0.15  # a lone robot's lowering
    joint_place_speed_m_s: float = 0.1  # a pair's lowering
    release_gap_m: float = 0.07  # the gripper counts as open at this gap ...
    release_wait_s: float = 1.0  # ... or after this long
    retreat_raise_m: float = 0.12  # after letting go the hand rises this far ...
    retreat_raise_speed_m_s: float = 0.3  # ... at this speed
    retreat_speed_m_s: float = 0.25  # then the base backs away along its line at this speed ...
    retreat_m: float = 0.35  # ... this far
    home_tolerance_m: float = 0.15  # back at staging: this close to the staging point ...
    home_yaw_tolerance_rad: float = 0.1  # ... and facing the staging heading this closely
    # --- carrying together (JointCarry) ------------------------------------------------------
    joint_turn_rate_rad_s: float = 1.0  # a pair member's turns in place and line following
    pair_accel: tuple[float, float] = (0.3, 0.3)  # [m/s^2], [rad/s^2] limits on the pair's twist
    pair_speed_fraction: float = 0.6  # the pair cruises at this fraction of `carry_speed_m_s`
    pair_lookahead_m: float = 0.6  # pure-pursuit lookahead of the pair's control point
    pair_turn_rad_s: float = 0.3  # the pair's turn rate limit
    pair_min_offset_m: float = 0.25  # least offset of the control point ahead of the pair's axle
    pair_corridor_scales: tuple[float, ...] = (1.0, 0.8, 0.6)  # corridor radii tried when planning
    pair_lattice_replan_s: float = 8.0  # a pair on a lattice path plans again this often [s] ...
    pair_off_path_m: float = 0.25  # ... or once this far off it [m]
    pair_lattice_lookahead_m: float = 0.4  # pursuit distance along a lattice path's straight runs [m]
    pair_lattice_expansions: int = 40000  # a lattice search gives up after this many states
    pair_lattice_clearance_m: float = 0.1  # props grown by this for the lattice (the pair strays ~0.1 m)
    lattice_escape_m: float = 0.5  # within this of its start a lattice path may graze that margin [m]
    carry_lattice_replan_s: float = 6.0  # a lone carrier on a lattice path plans again this often [s] ...
    carry_off_path_m: float = 0.2  # ... or once this far off it [m]
    # a free robot's leg where the grid finds no way for its bounding disc plans its true shape on the
    # lattice (replanned as a lone carrier's); it has arrived at that path's end this near its goal [m]
    leg_lattice_tolerance_m: float = 0.1
    carry_lattice_lookahead_m: float = 0.3  # pursuit distance along its lattice path's straight runs [m]
    carry_lattice_clearance_m: float = 0.08  # props grown by this for a lone carrier's lattice [m]
    carry_lattice_turn_cost: float = 2.0  # a lone robot turns fast (2 rad/s): a turn costs 0.2 m
    # ... and turns in place at every corner of its path: its prop rides 0.7-1.2 m ahead, so a heading
    # blended 20 deg off the path swings the prop's far end 0.3 m wide of what the lattice checked
    carry_lattice_blend_rad: float = 0.0
    pair_lattice_turn_cost: float = 5.0  # a turn in place (~25 deg, ~1.5 s) costs as much as 0.5 m of travel
    pair_goal_tolerance_m: float = 0.2  # the prop's centre this near the drop point ends a pair's path [m]
    arm_half_width_m: float = 0.06  # [m] an arm's half width from above (links 0.06-0.07 m, palm 0.12 m)
    pair_progress_rad: float = 0.25  # a turn of the pair this large toward its path counts as progress
    pair_stall_s: float = 4.0  # without progress this long the pair is stuck: it backs off ...
    pair_back_off_speed_m_s: float = 0.12  # ... at this speed ...
    pair_back_off_s: float = 2.5  # ... this long, then plans again ...
    pair_back_off_grace_s: float = 3.0  # ... and is not counted as stuck again for this long after
    formation_along_gain: float = 0.8  # [1/s] speed correction per metre a robot runs ahead
    formation_heading_gain: float = 1.5  # [1/s] turn correction per radian off the pair's heading
    # --- state timeouts ----------------------------------------------------------------------
    locate_s: float = 1.0
    go_to_s: float = 60.0
    pre_grasp_s: float = 5.0
    grasp_s: float = 5.0
    lift_s: float = 4.0
    transport_s: float = 80.0
    # a transport on a planned path may last longer, as long as that path takes (turns in place, a
    # detour round clutter) x `transport_path_slack` + `transport_path_margin_s`, to `transport_max_s`;
    # the slack covers the follower's slow-downs into every corner (a path with many corners takes
    # ~1.5x its runs at cruise speed and its turns at the turn rate: tests/skills/test_lattice.py)
    transport_path_slack: float = 2.0
    transport_path_margin_s: float = 10.0  # [s]
    transport_max_s: float = 150.0  # [s] after the transport began
    place_s: float = 5.0
    release_s: float = 2.0
    retreat_s: float = 5.0
    return_s: float = 80.0
