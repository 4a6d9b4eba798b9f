"""Drives of one robot in a scene: a planned leg to a point, a leg that brings a carried prop to a
point, and the park manoeuvre that puts the base where its arm reaches a handle.

Each is stepped once per control step by a behaviour and writes only its own robot's wheel commands;
they read the scene through a `sitrobot.skills.surroundings.Surroundings` (robots, props, planner, what
is carried; the behaviours give their shared context).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from sitrobot.adapters.prop_io import PropIO
from sitrobot.skills import traffic
from sitrobot.skills.lattice import LatticeCosts, LatticeFollower, LatticePlanner
from sitrobot.skills.navigation import (
    NavParams,
    Obstacle,
    PathFollower,
    PointFollower,
    UnicycleController,
    clamp,
)
from sitrobot.skills.planner import Disc, Rect
from sitrobot.skills.surroundings import Surroundings
from sitrobot.world.timing import CONTROL_TIMESTEP_S


def traffic_rules(context: Surroundings) -> traffic.TrafficRules:
    """The traffic rules with the behaviours' parameters."""
    p = context.params
    return traffic.TrafficRules(p.safety_gap_m, p.yield_gap_m, p.yield_carry_gap_m, p.standing_speed_m_s,
                                p.sweep_clearance_m, p.back_off_s)


_NO_PARTNERS: frozenset[str] = frozenset()


def mover(context: Surroundings, robot: str) -> traffic.Mover:
    """The robot `robot` as the traffic rules see it: pose, forward speed, the discs of its base and of
    the prop it carries, its partners."""
    io = context.robots[robot]
    x, y, yaw = io.base_pose()  # (floats)
    prop = context.carried.get(robot)
    if prop is None:
        discs: tuple[traffic.Disc, ...] = ((x, y, io.radius_m),)
    else:
        px, py, _ = prop.views.xpos[prop.body_id].tolist()
        discs = ((x, y, io.radius_m), (px, py, math.hypot(prop.half_x, prop.half_y)))
    v, omega = io.twist
    return traffic.Mover(robot, (x, y, yaw), float(v), discs, prop is not None,
                         context.partners.get(robot, _NO_PARTNERS), float(omega))


def keep_out_discs(context: Surroundings, robot: str, exclude=(), gap: bool = True) -> list[Disc]:
    """The other robots (but `exclude`) and what they carry as planner discs grown by the traffic gap
    plus the grid's half-diagonal (`traffic.keep_out`), so a planned path is one the rule lets it drive;
    `gap` False: their bare footprints."""
    others = [mover(context, name) for name in context.robots if name != robot and name not in exclude]
    rules = traffic_rules(context)
    if not gap:
        rules = dataclasses.replace(rules, safety_gap_m=0.0)
    margin = context.planner.resolution / math.sqrt(2.0)
    return [Disc(*d) for d in traffic.keep_out(mover(context, robot), others, margin, rules)]


class NavLeg:
    """One planned drive to a goal point: plans on the grid, follows by pure pursuit, replans every
    `replan_s` and when it stops making progress.

    Args:
        context: the scene as the drive sees it.
        robot: the driving robot's name.
        goal: (x, y) [m].
        radius_m: the robot's planning radius [m].
        exclude_props: props that are not obstacles (the one carried or about to be grasped).
    """

    def __init__(self, context: Surroundings, robot: str, goal, radius_m: float,
                 exclude_props=(), speed_m_s: float = 0.75, turn_rad_s: float = 2.0,
                 accel: tuple[float, float] = (1.0, 3.0)):
        self.context = context
        self.robot = robot
        self.goal = np.asarray(goal, dtype=float)
        self.radius_m = radius_m
        self.exclude_props = tuple(exclude_props)
        self.speed_m_s = speed_m_s
        self.accel = accel
        self.controller = UnicycleController(
            NavParams(max_speed_m_s=speed_m_s, max_turn_rad_s=turn_rad_s), robot_radius_m=radius_m
        )
        self.follower: PathFollower | PointFollower | None = None  # a CarryLeg's is a PointFollower
        # where the grid finds no way for the robot's bounding disc, a path on the (x, y, heading)
        # lattice for its true shape (`_plan`)
        self.lattice: LatticeFollower | None = None
        self.lattice_planner: LatticePlanner | None = None
        self.planned_at = -math.inf
        self.progress = (math.inf, math.inf)  # (best distance so far, time it was reached)
        self.failed_plans = 0
        self.back_offs = 0
        self.backing_until = -math.inf
        self.rules = traffic_rules(context)  # the params are frozen: the rules hold for the whole leg

    def _point(self, pose) -> np.ndarray:
        """The point brought to the goal: the base (a CarryLeg: the carried prop)."""
        return np.asarray(pose[:2], dtype=float)

    def _left_m(self, pose, distance: float) -> float:
        """What is left to drive [m], the measure of progress: the point's `distance` to the goal (along
        the path on a lattice path, which may lead away from the goal to get round a prop)."""
        return distance if self.lattice is None else self.lattice.remaining_m(pose)

    def _replan_due(self, now: float, pose) -> bool:
        params = self.context.params
        if self.lattice is None:
            return now - self.planned_at > params.replan_s
        return (now - self.planned_at > params.carry_lattice_replan_s or self.lattice.done
                or self.lattice.off_path_m(pose) > params.carry_off_path_m)

    def _has_plan(self) -> bool:
        return self.follower is not None or self.lattice is not None

    def _forget_plan(self) -> None:
        self.follower = self.lattice = None

    def _arrived(self, distance: float) -> bool:
        """At the end of a lattice path and within the lattice's goal tolerance of the goal: arrived
        (the lattice's cells are coarser than a leg's tolerance)."""
        return (self.lattice is not None and self.lattice.done
                and distance <= self.context.params.leg_lattice_tolerance_m)

    def _plan(self, now: float, pose) -> None:
        self.planned_at = now
        path = self._plan_path(pose[:2])
        if path is None:
            # the robot's bounding disc finds no way through (props a little closer than its 0.68 m
            # diameter on either side of a passage its 0.5 m wide base fits through): plan its shape
            lattice = self._lattice_path(pose)
            if lattice is not None and len(lattice) > 1:
                self._follow_lattice(lattice, now)
                return
            self.failed_plans += 1
            path = [tuple(self.goal)]  # no free path: head straight for it and let physics decide
        self.lattice = None
        self.follower = PathFollower(self.controller, path, lookahead_m=self.context.params.leg_lookahead_m)

    def _follow_lattice(self, path, now: float) -> None:
        """Follow the lattice path `path` from now on (turning in place at its corners)."""
        params = self.context.params
        self.lattice = LatticeFollower(path, self.speed_m_s, lookahead_m=params.carry_lattice_lookahead_m,
                                       max_turn_rad_s=self.controller.params.max_turn_rad_s,
                                       blend_rad=params.carry_lattice_blend_rad)
        self.follower = None
        self.progress = (math.inf, now)  # progress is measured along the new path

    def _lattice_parts(self, pose) -> tuple[list[Rect], tuple[float, float]]:
        """The robot's shape as rectangles in its base frame (`pose`: its base now), and the point of
        that frame brought to the goal: its base and its arm as it is now; the base's origin."""
        return _base_and_arm(self.context, self.robot, pose), (0.0, 0.0)

    def _lattice_path(self, pose):
        """The robot's path on the lattice (poses of its base) until the point of `_lattice_parts` lies
        on the goal, or None; around the props (grown by the planner's margin) and the other robots
        kept out by the traffic gap."""
        params = self.context.params
        grow, tolerance = self._lattice_margins()
        robots = tuple(self.context.robots)
        rects, _ = (self.context.obstacles(self.exclude_props, robots) if grow is None
                    else self.context.obstacles(self.exclude_props, robots, grow=grow))
        discs = keep_out_discs(self.context, self.robot)
        x, y, yaw = (float(v) for v in pose)
        parts, carried = self._lattice_parts((x, y, yaw))
        if self.lattice_planner is None:  # one planner: it keeps the props' occupancy between plans
            # the walls kept clear of by the props' margin (a free robot's: none beyond its footprint)
            self.lattice_planner = LatticePlanner(self.context.planner, LatticeCosts(
                turn=params.carry_lattice_turn_cost, max_expansions=params.pair_lattice_expansions),
                wall_clearance_m=grow or 0.0)
        planner = self.lattice_planner
        goal = (float(self.goal[0]), float(self.goal[1]))
        # near its start the robot may graze the margin (it parked within it), not the props themselves
        bare, _ = self.context.obstacles(self.exclude_props, robots, grow=0.0)
        return planner.plan(rects, discs, parts, (x, y, yaw), goal, carried, tolerance,
                            escape_m=params.lattice_escape_m, near_start_rects=bare)

    def _lattice_margins(self) -> tuple[float | None, float]:
        """(what the props are grown by on the lattice [m], None: the planner's usual margin; how near
        the goal its path ends [m])."""
        return None, self.context.params.leg_lattice_tolerance_m

    def _plan_path(self, start) -> list[tuple[float, float]] | None:
        """A path from `start` to the goal around the props and the other robots kept out by the traffic
        gap; where the gap leaves no way (a robot standing in a narrow passage), one around their bare
        footprints: the traffic rule then stops this robot short, and the stall back-off sorts it out."""
        rects, _ = self.context.obstacles(self.exclude_props, tuple(self.context.robots))
        planner = self.context.planner
        path = None
        for gap in (True, False):
            discs = keep_out_discs(self.context, self.robot, gap=gap)
            occupied = planner.occupancy(rects, discs, self.radius_m)
            path = planner.plan(start, self.goal, occupied, start_clearance_m=self.radius_m)
            if path is not None:
                break
        return path

    def _follow(self, pose, point) -> tuple[float, float]:
        if self.lattice is not None:
            return self.lattice.step(pose)
        others = [Obstacle(*io.base_pose()[:2], io.radius_m)
                  for n, io in self.context.robots.items() if n != self.robot]
        assert isinstance(self.follower, PathFollower)  # planned before the first follow
        v, omega, _ = self.follower.step(pose, others)
        return v, omega

    def step(self, now: float, tolerance_m: float = 0.08, dt: float = CONTROL_TIMESTEP_S) -> bool:
        """Drive one control step; True when the point is within `tolerance_m` of the goal (then stopped).

        No progress for `params.stall_s` means the robot is pushing against something (often the other robot,
        itself stuck): it backs off for a while (longer for the second robot, which breaks the symmetry
        of two robots stuck against each other) and then plans afresh."""
        params = self.context.params
        io = self.context.robots[self.robot]
        pose = io.base_pose()
        point = self._point(pose)
        distance = math.hypot(self.goal[0] - point[0], self.goal[1] - point[1])
        if distance < tolerance_m or self._arrived(distance):
            io.stop()
            return True
        distance_left = self._left_m(pose, distance)
        if distance_left < self.progress[0] - params.progress_m:
            self.progress = (distance_left, now)
        if now < self.backing_until:
            if not self.rear_blocked(pose):
                io.drive(-params.back_off_speed_m_s, 0.0, dt, self.accel)
                return False
            self.backing_until = now  # something behind: stop backing (it would be pushed) and replan
            self.progress = (distance_left, now)
        if now - self.progress[1] > params.stall_s:
            ranked = list(self.context.robots)
            self.backing_until = now + traffic.back_off_s(self.robot, ranked, self.rules)
            self.progress = (distance_left, self.backing_until)
            self._forget_plan()
            self.back_offs += 1
            if not self.rear_blocked(pose):
                io.drive(-params.back_off_speed_m_s, 0.0, dt, self.accel)
                return False
            self.backing_until = now
            self.progress = (distance_left, now)
        if not self._has_plan() or self._replan_due(now, pose):
            self._plan(now, pose)
        v, omega = self._obey_traffic(pose, *self._follow(pose, point))
        io.drive(v, omega, dt, self.accel)
        return False

    def _obey_traffic(self, pose, v: float, omega: float) -> tuple[float, float]:
        """(v [m/s], omega [rad/s]) after the traffic rules (`sitrobot.skills.traffic`), all read from one
        snapshot of the robots this control step: a robot that must wait backs away instead where it
        stands in the swing of a carrier it waits for (`must_give_way`, when nothing is right behind),
        else stops (`must_wait`); a carrier also stops while its prop's swing is blocked. The other
        robots are read only where a rule asks about them: driving forward, or carrying."""
        me = mover(self.context, self.robot)
        if v <= 0 and not me.carrying:
            return v, omega
        # a robot too far away for any rule to mind (`traffic.beyond_reach`) is left out: the same answers
        own_reach = traffic.reach_m(me.pose, me.footprint)
        movers = [me if name == self.robot else mover(self.context, name) for name in self.context.robots
                  if name == self.robot or not self._beyond_reach(me, own_reach, name)]
        if v > 0:
            ranked = traffic.right_of_way(movers)
            if traffic.must_wait(me, ranked, self.rules):
                if traffic.must_give_way(me, ranked, self.rules) and not self.rear_blocked(pose):
                    # make room for a carrier that must turn
                    return -self.context.params.back_off_speed_m_s, 0.0
                return 0.0, 0.0
        if me.carrying:
            others = [m for m in movers if m.name != self.robot]  # (in any order: is any in the way?)
            swing = self._swing_rad(pose)
            if traffic.sweep_blocked(me, me.footprint[1], v, omega, others, self.rules, swing):
                return 0.0, 0.0
        return v, omega

    def _beyond_reach(self, me: traffic.Mover, own_reach_m: float, name: str) -> bool:
        """Whether robot `name` (and what it carries) is too far from `me` (its discs within
        `own_reach_m` of its base) for the traffic rules to mind, read without building its mover: its
        base and the reach of its discs as `mover` makes them."""
        io = self.context.robots[name]
        x, y, _ = io.base_pose()
        reach = io.radius_m
        prop = self.context.carried.get(name)
        if prop is not None:
            px, py, _ = prop.views.xpos[prop.body_id].tolist()
            reach = max(reach, math.hypot(px - x, py - y) + math.hypot(prop.half_x, prop.half_y))
        return traffic.beyond_reach(me, (x, y), reach, self.rules, own_reach_m)

    def _swing_rad(self, pose) -> float:
        """How far [rad] a carried prop swings in the turn the base makes now: a quarter turn, unless
        the leg knows better."""
        return 0.5 * math.pi

    def rear_blocked(self, pose, props: bool = True) -> bool:
        """Whether a prop (other than the one carried; `props` False: none) or the other robot lies
        within `rear_reach_m` [m] behind the base: backing off blind would push it across the floor (a
        prop set down for a regrasp, or the one the other robot is about to grasp)."""
        reach_m = self.context.params.rear_reach_m
        own_radius = self.context.robots[self.robot].radius_m
        rear_x = float(pose[0]) - own_radius * math.cos(pose[2])  # (floats: asked every step of a back-off)
        rear_y = float(pose[1]) - own_radius * math.sin(pose[2])
        carried = self.context.carried.get(self.robot)
        for prop in self.context.props if props else ():
            if carried is not None and prop.name == carried.name:
                continue
            x, y, _ = prop.views.xpos[prop.body_id].tolist()  # `prop.rect()`, without building it
            yaw = prop.yaw()
            dx, dy = rear_x - x, rear_y - y
            c, s = math.cos(yaw), math.sin(yaw)
            lx, ly = abs(c * dx + s * dy) - prop.half_x, abs(-s * dx + c * dy) - prop.half_y
            if math.hypot(max(lx, 0.0), max(ly, 0.0)) < reach_m:
                return True
        for other, io in self.context.robots.items():
            if other != self.robot:
                x, y, _ = io.base_pose()
                if math.hypot(rear_x - x, rear_y - y) < io.radius_m + reach_m:
                    return True
        return False


SWING_MARGIN_RAD = 0.2  # [rad] added to what is left of a turn in place, for the traffic rule's check


class CarryLeg(NavLeg):
    """A drive that brings a carried prop's centre to a goal. It plans on the (x, y, heading) lattice by
    the robot's true shape with the prop (`sitrobot.skills.lattice`: base, arm and prop, which rides
    ahead of the base and swings wide in a turn) and follows that path; where the lattice finds none, it
    plans the prop's centre on the grid (grown by `radius_m`) and follows it by off-axle point control."""

    def __init__(self, context: Surroundings, robot: str, prop: PropIO, goal, radius_m: float,
                 speed_m_s: float, turn_rad_s: float, accel: tuple[float, float]):
        super().__init__(context, robot, goal, radius_m, (prop.name,), speed_m_s, turn_rad_s, accel)
        self.prop = prop

    def _point(self, pose) -> np.ndarray:
        return self.prop.position()[:2]

    def _arrived(self, distance: float) -> bool:
        return False  # the prop's centre, not the base, is brought to the goal: within `tolerance_m`

    def _swing_rad(self, pose) -> float:
        # turning in place at a corner of its lattice path, the prop swings what is left of that turn
        left = self.lattice.turn_left_rad(pose) if self.lattice is not None else None
        return super()._swing_rad(pose) if left is None else left + SWING_MARGIN_RAD

    def _plan(self, now: float, pose) -> None:
        self.planned_at = now
        path = self._lattice_path(pose)
        if path is not None and len(path) > 1:
            self._follow_lattice(path, now)
            return
        self.lattice = None
        disc_path = self._plan_path(self._point(pose))
        if disc_path is None:
            self.failed_plans += 1
            disc_path = [tuple(self.goal)]
        self.follower = PointFollower(disc_path, self.speed_m_s,
                                      lookahead_m=self.context.params.carry_lookahead_m,
                                      max_turn_rad_s=self.controller.params.max_turn_rad_s)

    def _lattice_parts(self, pose) -> tuple[list[Rect], tuple[float, float]]:
        """The base, the arm and the prop in hand (its centre is brought to the goal)."""
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        prop = self.prop.rect()
        carried = Rect(c * (prop.x - x) + s * (prop.y - y), -s * (prop.x - x) + c * (prop.y - y),
                       prop.yaw - yaw, prop.half_x, prop.half_y)
        return [*_base_and_arm(self.context, self.robot, pose), carried], (carried.x, carried.y)

    def _lattice_margins(self) -> tuple[float | None, float]:
        # props grown by what the prop strays from the path in a turn; the prop's centre near the goal
        params = self.context.params
        return params.carry_lattice_clearance_m, params.pair_goal_tolerance_m

    def _follow(self, pose, point) -> tuple[float, float]:
        if self.lattice is not None:
            return self.lattice.step(pose)
        ahead = (point[0] - pose[0]) * math.cos(pose[2]) + (point[1] - pose[1]) * math.sin(pose[2])
        offset = max(self.context.params.carry_min_offset_m, ahead)
        assert isinstance(self.follower, PointFollower)  # planned before the first follow
        v, omega, _ = self.follower.step(pose, point, offset)
        return v, omega


def _base_and_arm(context: Surroundings, robot: str, pose) -> list[Rect]:
    """A robot's base and its arm as it is now (a bar from the base's centre to the grasp site), as
    rectangles in the frame of its base at `pose` (x [m], y [m], yaw [rad])."""
    io = context.robots[robot]
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)

    def local(px: float, py: float) -> tuple[float, float]:
        return c * (px - x) + s * (py - y), -s * (px - x) + c * (py - y)

    half_length, half_width = io.footprint_half_m
    grip = io.site_matrix()[:2, 3]
    arm = float(np.hypot(grip[0] - x, grip[1] - y))
    return [Rect(0.0, 0.0, 0.0, half_length, half_width),
            Rect(*local(0.5 * (grip[0] + x), 0.5 * (grip[1] + y)),
                 math.atan2(grip[1] - y, grip[0] - x) - yaw, 0.5 * arm, context.params.arm_half_width_m)]


class ParkManeuver:
    """Drive to a park pose (x, y, yaw) from which the arm reaches a handle: back straight out of the
    props' grown footprints if it starts inside one, plan and follow a path to a point `back_m` behind
    the park pose, turn to `yaw`, creep straight in along the line, settle.

    A re-park starts where the last approach ended, often inside the grown footprint of the very prop it
    parks at (the planner's disc finds no way out of there, and heading straight for the goal would
    push the prop aside): it first backs out along its heading, the way it came in.

    Args:
        context: the scene as the drive sees it; robot: the robot's name; park: (x [m], y [m], yaw [rad]).
    """

    def __init__(self, context: Surroundings, robot: str, park: tuple[float, float, float]):
        self.context = context
        self.robot = robot
        self.park = park
        params = context.params
        x, y, yaw = park
        back_m = params.approach_back_m
        back = np.array([x - back_m * math.cos(yaw), y - back_m * math.sin(yaw)])
        radius = context.robots[robot].radius_m
        self.leg = NavLeg(context, robot, back, radius, speed_m_s=params.drive_speed_m_s)
        self.turner = UnicycleController(NavParams(max_turn_rad_s=params.park_turn_rate_rad_s))
        self.phase = "leave"
        self.phase_s = -math.inf
        self._leave: tuple[float, float, float, float] | None = None  # (x, y, yaw [rad], distance [m])
        self.redos = 0  # approaches done again because the base ended askew
        self._approach_best = (math.inf, -math.inf)  # (least distance still to go [m], when reached [s])

    def leave_distance_m(self, pose) -> float:
        """How far [m] the robot at `pose` must back straight out for its disc to stand clear of the
        props' grown footprints as the planner sees them (spots a grid cell apart); 0 where it already
        does, or where no spot within `park_leave_max_m` behind it is clear (it then plans from where it
        stands)."""
        params = self.context.params
        radius = self.context.robots[self.robot].radius_m
        rects, _ = self.context.obstacles(self.leg.exclude_props, tuple(self.context.robots))
        planner = self.context.planner
        back = -np.array([math.cos(pose[2]), math.sin(pose[2])])
        step = planner.resolution  # a spot per cell
        distances = np.arange(0.0, params.park_leave_max_m + 0.1 * step, step)  # (past the last spot)
        cells = [planner.cell(np.asarray(pose[:2]) + distance * back) for distance in distances]
        occupied = planner.occupied_cells(cells, rects, [], radius)
        if not occupied[0]:
            return 0.0
        return next((float(d) for d, taken in zip(distances, occupied, strict=True) if not taken), 0.0)

    def _left_footprints(self, now: float, pose) -> bool:
        """Back out of the grown footprints (`leave_distance_m`) for one control step; True once out,
        once something lies right behind, or after `park_back_up_s`."""
        params = self.context.params
        io = self.context.robots[self.robot]
        if self._leave is None:
            self._leave = (float(pose[0]), float(pose[1]), float(pose[2]), self.leave_distance_m(pose))
            self.phase_s = now
        x0, y0, yaw0, distance = self._leave
        backed = (x0 - pose[0]) * math.cos(yaw0) + (y0 - pose[1]) * math.sin(yaw0)
        if (backed >= distance or now - self.phase_s > params.park_back_up_s
                or self.leg.rear_blocked(pose)):
            io.stop()
            self.phase_s = -math.inf  # the path phase's clock starts with it
            return True
        v, omega = self.turner.straight(pose, (x0, y0), yaw0, -params.park_back_up_speed_m_s)
        io.drive(v, omega)
        return False

    def blocked(self, now: float) -> str:
        """Why this park pose looks out of reach ('' while it does not): the planner found no way to the
        approach's start `park_failed_plans` times, the robot is not there after `park_path_s`, or its
        straight approach gained nothing for `park_approach_stall_s` (pushing against something)."""
        params = self.context.params
        if self.phase == "path":
            if self.leg.failed_plans >= params.park_failed_plans:
                return f"no way to the approach after {self.leg.failed_plans} plans"
            if self.phase_s > -math.inf and now - self.phase_s > params.park_path_s:
                return f"not at the approach after {params.park_path_s:.0f} s"
        if self.phase == "approach" and now - self._approach_best[1] > params.park_approach_stall_s:
            return f"the straight approach stalled for {params.park_approach_stall_s:.0f} s"
        return ""

    @property
    def done(self) -> bool:
        return self.phase == "parked"

    def step(self, now: float, dt: float) -> bool:
        """One control step; True once parked (then the wheels are stopped)."""
        params = self.context.params
        io = self.context.robots[self.robot]
        pose = io.base_pose()
        x, y, yaw = self.park
        if self.phase == "leave":
            if not self._left_footprints(now, pose):
                return False
            self.phase = "path"
        if self.phase == "path":
            if self.phase_s == -math.inf:
                self.phase_s = now
            near = math.hypot(self.leg.goal[0] - pose[0], self.leg.goal[1] - pose[1])
            # a goal wedged between props may be unreachable to the planner's disc: close enough, late
            # enough, start the straight approach anyway (the IK absorbs a few centimetres)
            late = near < params.park_near_m and now - self.phase_s > params.park_give_up_s
            if self.leg.step(now, params.park_tolerance_m, dt) or late:
                io.stop()
                self.phase = "align"
        elif self.phase == "align":
            _, omega, error = self.turner.turn_to(pose, yaw)
            io.drive(0.0, omega)
            if abs(error) < params.park_align_rad:
                io.stop()
                self.phase = "approach"
                self._approach_best = (math.inf, now)
        elif self.phase == "approach":
            # straight in along the park line, slowly; the remaining distance is measured along it
            along = (x - pose[0]) * math.cos(yaw) + (y - pose[1]) * math.sin(yaw)
            if along < self._approach_best[0] - params.progress_m:
                self._approach_best = (along, now)
            speed = clamp(params.approach_gain * along, params.approach_min_speed_m_s,
                          params.approach_speed_m_s)
            v, omega = self.turner.straight(pose, (x, y), yaw, speed)
            io.drive(v, omega)
            if along < params.parked_m:
                io.stop()
                # parked askew (the approach began off the line and the line law turned the base to
                # reach it): back out along the line and come in again, since a handle reached at an
                # angle is held askew (in a joint carry the pair's common heading then wrenches it)
                askew = abs(math.remainder(yaw - pose[2], 2 * math.pi)) > params.park_yaw_tolerance_rad
                if askew and self.redos < params.park_redos:
                    self.redos += 1
                    self.phase, self.phase_s = "back_up", now
                else:
                    self.phase, self.phase_s = "settle", now
        elif self.phase == "back_up":
            along = (x - pose[0]) * math.cos(yaw) + (y - pose[1]) * math.sin(yaw)
            v, omega = self.turner.straight(pose, (x, y), yaw, -params.park_back_up_speed_m_s)
            io.drive(v, omega)
            if along >= params.approach_back_m or now - self.phase_s > params.park_back_up_s:
                io.stop()
                self.phase = "align"
        elif self.phase == "settle":
            io.stop()
            if now - self.phase_s > params.park_settle_s:
                self.phase = "parked"
        else:
            io.stop()
        return self.done
