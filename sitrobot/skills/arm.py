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
    # on Python floats: five joints cost numpy's per-call overhead many times over (the same arithmetic)
    goal_list, q_list = goal.tolist(), q_command.tolist()
    if goal_list == q_list:  # there already (the arm stowed while driving: most calls)
        io.command_arm(q_command)
        return q_command, 0.0
    command_list = [q + min(max(g - q, -max_step), max_step) for g, q in zip(goal_list, q_list, strict=True)]
    command = np.array(command_list)
    io.command_arm(command)
    return command, max(abs(g - c) for g, c in zip(goal_list, command_list, strict=True))
