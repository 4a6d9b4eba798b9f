"""Differential-drive navigation: a unicycle controller on wheel velocities with obstacle avoidance.

Pure numpy; the behaviours read the base pose from physics and write the wheel speeds this module
returns. Conventions: poses are (x [m], y [m], yaw [rad]) in the world frame, yaw measured from +x
counter-clockwise; a twist is (v [m/s] forward, omega [rad/s] counter-clockwise).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from sitrobot.errors import SitrobotError


def _offset(point: Sequence[float], x: float, y: float) -> tuple[float, float]:
    """`point` minus (x, y), as floats [m]."""
    return point[0] - x, point[1] - y


def wrap_angle(angle: float) -> float:
    """`angle` [rad] wrapped into [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def clamp(value: float, low: float, high: float) -> float:
    """`value` limited to [low, high]: float(np.clip(value, low, high)) for one number, without the
    array machinery (~4 us a call, and the drives call it every control step)."""
    return float(min(max(value, low), high))


@dataclass(frozen=True)
class DriveGeometry:
    """The base's wheels: radius [m], track (distance between the wheel centres) [m], speed limit [rad/s]."""

    wheel_radius_m: float
    track_m: float
    max_wheel_speed_rad_s: float

    def __post_init__(self) -> None:
        if min(self.wheel_radius_m, self.track_m, self.max_wheel_speed_rad_s) <= 0:
            raise SitrobotError(f"drive geometry needs positive radius, track and speed limit: {self}")

    def wheel_speeds(self, v: float, omega: float) -> tuple[float, float]:
        """(left, right) wheel speeds [rad/s] for the twist (v [m/s], omega [rad/s]).

        When a wheel would exceed its limit both are scaled by the same factor, which keeps the
        curvature omega / v (so the robot follows the same arc, only slower).
        """
        left = (v - 0.5 * omega * self.track_m) / self.wheel_radius_m
        right = (v + 0.5 * omega * self.track_m) / self.wheel_radius_m
        peak = max(abs(left), abs(right))
        if peak > self.max_wheel_speed_rad_s:
            scale = self.max_wheel_speed_rad_s / peak
            left, right = left * scale, right * scale
        return left, right


class Obstacle(NamedTuple):
    """A disc to keep clear of: centre (x, y) [m] and radius [m] (a named tuple: built for every other
    robot every control step)."""

    x: float
    y: float
    radius: float


@dataclass(frozen=True)
class NavParams:
    """Gains and limits of the unicycle controller.

    max_speed_m_s / max_turn_rad_s: twist limits; k_heading: omega per rad of heading error [1/s];
    slow_radius_m: distance to the goal below which the speed ramps down linearly;
    turn_in_place_rad: heading errors above this rotate on the spot first;
    influence_m: clearance below which an obstacle pushes the robot away [m];
    min_clearance_m: clearance at which the forward speed reaches zero [m];
    avoid_gain: weight of the repulsion relative to the unit goal direction.
    """

    max_speed_m_s: float = 0.6
    max_turn_rad_s: float = 2.0
    k_heading: float = 3.0
    slow_radius_m: float = 0.35
    min_speed_m_s: float = 0.05
    turn_in_place_rad: float = 1.0
    influence_m: float = 0.35
    min_clearance_m: float = 0.03
    avoid_gain: float = 0.6


class UnicycleController:
    """Steers a differential-drive base to points and headings, around disc obstacles.

    Args:
        params: gains and limits.
        robot_radius_m: radius of the disc that bounds the robot (and what it carries) [m].
    """

    def __init__(self, params: NavParams = NavParams(), robot_radius_m: float = 0.3):
        self.params = params
        self.robot_radius_m = robot_radius_m

    def avoidance(self, position: Sequence[float], obstacles: Sequence[Obstacle], goal_dir: Sequence[float]):
        """(push vector (x, y), [(unit vector (x, y) obstacle->robot, clearance [m])]) for the robot disc
        at `position`.

        The push is away from each near obstacle plus a tangential part that turns the robot around it
        on the side of the goal, so a robot does not stall in front of an obstacle on its straight line.
        (Scalar arithmetic: this runs every control step, usually with no obstacle near.)
        """
        p = self.params
        push_x = push_y = 0.0
        gx, gy = float(goal_dir[0]), float(goal_dir[1])
        near: list[tuple[tuple[float, float], float]] = []
        for obstacle in obstacles:
            ox, oy = float(position[0]) - obstacle.x, float(position[1]) - obstacle.y
            distance = math.hypot(ox, oy)
            gap = distance - obstacle.radius - self.robot_radius_m
            if gap >= p.influence_m or distance < 1e-9:
                continue
            ax, ay = ox / distance, oy / distance
            near.append(((ax, ay), gap))
            if ax * gx + ay * gy > 0.3:
                continue  # the obstacle is behind the robot relative to the goal
            weight = p.avoid_gain * (p.influence_m - gap) / p.influence_m
            tx, ty = -ay, ax
            if tx * gx + ty * gy < 0:
                tx, ty = -tx, -ty
            # the radial part grows without bound toward contact, so circling never cuts into it
            radial = p.avoid_gain * 0.15 * (p.influence_m / max(gap, 0.01) - 1.0)
            push_x += weight * 1.5 * tx + (weight + radial) * ax
            push_y += weight * 1.5 * ty + (weight + radial) * ay
        return (push_x, push_y), near

    def drive_to(
        self,
        pose: Sequence[float],
        goal: Sequence[float],
        obstacles: Sequence[Obstacle] = (),
        max_speed_m_s: float | None = None,
    ) -> tuple[float, float, float]:
        """Twist (v, omega) toward the point `goal` and the remaining distance [m]."""
        p = self.params
        x, y, yaw = pose
        dx, dy = float(goal[0]) - x, float(goal[1]) - y
        distance = math.hypot(dx, dy)
        if distance < 1e-9:
            return 0.0, 0.0, 0.0
        goal_dir = (dx / distance, dy / distance)
        push, near = self.avoidance((x, y), obstacles, goal_dir)
        heading = math.atan2(goal_dir[1] + push[1], goal_dir[0] + push[0])
        error = wrap_angle(heading - yaw)
        omega = min(max(p.k_heading * error, -p.max_turn_rad_s), p.max_turn_rad_s)
        top = p.max_speed_m_s if max_speed_m_s is None else max_speed_m_s
        speed = top * min(1.0, max(distance / p.slow_radius_m, p.min_speed_m_s / top))
        cos, sin = math.cos(yaw), math.sin(yaw)
        for away, gap in near:  # slow down when closing in on an obstacle, stop before touching it
            closing = -(cos * away[0] + sin * away[1])
            if closing > 0:
                room = min(max((gap - p.min_clearance_m) / (p.influence_m - p.min_clearance_m), 0.0), 1.0)
                speed *= 1.0 - closing * (1.0 - room)
        if abs(error) > p.turn_in_place_rad:
            speed = 0.0
        else:
            speed *= math.cos(error)
        return speed, omega, distance

    def turn_to(self, pose: Sequence[float], heading: float) -> tuple[float, float, float]:
        """Twist (0, omega) that turns the base in place toward `heading` and the heading error [rad]."""
        p = self.params
        error = wrap_angle(heading - pose[2])
        omega = clamp(p.k_heading * error, -p.max_turn_rad_s, p.max_turn_rad_s)
        return 0.0, omega, error

    def straight(
        self, pose: Sequence[float], line_point: Sequence[float], heading: float, speed: float
    ) -> tuple[float, float]:
        """Twist that drives at `speed` [m/s] (negative: backwards) along the line through `line_point`
        with direction `heading`, steering back onto it (a line-following unicycle law)."""
        p = self.params
        x, y, yaw = pose
        # signed lateral offset of the robot from the line (left positive)
        lateral = -math.sin(heading) * (x - line_point[0]) + math.cos(heading) * (y - line_point[1])
        sign = 1.0 if speed >= 0 else -1.0
        error = wrap_angle(heading - yaw) - sign * math.atan2(2.0 * lateral, 0.3)
        omega = clamp(p.k_heading * wrap_angle(error), -p.max_turn_rad_s, p.max_turn_rad_s)
        return speed * max(0.0, math.cos(wrap_angle(heading - yaw))), omega


def park_pose(
    handle_xy: Sequence[float] | np.ndarray, outward_xy: Sequence[float] | np.ndarray, reach_m: float
) -> tuple[float, float, float]:
    """The base pose (x, y, yaw) from which a handle at `handle_xy` lies `reach_m` straight ahead.

    `outward_xy` is the horizontal direction from the object toward the handle: the robot stands on that
    side, facing back along it, so its arm reaches the handle without crossing the object.
    """
    outward = np.asarray(outward_xy, dtype=float)
    norm = float(np.hypot(*outward))
    if norm < 1e-9:
        raise SitrobotError("park_pose: outward direction is zero")
    outward = outward / norm
    x, y = np.asarray(handle_xy, dtype=float) + reach_m * outward
    return float(x), float(y), math.atan2(-outward[1], -outward[0])


class PathFollower:
    """Pure pursuit along waypoints with the unicycle controller: steers to a point `lookahead_m` ahead
    on the path, the last waypoint being the goal.

    Args:
        controller: the unicycle controller (its params set speeds and gains).
        waypoints: the path's points after the start [m].
        lookahead_m: pursuit distance [m].
    """

    def __init__(self, controller: UnicycleController, waypoints: Sequence[Sequence[float]],
                 lookahead_m: float = 0.5):
        self.controller = controller
        self.waypoints = [(float(w[0]), float(w[1])) for w in waypoints]
        self.lookahead_m = lookahead_m
        self.index = 0

    @property
    def goal(self) -> tuple[float, float]:
        return self.waypoints[-1]

    def step(
        self, pose: Sequence[float], obstacles: Sequence[Obstacle] = (), max_speed_m_s: float | None = None
    ) -> tuple[float, float, float]:
        """Twist (v, omega) and the remaining straight-line distance to the goal [m]."""
        x, y = float(pose[0]), float(pose[1])
        # advance past waypoints already within the lookahead
        last = len(self.waypoints) - 1
        while self.index < last and math.hypot(*_offset(self.waypoints[self.index], x, y)) < self.lookahead_m:
            self.index += 1
        target = self.waypoints[self.index]
        # intermediate targets stay >= lookahead away, so the controller only slows down on the last leg
        v, omega, _ = self.controller.drive_to(pose, target, obstacles, max_speed_m_s)
        return v, omega, math.hypot(self.goal[0] - x, self.goal[1] - y)


def point_twist(
    pose: Sequence[float], offset_m: float, velocity: Sequence[float], max_turn_rad_s: float,
    min_speed_m_s: float = -0.1,
) -> tuple[float, float]:
    """Twist (v, omega) that moves the point `offset_m` [m] ahead of the base with the planar
    `velocity` [m/s] (off-axle point control: for a point ahead of the axle the map is invertible).

    The twist is scaled down as a whole to respect `max_turn_rad_s`, which keeps the point's direction
    of motion; backing up is limited to `min_speed_m_s`.
    """
    yaw = pose[2]
    forward = math.cos(yaw) * velocity[0] + math.sin(yaw) * velocity[1]
    lateral = -math.sin(yaw) * velocity[0] + math.cos(yaw) * velocity[1]
    v, omega = forward, lateral / offset_m
    if abs(omega) > max_turn_rad_s:
        scale = max_turn_rad_s / abs(omega)
        v, omega = v * scale, omega * scale
    return max(v, min_speed_m_s), omega


class PointFollower:
    """Pure pursuit of a path by a point carried `offset_m` ahead of the base (a carried prop):
    the prop, not the base, follows the planned path.

    Args:
        waypoints: the path [m]; speed_m_s: the point's cruise speed; lookahead_m: pursuit distance;
        slow_radius_m: the speed ramps down linearly within this distance of the goal.
    """

    def __init__(self, waypoints: Sequence[Sequence[float]], speed_m_s: float, lookahead_m: float = 0.5,
                 slow_radius_m: float = 0.5, max_turn_rad_s: float = 0.6):
        self.waypoints = [(float(w[0]), float(w[1])) for w in waypoints]
        self.speed_m_s = speed_m_s
        self.lookahead_m = lookahead_m
        self.slow_radius_m = slow_radius_m
        self.max_turn_rad_s = max_turn_rad_s
        self.index = 0

    @property
    def goal(self) -> tuple[float, float]:
        return self.waypoints[-1]

    def step(
        self, pose: Sequence[float], point: Sequence[float], offset_m: float
    ) -> tuple[float, float, float]:
        """Twist (v, omega) for base `pose` whose carried point is at `point`; and the point's distance
        to the goal [m]."""
        px, py = float(point[0]), float(point[1])
        last = len(self.waypoints) - 1
        ahead = self.lookahead_m
        while self.index < last and math.hypot(*_offset(self.waypoints[self.index], px, py)) < ahead:
            self.index += 1
        target = self.waypoints[self.index]
        tx, ty = float(target[0]) - px, float(target[1]) - py
        distance_goal = math.hypot(self.goal[0] - px, self.goal[1] - py)
        norm = math.hypot(tx, ty)
        if norm < 1e-9:
            return 0.0, 0.0, distance_goal
        speed = self.speed_m_s * min(1.0, max(distance_goal / self.slow_radius_m, 0.1))
        v, omega = point_twist(pose, offset_m, (tx / norm * speed, ty / norm * speed), self.max_turn_rad_s)
        return v, omega, distance_goal
