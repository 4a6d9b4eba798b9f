"""Arm motion of one robot per control step: toward a grasp-site pose through IK, or toward joint values;
both rate-limit the position-actuator command."""

from __future__ import annotations

import numpy as np

from sitrobot.adapters.robot_io import RobotIO
from sitrobot.skills.ik import IKResult


def track_arm(io: RobotIO, target: np.ndarray, q_command: np.ndarray, max_step: float):
    """One control step of arm motion toward the grasp-site pose `target` (4x4, world): IK from the arm
    values copied from the scene, the command moved toward the solution by at most `max_step` [rad].
    Returns (new command, IK result)."""
    result: IKResult = io.ik.solve(io.arm_q(), target, io.base_matrix())
    step = np.minimum(np.maximum(result.q - q_command, -max_step), max_step)  # np.clip, without its overhead
    command = q_command + step
    io.command_arm(command)
    return command, result


def move_joints(io: RobotIO, goal: np.ndarray, q_command: np.ndarray, max_step: float):
    """One control step of joint-space motion toward `goal` [rad]; returns (new command, remaining max
    joint error of the command [rad])."""
    step = np.minimum(np.maximum(goal - q_command, -max_step), max_step)  # np.clip, without its overhead
    command = q_command + step
    io.command_arm(command)
    return command, float(np.abs(goal - command).max())
