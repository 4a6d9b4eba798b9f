"""Navigation mathematics: wheel kinematics, the unicycle law in closed loop, avoidance, parking."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sitrobot.skills.navigation import (
    DriveGeometry,
    NavParams,
    Obstacle,
    UnicycleController,
    park_pose,
    wrap_angle,
)

GEOM = DriveGeometry(wheel_radius_m=0.08, track_m=0.4, max_wheel_speed_rad_s=10.0)


def twist(left: float, right: float) -> tuple[float, float]:
    """The base twist (v [m/s], omega [rad/s]) that wheel speeds [rad/s] produce (forward kinematics)."""
    v = 0.5 * (left + right) * GEOM.wheel_radius_m
    return v, (right - left) * GEOM.wheel_radius_m / GEOM.track_m


@given(st.floats(-0.7, 0.7), st.floats(-3.0, 3.0))
def test_wheel_speeds_invert_twist_or_keep_curvature(v, omega):
    left, right = GEOM.wheel_speeds(v, omega)
    assert max(abs(left), abs(right)) <= GEOM.max_wheel_speed_rad_s + 1e-9
    v2, w2 = twist(left, right)
    scale = v2 / v if abs(v) > 1e-6 else (w2 / omega if abs(omega) > 1e-6 else 1.0)
    assert 0 < scale <= 1 + 1e-9
    assert v2 == pytest.approx(scale * v, abs=1e-9) and w2 == pytest.approx(scale * omega, abs=1e-9)


@given(st.floats(-100, 100))
def test_wrap_angle_range_and_equivalence(a):
    w = wrap_angle(a)
    assert -math.pi <= w < math.pi
    assert math.cos(w) == pytest.approx(math.cos(a), abs=1e-9)
    assert math.sin(w) == pytest.approx(math.sin(a), abs=1e-9)


def simulate(controller, pose, goal, obstacles=(), steps=800, dt=0.02):
    """Integrate unicycle kinematics through the wheel model; returns the trajectory."""
    x, y, yaw = pose
    path = [(x, y)]
    for _ in range(steps):
        v, omega, distance = controller.drive_to((x, y, yaw), goal, obstacles)
        v, omega = twist(*GEOM.wheel_speeds(v, omega))
        x += v * math.cos(yaw) * dt
        y += v * math.sin(yaw) * dt
        yaw += omega * dt
        path.append((x, y))
        if distance < 0.02:
            break
    return np.array(path)


def test_reaches_goal_behind_it():
    path = simulate(UnicycleController(), (0.0, 0.0, 0.0), (-2.0, 1.0))
    assert np.hypot(*(path[-1] - [-2.0, 1.0])) < 0.03


def test_goes_around_an_obstacle_on_the_straight_line():
    controller = UnicycleController(NavParams(), robot_radius_m=0.3)
    obstacle = Obstacle(1.5, 0.02, 0.25)
    path = simulate(controller, (0.0, 0.0, 0.0), (3.0, 0.0), [obstacle], steps=1500)
    assert np.hypot(*(path[-1] - [3.0, 0.0])) < 0.03
    gaps = np.hypot(path[:, 0] - obstacle.x, path[:, 1] - obstacle.y) - obstacle.radius - 0.3
    assert gaps.min() > 0.0  # never touched it


def test_turn_to_points_the_right_way():
    controller = UnicycleController()
    assert controller.turn_to((0, 0, 0.0), 1.0)[1] > 0
    assert controller.turn_to((0, 0, 0.0), -1.0)[1] < 0
    assert controller.turn_to((0, 0, 3.0), -3.0)[1] > 0  # the short way round, across pi


def test_park_pose_faces_the_handle_at_reach():
    x, y, yaw = park_pose((1.0, 2.0), (0.0, -2.0), 0.45)
    assert (x, y) == pytest.approx((1.0, 1.55))
    assert yaw == pytest.approx(math.pi / 2)
    ahead = np.array([x + 0.45 * math.cos(yaw), y + 0.45 * math.sin(yaw)])
    assert ahead == pytest.approx([1.0, 2.0])
