"""What every behaviour in one scene shares: the robots' and props' indices, the zones, a path planner,
which props are claimed, and the building blocks a behaviour steps (navigation legs, arm tracking).

Built once per physics (`BehaviourContext(scene, physics)`); behaviours made from the same context
see each other's claims, so two robots never go for the same light prop.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sitrobot.errors import SitrobotError
from sitrobot.sim.arena import FLOOR_HALF_EXTENTS, ZONES, Zone
from sitrobot.sim.behaviours.grasp import PropIO
from sitrobot.sim.behaviours.ik import IKResult
from sitrobot.sim.behaviours.navigation import (
    NavParams,
    Obstacle,
    PathFollower,
    PointFollower,
    UnicycleController,
)
from sitrobot.sim.behaviours.planner import Disc, GridPlanner
from sitrobot.sim.behaviours.robot_io import RobotIO
from sitrobot.sim.behaviours.views import DataViews

# action -> (prop category, destination zone): section 4.1's two behaviours
ACTIONS: dict[str, tuple[str, str]] = {"cleanup": ("hazard", "disposal"), "rescue": ("victim", "triage")}

ROBOT_RADIUS_M = 0.34  # [m] disc bounding the base (0.5 x 0.5 m with wheels)
STALL_S = 3.0  # [s] without 5 cm of progress toward a goal counts as stuck
YIELD_GAP_M = 0.4  # [m] the later robot waits while the earlier one is this close ahead
SAFETY_GAP_M = 0.2  # [m] any robot stops rather than drive closer than this to the other one
YIELD_CARRY_GAP_M = 0.7  # [m] the same when either carries a prop (props swing wide in turns)
PARK_YAW_TOLERANCE_RAD = 0.07  # [rad] (4 deg) a park pose reached more askew is approached again
CARRY_RADIUS_M = 0.45  # [m] planning radius while carrying (the prop rides ahead of the base)
# the quarter turn a carried prop sweeps next, in 7 steps (for the turning check of NavLeg)
_SWEEP_ARC = tuple((math.cos(a), math.sin(a)) for a in np.linspace(0.0, math.pi / 2, 7).tolist())


@dataclass(frozen=True)
class BehaviourParams:
    """Speeds [m/s], distances [m], times [s] and limits of the behaviours (defaults tuned for the
    wheeled_manipulator model: wheel speed limit 0.8 m/s, arm reach ~0.55 m)."""

    drive_speed_m_s: float = 0.8  # the wheels' limit (10 rad/s x 0.08 m)
    carry_speed_m_s: float = 0.6
    approach_speed_m_s: float = 0.22
    reach_m: float = 0.52  # handle this far ahead of the base origin when parked
    joint_reach_m: float = 0.60  # the same beside a heavy prop (its body then clears the chassis front)
    approach_back_m: float = 0.35  # the final straight approach starts this far behind the park pose
    pre_grasp_height_m: float = 0.12
    descend_speed_m_s: float = 0.25
    lift_m: float = 0.15
    lift_speed_m_s: float = 0.2
    carry_turn_rad_s: float = 0.6
    carry_accel: tuple[float, float] = (0.4, 0.8)  # [m/s^2], [rad/s^2] limits while carrying
    joint_speed_rad_s: float = 2.0  # rate limit on arm commands
    grasp_attempts: int = 3  # a failed grasp or lift is retried up to this many attempts in all
    replan_s: float = 2.0
    zone_margin_m: float = 0.35  # a dropped prop's footprint stays this far inside the zone
    drop_spacing_m: float = 0.5  # free space kept between a drop point and props already there
    # state timeouts [s]
    locate_s: float = 1.0
    go_to_s: float = 60.0
    pre_grasp_s: float = 5.0
    grasp_s: float = 5.0
    lift_s: float = 4.0
    transport_s: float = 80.0
    place_s: float = 5.0
    release_s: float = 2.0
    retreat_s: float = 5.0
    return_s: float = 80.0


class BehaviourContext:
    """The shared view of one built scene for its behaviours.

    Args:
        scene: a `sitrobot.sim.scene.Scene` (robots and props attached).
        physics: its Physics.
        params: behaviour parameters shared by every behaviour made from this context.
    """

    def __init__(self, scene, physics, params: BehaviourParams = BehaviourParams()):
        from sitrobot.sim.scene import STAGING_POSES

        self.scene = scene
        self.params = params
        self.views = DataViews(physics)  # one contact table per control step for every check
        self.robots = {name: RobotIO(physics, robot, self.views) for name, robot in scene.robots.items()}
        self.props = [PropIO(physics, prop, self.views) for prop in scene.props]
        self.staging = {name: STAGING_POSES.get(name, next(iter(STAGING_POSES.values())))
                        for name in self.robots}
        half_x, half_y = FLOOR_HALF_EXTENTS
        self.planner = GridPlanner((-half_x, half_x, -half_y, half_y), resolution=0.1)
        self.claims: dict[str, str] = {}  # prop name -> robot name(s) that claimed it
        self.carried: dict[str, PropIO] = {}  # robot name -> the prop it holds aloft now
        self.floor_geom = int(physics.model.name2id("floor", "geom"))
        all_gripper_geoms = [io.gripper_geoms for io in self.robots.values()]
        self.gripper_geoms = np.concatenate(all_gripper_geoms) if all_gripper_geoms else np.zeros(0, int)

    def robot(self, name: str) -> RobotIO:
        if name not in self.robots:
            raise SitrobotError(f"no robot named {name!r} in the scene; robots: {', '.join(self.robots)}")
        return self.robots[name]

    @staticmethod
    def action(action: str) -> tuple[str, Zone]:
        """(prop category, destination zone) of an action; SitrobotError naming the known actions."""
        if action not in ACTIONS:
            raise SitrobotError(f"unknown behaviour {action!r}; known: {', '.join(ACTIONS)}")
        category, zone_name = ACTIONS[action]
        return category, ZONES[zone_name]

    def candidates(self, physics, category: str, near: np.ndarray, heavy: bool | None = None) -> list[PropIO]:
        """Unclaimed props of `category` not yet in their destination zone, nearest to `near` first."""
        zone = ZONES[dict(ACTIONS.values())[category]]
        found = [
            p for p in self.props
            if p.category == category and p.name not in self.claims
            and (heavy is None or p.heavy == heavy) and not zone.contains(p.position(physics))
        ]
        return sorted(found, key=lambda p: float(np.hypot(*(p.position(physics)[:2] - near[:2]))))

    def obstacles(self, physics, exclude_props=(), exclude_robots=(), grow: float = 0.05):
        """(rectangles of props, discs of robots) for planning, leaving out the named ones."""
        rects = [p.rect(physics, grow) for p in self.props if p.name not in exclude_props]
        discs = []
        for name, io in self.robots.items():
            if name not in exclude_robots:
                x, y, _ = io.base_pose(physics)
                discs.append(Disc(x, y, ROBOT_RADIUS_M))
        return rects, discs

    def drop_point(self, physics, zone: Zone, start: np.ndarray, footprint_m: float) -> np.ndarray:
        """A point in `zone` where a prop of radius `footprint_m` fits, clear of props already lying in
        the zone, nearest to `start` [m]."""
        margin = footprint_m + self.params.zone_margin_m
        xs = np.arange(zone.x_min + margin, zone.x_max - margin + 1e-9, 0.2)
        ys = np.arange(zone.y_min + margin, zone.y_max - margin + 1e-9, 0.2)
        if len(xs) == 0 or len(ys) == 0:
            return np.array(zone.center)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        points = np.stack([gx.ravel(), gy.ravel()], axis=1)
        ok = np.ones(len(points), dtype=bool)
        for prop in self.props:
            position = prop.position(physics)[:2]
            if zone.contains(position, -1.0):
                radius = math.hypot(prop.half_x, prop.half_y)
                gap = np.hypot(*(points - position).T) - radius - footprint_m
                ok &= gap > self.params.drop_spacing_m
        if ok.any():
            points = points[ok]
        distance = np.hypot(*(points - start[:2]).T)
        return points[int(np.argmin(distance))]


class NavLeg:
    """One planned drive to a goal point: plans on the grid, follows by pure pursuit, replans every
    `replan_s` and when it stops making progress.

    Args:
        context: the shared scene view.
        robot: the driving robot's name.
        goal: (x, y) [m].
        radius_m: the robot's planning radius [m].
        exclude_props: props that are not obstacles (the one carried or about to be grasped).
    """

    def __init__(self, context: BehaviourContext, robot: str, goal, radius_m: float,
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
        self.follower: PathFollower | None = None
        self.planned_at = -math.inf
        self.progress = (math.inf, math.inf)  # (best distance so far, time it was reached)
        self.failed_plans = 0
        self.back_offs = 0
        self.backing_until = -math.inf

    def _point(self, physics, pose) -> np.ndarray:
        """The point brought to the goal: the base (a CarryLeg: the carried prop)."""
        return np.asarray(pose[:2], dtype=float)

    def _plan(self, physics, now: float, pose) -> None:
        rects, discs = self.context.obstacles(physics, self.exclude_props, (self.robot,))
        occupied = self.context.planner.occupancy(rects, discs, self.radius_m)
        path = self.context.planner.plan(pose[:2], self.goal, occupied, start_clearance_m=self.radius_m)
        if path is None:
            self.failed_plans += 1
            path = [tuple(self.goal)]  # no free path: head straight for it and let physics decide
        self.follower = PathFollower(self.controller, path, lookahead_m=0.45)
        self.planned_at = now

    def _follow(self, physics, pose, point) -> tuple[float, float]:
        others = [Obstacle(*self.context.robots[n].base_pose(physics)[:2], ROBOT_RADIUS_M)
                  for n in self.context.robots if n != self.robot]
        v, omega, _ = self.follower.step(pose, others)
        return v, omega

    def step(self, physics, now: float, tolerance_m: float = 0.08, dt: float = 0.05) -> bool:
        """Drive one control step; True when the point is within `tolerance_m` of the goal (then stopped).

        No progress for `STALL_S` means the robot is pushing against something (often the other robot,
        itself stuck): it backs off for a while (longer for the second robot, which breaks the symmetry
        of two robots stuck against each other) and then plans afresh."""
        io = self.context.robots[self.robot]
        pose = io.base_pose(physics)
        point = self._point(physics, pose)
        distance = math.hypot(self.goal[0] - point[0], self.goal[1] - point[1])
        if distance < tolerance_m:
            io.stop(physics)
            return True
        if distance < self.progress[0] - 0.05:
            self.progress = (distance, now)
        if now < self.backing_until:
            if not self._rear_blocked(physics, pose):
                io.drive(physics, -0.15, 0.0, dt, self.accel)
                return False
            self.backing_until = now  # something behind: stop backing (it would be pushed) and replan
            self.progress = (distance, now)
        if now - self.progress[1] > STALL_S:
            rank = list(self.context.robots).index(self.robot)
            self.backing_until = now + 1.5 + 1.5 * rank
            self.progress = (distance, self.backing_until)
            self.follower = None
            self.back_offs += 1
            if not self._rear_blocked(physics, pose):
                io.drive(physics, -0.15, 0.0, dt, self.accel)
                return False
            self.backing_until = now
            self.progress = (distance, now)
        if self.follower is None or now - self.planned_at > self.context.params.replan_s:
            self._plan(physics, now, pose)
        v, omega = self._follow(physics, pose, point)
        if (v > 0 and self._must_yield(physics, pose)) or self._sweep_blocked(physics, pose, v, omega):
            v, omega = 0.0, 0.0
        io.drive(physics, v, omega, dt, self.accel)
        return False

    def _rear_blocked(self, physics, pose, reach_m: float = 0.15) -> bool:
        """Whether a prop (other than the one carried) or the other robot lies within `reach_m` [m]
        behind the base: backing off blind would push it across the floor (a prop set down for a
        regrasp, or the one the other robot is about to grasp)."""
        base = np.asarray(pose[:2], dtype=float)
        rear = base - ROBOT_RADIUS_M * np.array([math.cos(pose[2]), math.sin(pose[2])])
        carried = self.context.carried.get(self.robot)
        for prop in self.context.props:
            if carried is not None and prop.name == carried.name:
                continue
            r = prop.rect(physics, 0.0)
            dx, dy = rear[0] - r.x, rear[1] - r.y
            c, s = math.cos(r.yaw), math.sin(r.yaw)
            lx, ly = abs(c * dx + s * dy) - r.half_x, abs(-s * dx + c * dy) - r.half_y
            if math.hypot(max(lx, 0.0), max(ly, 0.0)) < reach_m:
                return True
        for other, io in self.context.robots.items():
            if other != self.robot:
                x, y, _ = io.base_pose(physics)
                if math.hypot(rear[0] - x, rear[1] - y) < ROBOT_RADIUS_M + reach_m:
                    return True
        return False

    def _footprint(self, physics, robot: str, pose) -> list[tuple[float, float, float]]:
        """Discs covering a robot and the prop it carries: [(x [m], y [m], radius [m])]."""
        discs = [(float(pose[0]), float(pose[1]), ROBOT_RADIUS_M)]
        prop = self.context.carried.get(robot)
        if prop is not None:
            x, y, _ = prop.views.xpos[prop.body_id]
            discs.append((float(x), float(y), math.hypot(prop.half_x, prop.half_y)))
        return discs

    def _sweep_blocked(self, physics, pose, v: float, omega: float) -> bool:
        """While carrying and turning more than driving, whether the other robot or its prop lies in
        the disc the carried prop sweeps round the base (then wait: a swinging prop would hit it)."""
        prop = self.context.carried.get(self.robot)
        if prop is None:
            return False
        px, py, _ = prop.views.xpos[prop.body_id]
        arm_x, arm_y = float(px) - pose[0], float(py) - pose[1]
        prop_radius = math.hypot(prop.half_x, prop.half_y)
        sweep = math.hypot(arm_x, arm_y) + prop_radius
        if abs(omega) * sweep <= abs(v):
            return False
        # only the arc the prop swings through next (a quarter turn in the direction of the turn)
        # matters: a neighbour on the other side is no reason to wait (both robots waiting on each
        # other was a deadlock)
        turn = 1.0 if omega >= 0 else -1.0
        swung = [(pose[0] + c * arm_x - turn * s * arm_y, pose[1] + turn * s * arm_x + c * arm_y)
                 for c, s in _SWEEP_ARC]
        for other in self.context.robots:
            if other == self.robot:
                continue
            other_pose = self.context.robots[other].base_pose(physics)
            for x, y, radius in self._footprint(physics, other, other_pose):
                reach = radius + prop_radius + 0.1
                if any(math.hypot(sx - x, sy - y) < reach for sx, sy in swung):
                    return True
        return False

    def _must_yield(self, physics, pose) -> bool:
        """A traffic rule between the two robots: the later-listed robot waits while a robot listed
        before it (with what it carries) is close ahead of it (closer still when either carries a prop,
        which swings wide in turns); the earlier one plans around it."""
        names = list(self.context.robots)
        mine = self._footprint(physics, self.robot, pose)
        cos, sin = math.cos(pose[2]), math.sin(pose[2])
        for other in names:  # whoever has the right of way: never drive into the other robot
            if other == self.robot:
                continue
            theirs = self._footprint(physics, other, self.context.robots[other].base_pose(physics))
            for x, y, radius in mine:
                for other_x, other_y, other_radius in theirs:
                    dx, dy = other_x - x, other_y - y
                    close = math.hypot(dx, dy) - radius - other_radius < SAFETY_GAP_M
                    if close and dx * cos + dy * sin > 0.0:
                        return True
        for other in names[: names.index(self.robot)]:
            if abs(self.context.robots[other].twist[0]) < 0.05:
                continue  # a robot standing still is an obstacle to plan around, not one to wait for
            theirs = self._footprint(physics, other, self.context.robots[other].base_pose(physics))
            carrying = self.robot in self.context.carried or other in self.context.carried
            limit = YIELD_CARRY_GAP_M if carrying else YIELD_GAP_M
            for x, y, radius in mine:
                for other_x, other_y, other_radius in theirs:
                    dx, dy = other_x - x, other_y - y
                    if dx * cos + dy * sin > 0.0 and math.hypot(dx, dy) - radius - other_radius < limit:
                        return True
        return False


class CarryLeg(NavLeg):
    """A drive that brings a carried prop's centre to a goal: the path is planned for the prop (grown by
    its half-width) and followed by off-axle point control, so the prop, which rides ahead of the base,
    is what keeps clear of the other props."""

    def __init__(self, context: BehaviourContext, robot: str, prop: PropIO, goal, radius_m: float,
                 speed_m_s: float, turn_rad_s: float, accel: tuple[float, float]):
        super().__init__(context, robot, goal, radius_m, (prop.name,), speed_m_s, turn_rad_s, accel)
        self.prop = prop
        self.follower: PointFollower | None = None

    def _point(self, physics, pose) -> np.ndarray:
        return self.prop.position(physics)[:2]

    def _plan(self, physics, now: float, pose) -> None:
        rects, discs = self.context.obstacles(physics, self.exclude_props, (self.robot,))
        occupied = self.context.planner.occupancy(rects, discs, self.radius_m)
        point = self._point(physics, pose)
        path = self.context.planner.plan(point, self.goal, occupied, start_clearance_m=self.radius_m)
        if path is None:
            self.failed_plans += 1
            path = [tuple(self.goal)]
        self.follower = PointFollower(path, self.speed_m_s, lookahead_m=0.5,
                                      max_turn_rad_s=self.controller.params.max_turn_rad_s)
        self.planned_at = now

    def _follow(self, physics, pose, point) -> tuple[float, float]:
        offset = max(0.3, (point[0] - pose[0]) * math.cos(pose[2]) + (point[1] - pose[1]) * math.sin(pose[2]))
        v, omega, _ = self.follower.step(pose, point, offset)
        return v, omega


class ParkManeuver:
    """Drive to a park pose (x, y, yaw) from which the arm reaches a handle: plan and follow a path to a
    point `back_m` behind it, turn to `yaw`, creep straight in along the line, settle.

    Args:
        context: the shared scene view; robot: the robot's name; park: (x [m], y [m], yaw [rad]).
    """

    def __init__(self, context: BehaviourContext, robot: str, park: tuple[float, float, float]):
        self.context = context
        self.robot = robot
        self.park = park
        params = context.params
        x, y, yaw = park
        back_m = params.approach_back_m
        back = np.array([x - back_m * math.cos(yaw), y - back_m * math.sin(yaw)])
        self.leg = NavLeg(context, robot, back, ROBOT_RADIUS_M, speed_m_s=params.drive_speed_m_s)
        self.turner = UnicycleController(NavParams(max_turn_rad_s=1.5))
        self.phase = "path"
        self.phase_s = -math.inf
        self.redos = 0  # approaches done again because the base ended askew

    @property
    def done(self) -> bool:
        return self.phase == "parked"

    def step(self, physics, now: float, dt: float) -> bool:
        """One control step; True once parked (then the wheels are stopped)."""
        io = self.context.robots[self.robot]
        pose = io.base_pose(physics)
        x, y, yaw = self.park
        if self.phase == "path":
            if self.phase_s == -math.inf:
                self.phase_s = now
            near = math.hypot(self.leg.goal[0] - pose[0], self.leg.goal[1] - pose[1])
            # a goal wedged between props may be unreachable to the planner's disc: close enough, late
            # enough, start the straight approach anyway (the IK absorbs a few centimetres)
            if self.leg.step(physics, now, 0.08, dt) or (near < 0.3 and now - self.phase_s > 20.0):
                io.stop(physics)
                self.phase = "align"
        elif self.phase == "align":
            _, omega, error = self.turner.turn_to(pose, yaw)
            io.drive(physics, 0.0, omega)
            if abs(error) < 0.04:
                io.stop(physics)
                self.phase = "approach"
        elif self.phase == "approach":
            # straight in along the park line, slowly; the remaining distance is measured along it
            along = (x - pose[0]) * math.cos(yaw) + (y - pose[1]) * math.sin(yaw)
            speed = float(np.clip(1.5 * along, 0.03, self.context.params.approach_speed_m_s))
            v, omega = self.turner.straight(pose, (x, y), yaw, speed)
            io.drive(physics, v, omega)
            if along < 0.01:
                io.stop(physics)
                # parked askew (the approach began off the line and the line law turned the base to
                # reach it): back out along the line and come in again, since a handle reached at an
                # angle is held askew (in a joint carry the pair's common heading then wrenches it)
                askew = abs(math.remainder(yaw - pose[2], 2 * math.pi)) > PARK_YAW_TOLERANCE_RAD
                if askew and self.redos < 2:
                    self.redos += 1
                    self.phase, self.phase_s = "back_up", now
                else:
                    self.phase, self.phase_s = "settle", now
        elif self.phase == "back_up":
            along = (x - pose[0]) * math.cos(yaw) + (y - pose[1]) * math.sin(yaw)
            v, omega = self.turner.straight(pose, (x, y), yaw, -0.15)
            io.drive(physics, v, omega)
            if along >= self.context.params.approach_back_m or now - self.phase_s > 4.0:
                io.stop(physics)
                self.phase = "align"
        elif self.phase == "settle":
            io.stop(physics)
            if now - self.phase_s > 0.3:
                self.phase = "parked"
        else:
            io.stop(physics)
        return self.done


def track_arm(physics, io: RobotIO, target: np.ndarray, q_command: np.ndarray, max_step: float):
    """One control step of arm motion toward the grasp-site pose `target` (4x4, world): IK from the arm
    values copied from the scene, the command moved toward the solution by at most `max_step` [rad].
    Returns (new command, IK result)."""
    result: IKResult = io.ik.solve(io.arm_q(physics), target, io.base_matrix(physics))
    step = np.minimum(np.maximum(result.q - q_command, -max_step), max_step)  # np.clip, without its overhead
    command = q_command + step
    io.command_arm(physics, command)
    return command, result


def move_joints(physics, io: RobotIO, goal: np.ndarray, q_command: np.ndarray, max_step: float):
    """One control step of joint-space motion toward `goal` [rad]; returns (new command, remaining max
    joint error of the command [rad])."""
    step = np.minimum(np.maximum(goal - q_command, -max_step), max_step)  # np.clip, without its overhead
    command = q_command + step
    io.command_arm(physics, command)
    return command, float(np.abs(goal - command).max())
