"""Drive checks of the base under physics: a commanded straight drive and a turn in place.

Used by tests/bench/test_drive.py and `sitrobot bench physics`. The robot stands alone in the arena at
the origin facing +x; the wheels get constant speed commands through their torque-limited velocity
servos, and everything else (traction, casters) is the contact physics.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sitrobot.tasks.cleanup_rescue.domain import ROBOT


@dataclass(frozen=True)
class DriveResult:
    """Measured over the last `window_s` of a run: mean forward speed [m/s], mean yaw rate [rad/s],
    heading change [rad] and sideways drift [m] over the whole run, commanded v [m/s] and omega [rad/s]."""

    speed_m_s: float
    yaw_rate_rad_s: float
    heading_change_rad: float
    lateral_drift_m: float
    displacement_m: float
    commanded_v: float
    commanded_omega: float
    warnings: int

    @property
    def speed_rel_error(self) -> float:
        return abs(self.speed_m_s - self.commanded_v) / abs(self.commanded_v) if self.commanded_v else 0.0

    @property
    def yaw_rate_rel_error(self) -> float:
        if not self.commanded_omega:
            return 0.0
        return abs(self.yaw_rate_rad_s - self.commanded_omega) / abs(self.commanded_omega)


def drive_trial(v: float, omega: float, duration_s: float = 3.0, window_s: float = 1.0) -> DriveResult:
    """Command the twist (v [m/s], omega [rad/s]) for duration_s and measure the base's motion."""
    from sitrobot.world.scene import build_scene

    scene = build_scene([], robots=(ROBOT,))
    physics = scene.physics()
    robot = scene.robots[ROBOT]
    robot.set_pose(physics, position=(0.0, 0.0, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0))
    robot.set_home(physics)
    physics.forward()
    robot.drive(physics, v, omega)  # the robot's own kinematics, the ones the behaviours use
    dt = physics.model.opt.timestep
    n_total, n_window = int(round(duration_s / dt)), int(round(window_s / dt))
    yaws, positions = [], []
    for step in range(n_total):
        physics.step()
        if step >= n_total - n_window - 1:
            x, y, yaw = robot.base_pose(physics)
            yaws.append(yaw)
            positions.append((x, y))
    positions_arr = np.array(positions)
    yaw_unwrapped = np.unwrap(np.array(yaws))
    heading = np.array([np.cos(yaw_unwrapped[:-1]), np.sin(yaw_unwrapped[:-1])]).T
    forward = np.sum(np.diff(positions_arr, axis=0) * heading, axis=1) / dt
    x, y, yaw = robot.base_pose(physics)
    return DriveResult(
        speed_m_s=float(np.mean(forward)),
        yaw_rate_rad_s=float((yaw_unwrapped[-1] - yaw_unwrapped[0]) / (len(yaws) - 1) / dt),
        heading_change_rad=float(yaw),
        lateral_drift_m=float(y),
        displacement_m=float(np.hypot(x, y)),
        commanded_v=float(v),
        commanded_omega=float(omega),
        warnings=int(np.sum(physics.data.warning.number)),
    )
