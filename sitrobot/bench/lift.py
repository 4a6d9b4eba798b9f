"""Lift trials: one or two robots grasp a prop's handles and raise their arms, under physics alone.

This is how the lift capacity C of one robot is measured (models/victim/README.md): the robot stands
with its gripper around `handle_0` (arm poses from the behaviours' mink IK on the robot's own model), closes
the gripper, raises the grasp point by `lift_m` and holds; the prop counts as lifted when none of its
geoms touches the floor at the end. With two robots the second stands facing the first at `handle_1`.
The arm and gripper are driven only through their (torque-limited) actuators: what lifts or fails to
lift is the physics of the arm and the friction grasp. Every function takes the robot by its registered
name (`sitrobot.world.robots`, default the wheeled manipulator) and the grasp point's reach ahead of the
base; `tipping` gives the static moments about the front caster at that grasp (`sitrobot bench lift`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from sitrobot.adapters.robot_io import arm_model, robot_only_model
from sitrobot.errors import SitrobotError
from sitrobot.skills.ik import ArmIK
from sitrobot.tasks.cleanup_rescue.domain import ROLES
from sitrobot.world.props import Prop
from sitrobot.world.robot import WHEELED_MANIPULATOR, RobotSpec, WheeledManipulator

SPEC = WHEELED_MANIPULATOR  # the robot that lifts unless another is named
ROBOT = SPEC.name
GRIPPER_OPEN, GRIPPER_CLOSED = SPEC.gripper_open_m, SPEC.gripper_closed_m

# [kg] One robot's lift capacity: the largest load per gripper that stays held when two robots lift a
# re-weighted hazard_heavy drum 0.3 m (`lift_capacity_sweep` in 0.05 kg steps on MuJoCo 4.2.0: every load
# up to 5.75 kg held, every load from 6.1 kg slipped out, 5.8-6.05 kg either way; on 4.0.1 the band was
# 6.15-6.25 kg). Near C the outcome is not monotonic
# in the load and turns on micro-radian differences of the arm pose, so bisections over 3-10 kg land
# anywhere in that band.
# The friction bound 2 x mu x squeeze / g = 2 x 1.5 x 26 N / g = 8.0 kg is not reached: the pads also
# hold the bar's tilt. Light props (1.0 kg) lie below C, heavy ones (9.0 kg) satisfy M/2 < C < M.
LIFT_CAPACITY_KG = 5.8
GRASP_REACH_M = 0.55  # [m] grasp point ahead of the base origin (0.43 m ahead of the arm's axis)
GRASP_HEIGHT_M = 0.20  # [m] handle height of every prop


# The grasp site's orientation for a top grasp ahead of the base, in the base frame: approach straight
# down (z = -z_base), fingers closing along the base's y axis (y = y_base), so x = -x_base.
TOP_GRASP_IN_BASE = np.diag([-1.0, 1.0, -1.0])


def _spec(robot: str) -> RobotSpec:
    from sitrobot.world.robots import robot_spec

    return robot_spec(robot)


@functools.cache
def _lifter(robot: str = ROBOT) -> WheeledManipulator:
    """The robot whose model the lift's arm poses are solved on (the one `lift_trial` builds)."""
    return WheeledManipulator(spec=_spec(robot))


@functools.cache
def top_grasp_arm_pose(reach_m: float, height_m: float, robot: str = ROBOT) -> tuple[float, ...]:
    """Arm joint values [rad] (the robot's `arm_joints` order) putting grasp_site at (reach, 0, height) in
    the base frame, approach straight down, fingers closing along the base's y axis. SitrobotError if
    unreachable.

    The behaviours' mink IK (`ArmIK` on the arm-only model), solved to convergence from the IK posture:
    a 5-DoF arm reaches this pose exactly, so the posture pull is made negligible (it only picks the
    elbow-up branch) and the tolerances tight."""
    spec = _spec(robot)
    ik = ArmIK(arm_model(_lifter(robot)), spec.grasp_site, spec.arm_joints, spec.base_body,
               posture=spec.ik_posture, posture_cost=1e-8, max_iterations=200, tol_m=1e-6, tol_rad=1e-5,
               warm_start=False)
    target = np.eye(4)
    target[:3, :3] = TOP_GRASP_IN_BASE
    target[:3, 3] = (reach_m, 0.0, height_m)
    result = ik.solve(np.array(spec.ik_posture), target, np.eye(4))
    if not (result.position_error_m < 1e-4 and result.rotation_error_rad < 1e-3):
        raise SitrobotError(f"grasp point ({reach_m}, 0, {height_m}) m is out of {robot}'s reach")
    return tuple(float(v) for v in result.q)


@dataclass(frozen=True)
class LiftResult:
    """Outcome of a lift trial: whether the prop left the floor, how far the grasped handle(s) and the prop
    frame rose [m], the largest handle-to-grasp-site distance at the end [m], how far the prop travelled
    horizontally [m] (a carry), MuJoCo warnings, and the largest pitch of a robot's base [rad] over the
    trial (a base tipping forward onto its front caster pitches by ~0.1 rad; resting, by under 0.01)."""

    lifted: bool
    handle_rise_m: float
    prop_rise_m: float
    handle_slip_m: float
    warnings: int
    travel_m: float = 0.0
    base_pitch_rad: float = 0.0


def lift_trial(kind: str, n_robots: int = 1, mass_kg: float | None = None, lift_m: float = 0.15,
               hold_s: float = 1.0, carry_v: float = 0.0, carry_s: float = 0.0, robot: str = ROBOT,
               reach_m: float = GRASP_REACH_M) -> LiftResult:
    """Grasp `kind` (a PROP_KINDS name, optionally re-weighted to mass_kg) with 1 or 2 robots and lift;
    then, for carry_s [s], drive the robots together along world x at carry_v [m/s] (robot 0 faces +x,
    robot 1 faces it from the far handle), speeding up and slowing down smoothly over 0.5 s each.
    robot: every robot's registered name; reach_m [m]: the grasp point ahead of each base origin."""
    from sitrobot.world.scene import build_scene  # scene imports props; keep the import graph one-way

    if n_robots not in (1, 2):
        raise SitrobotError(f"a lift trial uses 1 or 2 robots, got {n_robots}")
    spec = _spec(robot)
    scene = build_scene([], robots=ROLES[:n_robots], sleep=False, models=(robot,) * n_robots)
    prop = Prop(kind=kind, name="load", mass_kg=mass_kg)
    scene.arena.add_free_entity(prop)
    scene.props.append(prop)
    scene.slots.append(prop)
    physics = scene.physics()

    grasp = np.array(top_grasp_arm_pose(reach_m, GRASP_HEIGHT_M, robot))
    raised = np.array(top_grasp_arm_pose(reach_m, GRASP_HEIGHT_M + lift_m, robot))
    opened, closed = spec.gripper_open_m, spec.gripper_closed_m
    # Prop turned by pi so handle_0 (at its +x) faces robot 0 at the origin; robot 1 faces robot 0.
    handle_local = np.array(physics.bind(prop.handle_sites[0]).pos)
    prop_pos = np.array([reach_m + handle_local[0], 0.0, 0.0])
    prop.set_pose(physics, position=prop_pos, quaternion=(0.0, 0.0, 0.0, 1.0))
    robots = list(scene.robots.values())
    poses = [((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0)),
             ((prop_pos[0] + handle_local[0] + reach_m, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))]
    for lifter, (position, quaternion) in zip(robots, poses, strict=False):
        lifter.set_pose(physics, position=position, quaternion=quaternion)
        lifter.set_home(physics)
        physics.bind(lifter.arm_joints).qpos = grasp
        _command(physics, lifter, grasp, opened)
    physics.forward()
    bases = [lifter.base for lifter in robots]
    pitch = 0.0
    start = np.array(physics.bind(prop.body).xpos)
    start_z = float(start[2])
    handles = prop.handle_sites[:n_robots]
    start_handle_z = physics.bind(handles).xpos[:, 2].copy()

    dt = physics.model.opt.timestep
    phases = [(0.3, None), (0.7, "close"), (1.0, "lift"), (hold_s, "hold")]
    if carry_s > 0:
        phases += [(carry_s, "carry"), (0.5, "hold")]
    for duration, phase in phases:
        steps = max(1, int(round(duration / dt)))
        for k in range(steps):
            for lifter in robots:
                if phase is None:
                    _command(physics, lifter, grasp, opened)
                elif phase == "close":
                    _command(physics, lifter, grasp, closed)
                elif phase == "lift":
                    s = 0.5 - 0.5 * math.cos(math.pi * (k + 1) / steps)  # smooth start and stop
                    _command(physics, lifter, grasp + s * (raised - grasp), closed)
                elif phase == "hold":
                    _command(physics, lifter, raised, closed)
                elif phase == "carry":
                    t = (k + 1) * dt
                    ramp = min(1.0, t / 0.5, max(0.0, (duration - t) / 0.5))
                    _command(physics, lifter, raised, closed)
                    sign = 1.0 if lifter is robots[0] else -1.0  # robot 1 faces -x
                    lifter.drive(physics, sign * carry_v * ramp, 0.0)
            physics.step()
            # the base's pitch: the angle between its z axis and the world's (no yaw or roll here)
            pitch = max(pitch, float(np.max(np.arccos(np.clip(physics.bind(bases).xmat[:, 8], -1.0, 1.0)))))

    slip = max(
        float(np.linalg.norm(physics.bind(h).xpos - physics.bind(r.grasp_site).xpos))
        for h, r in zip(handles, robots, strict=True)
    )
    return LiftResult(
        lifted=_floor_contacts(physics, prop) == 0,
        handle_rise_m=float(np.min(physics.bind(handles).xpos[:, 2] - start_handle_z)),
        prop_rise_m=float(physics.bind(prop.body).xpos[2] - start_z),
        handle_slip_m=slip,
        warnings=int(np.sum(physics.data.warning.number)),
        travel_m=float(np.linalg.norm((np.array(physics.bind(prop.body).xpos) - start)[:2])),
        base_pitch_rad=pitch,
    )


def _command(physics, robot, arm: np.ndarray, gripper: float) -> None:
    physics.bind(robot.arm_actuators).ctrl = arm
    physics.bind(robot.gripper_actuator).ctrl = gripper
    physics.bind(robot.wheel_actuators).ctrl = 0.0


def _floor_contacts(physics, prop: Prop) -> int:
    floor = physics.model.geom("floor").id
    prop_geoms = set(physics.bind(prop.mjcf_model.find_all("geom")).element_id.tolist())
    count = 0
    for contact in physics.data.contact:
        pair = {int(contact.geom1), int(contact.geom2)}
        if floor in pair and pair & prop_geoms:
            count += 1
    return count


def lift_capacity_sweep(
    masses_kg, kind: str = "hazard_heavy", lift_m: float = 0.3, robot: str = ROBOT,
    reach_m: float = GRASP_REACH_M,
) -> list[tuple[float, bool]]:
    """(per-robot load [kg], held) for two-robot lifts of `kind` re-weighted to 2 x each mass."""
    results = []
    for m in masses_kg:
        trial = lift_trial(kind, n_robots=2, mass_kg=2.0 * m, lift_m=lift_m, robot=robot, reach_m=reach_m)
        results.append((float(m), trial.lifted))
    return results


def tipping(load_kg: float, robot: str = ROBOT, reach_m: float = GRASP_REACH_M,
            height_m: float = GRASP_HEIGHT_M + 0.3) -> dict[str, float]:
    """Static moments [kg m] about the front caster's contact line of a robot holding `load_kg` at its
    grasp point (reach_m ahead of the base origin, height_m up, the arm posed by `top_grasp_arm_pose`),
    from the robot's own compiled model: the robot's weight behind the caster against the load beyond it.
    `margin` > 1: the base does not tip (with the load hanging still; a drive's braking adds to it)."""
    spec = _spec(robot)
    model = robot_only_model(_lifter(robot))
    data = mujoco.MjData(model)
    mujoco.mj_resetData(model, data)
    model_joint = [model.joint(name).qposadr[0] for name in spec.arm_joints]
    data.qpos[model_joint] = top_grasp_arm_pose(reach_m, height_m, robot)
    mujoco.mj_forward(model, data)  # free base at the origin, facing +x: the base frame is the world's
    base = model.body(spec.base_body).id
    mass = float(model.body_subtreemass[base])
    com_x = float(data.subtree_com[base][0])
    caster_x = float(data.geom_xpos[model.geom("caster_front").id][0])
    held = mass * (caster_x - com_x)
    tips = load_kg * (reach_m - caster_x)
    return {"robot_mass_kg": mass, "com_behind_caster_m": caster_x - com_x, "load_beyond_caster_m":
            reach_m - caster_x, "restoring_kg_m": held, "tipping_kg_m": tips, "margin": held / tips}
