"""One robot's sensors and actuators in a built scene, as flat indices into MuJoCo's arrays.

A behaviour reads the base pose, arm joints, grasp site and finger contacts and writes wheel, arm and
gripper commands every control step; `physics.bind` costs tens of microseconds per call, so the indices
are resolved once here, and the hot path reads and writes views of the MjData arrays (`DataViews`) taken
when the RobotIO is built, so its methods take no `physics`: they act on the one it was built for.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sitrobot.adapters.footprint import base_footprint_half_m
from sitrobot.adapters.views import DataViews, geom_ids
from sitrobot.errors import SitrobotError
from sitrobot.skills.ik import ArmIK, pose_matrix
from sitrobot.skills.navigation import DriveGeometry
from sitrobot.world.robot import RobotSpec


def _compiled_alone(xml: str, assets: dict[str, bytes], base_body: str) -> mujoco.MjModel:
    spec = mujoco.MjSpec.from_string(xml, assets)
    spec.body(base_body).add_freejoint(name="root")  # the entity's base lost its free joint to the arena
    return spec.compile()


# RobotSpec -> its robot-only model: an entity's MJCF is its spec's file with the spec's edit applied
# (its name and paint do not change the kinematics), so one compile serves every entity of a spec;
# serialising the entity's MJCF costs ~80 ms, the compile ~1 ms
_ROBOT_ONLY: dict[RobotSpec, mujoco.MjModel] = {}


def robot_only_model(robot) -> mujoco.MjModel:
    """A robot entity's MJCF as built (a variant's edits included) compiled alone, with a free base:
    its whole body (masses, casters, wheels, fingers), as the lift bench weighs it. Compiled from the
    first entity of each robot spec, then shared."""
    spec: RobotSpec = robot.spec
    model = _ROBOT_ONLY.get(spec)
    if model is None:
        model = _ROBOT_ONLY[spec] = _compiled_alone(*_entity_xml(robot), spec.base_body)
    return model


# RobotSpec -> the base's footprint (half length, half width [m]), from `robot_only_model`
_FOOTPRINTS: dict[RobotSpec, tuple[float, float]] = {}


def robot_footprint_half_m(robot) -> tuple[float, float]:
    """The robot's base footprint (`sitrobot.adapters.footprint`: chassis and tyres, about the base
    origin), from its model compiled alone (`robot_only_model`), where the tyres are there to measure
    even when the scene was compiled without its draw-only geoms (`sitrobot.world.physics_only`).
    The same numbers as the whole scene's model gives (tests/adapters/test_footprint.py)."""
    spec: RobotSpec = robot.spec
    footprint = _FOOTPRINTS.get(spec)
    if footprint is None:
        model = robot_only_model(robot)

        def named(kind: mujoco.mjtObj, name: str, label: str) -> int:
            index = mujoco.mj_name2id(model, kind, name)
            if index < 0:
                raise SitrobotError(f"robot {spec.name!r} has no {label} {name!r}")
            return index

        chassis = named(mujoco.mjtObj.mjOBJ_GEOM, spec.chassis_geom, "chassis geom")
        wheels = [named(mujoco.mjtObj.mjOBJ_BODY, joint.parent.name, "wheel body")
                  for joint in robot.wheel_joints]
        footprint = _FOOTPRINTS[spec] = base_footprint_half_m(
            model, named(mujoco.mjtObj.mjOBJ_BODY, spec.base_body, "base body"), chassis, wheels)
    return footprint


def _entity_xml(robot) -> tuple[str, dict[str, bytes]]:
    root = robot.mjcf_model
    return root.to_xml_string(), {str(k): bytes(v) for k, v in root.get_assets().items()}


# RobotSpec -> its arm-only model (see `arm_model`)
_ARM_ONLY: dict[RobotSpec, mujoco.MjModel] = {}


def arm_model(robot) -> mujoco.MjModel:
    """The robot entity's MJCF as built with only its arm joints (`spec.arm_joints`) left: the base
    fixed at the model's origin, wheels and fingers welded where they stand, no actuators, tendons,
    equalities, sensors or keyframes (they name the joints taken out). The grasp site's pose for given
    arm values is the same as in the whole robot's model; its IK then works on the 5 DoFs it may
    move, instead of freezing the other 10 of the free-base model with equality rows. Compiled once
    per robot spec."""
    spec: RobotSpec = robot.spec
    model = _ARM_ONLY.get(spec)
    if model is None:
        xml, assets = _entity_xml(robot)
        edit = mujoco.MjSpec.from_string(xml, assets)
        for kind in ("actuators", "tendons", "equalities", "sensors", "keys"):
            for element in list(getattr(edit, kind)):
                edit.delete(element)
        arm = set(spec.arm_joints)
        for joint in list(edit.joints):
            if joint.name not in arm:
                edit.delete(joint)
        model = _ARM_ONLY[spec] = edit.compile()
        if model.nv != len(spec.arm_joints):
            raise SitrobotError(f"robot {spec.name!r}: arm model has {model.nv} DoFs, "
                                f"not the {len(spec.arm_joints)} arm joints")
    return model


def make_arm_ik(robot) -> ArmIK:
    """mink IK on the robot's arm (`arm_model`), posture pulled toward its spec's `ik_posture` so
    solutions stay on one branch."""
    spec: RobotSpec = robot.spec
    return ArmIK(arm_model(robot), spec.grasp_site, spec.arm_joints, spec.base_body,
                 posture=spec.ik_posture)


class RobotIO:
    """Indices of one robot (a composer entity with a `spec` and the parts `WheeledManipulator` names:
    base, grasp site, arm, finger and wheel joints and actuators, gripper) in `physics`; reads and writes
    its state through `views` (the physics' `DataViews`, shared by everything built for that physics).
    The robot's numbers (drive, gripper commands, stow pose, radius) come from its spec; its footprint
    and IK model from the model as built for it."""

    def __init__(self, physics, robot, views: DataViews | None = None):
        self.robot = robot
        self.name = robot.mjcf_model.model
        spec: RobotSpec = robot.spec
        self.spec = spec
        self.drive_geometry = DriveGeometry(spec.wheel_radius_m, spec.track_m, spec.max_wheel_speed_rad_s)
        self.radius_m = spec.radius_m  # [m] the disc bounding the base
        self.stow_pose = np.array(spec.stow_pose, dtype=float)  # [rad] the arm folded, while driving empty
        bind = physics.bind
        self.base_id = int(bind(robot.base).element_id)
        self.footprint_half_m = robot_footprint_half_m(robot)  # [m] half length, half width of the base
        self.site_id = int(bind(robot.grasp_site).element_id)
        self.arm_qpos = np.array(bind(robot.arm_joints).qposadr, dtype=int).ravel()
        self.finger_qpos = np.array(bind(robot.finger_joints).qposadr, dtype=int).ravel()
        self.wheel_ctrl = np.array(bind(robot.wheel_actuators).element_id, dtype=int).ravel()
        self.arm_ctrl = np.array(bind(robot.arm_actuators).element_id, dtype=int).ravel()
        self.gripper_ctrl = int(bind(robot.gripper_actuator).element_id)
        self.pad_geoms = np.array(bind(robot.finger_geoms).element_id, dtype=int).ravel()
        self._pad_list = self.pad_geoms.tolist()  # (left, right) as ints, for the contact pairs
        # every geom of this robot (for contact filtering), and those of its gripper (palm + pads)
        self.geoms = geom_ids(physics, robot.mjcf_model)
        self.gripper_geoms = geom_ids(physics, robot.gripper_body)
        self.ik = make_arm_ik(robot)
        self.views = views if views is not None else DataViews(physics)  # one shared per scene is cheaper
        # the base body's rows of xpos and xmat: views that follow the physics as it steps (base_pose is
        # read several times a control step)
        self._base_xpos, self._base_xmat = self.views.xpos[self.base_id], self.views.xmat[self.base_id]
        self.twist = (0.0, 0.0)  # the last commanded (v [m/s], omega [rad/s])

    # --- reading -------------------------------------------------------------------------------
    def base_pose(self) -> tuple[float, float, float]:
        """(x [m], y [m], yaw [rad]) of the base on the floor."""
        xmat = self._base_xmat
        x, y, _ = self._base_xpos.tolist()
        return x, y, math.atan2(xmat[3], xmat[0])

    def base_matrix(self) -> np.ndarray:
        """4x4 world pose of the base body."""
        return pose_matrix(self.views.xpos[self.base_id], self.views.xmat[self.base_id])

    def arm_q(self) -> np.ndarray:
        return self.views.qpos[self.arm_qpos]

    def site_matrix(self) -> np.ndarray:
        """4x4 world pose of the grasp site."""
        return pose_matrix(self.views.site_xpos[self.site_id], self.views.site_xmat[self.site_id])

    def site_frame(self) -> tuple[np.ndarray, np.ndarray]:
        """The grasp site's world rotation (3, 3) and position (3,) [m]: views of MjData, valid until
        the physics steps (copy them to keep them)."""
        return self.views.site_xmat[self.site_id].reshape(3, 3), self.views.site_xpos[self.site_id]

    def gripper_gap(self) -> float:
        """[m] gap between the finger pads."""
        return float(np.sum(self.views.qpos[self.finger_qpos]))

    def pad_contacts(self, geoms: np.ndarray) -> tuple[bool, bool]:
        """Whether the left and right pads each touch one of `geoms` (ids) now."""
        wanted = self.views.geom_set(geoms)
        left_pad, right_pad = self._pad_list
        left = right = False
        for a, b in self.views.contact_pairs():  # (a scan of the few pairs: cheaper than a table)
            if a == left_pad or b == left_pad:
                left = left or (b if a == left_pad else a) in wanted
            if a == right_pad or b == right_pad:
                right = right or (b if a == right_pad else a) in wanted
        return left, right

    # --- writing -------------------------------------------------------------------------------
    def drive(self, v: float, omega: float, dt: float | None = None,
              accel: tuple[float, float] | None = None) -> None:
        """Command the base twist (v [m/s], omega [rad/s]); wheel limits keep the curvature.

        With `dt` [s] and `accel` = (linear [m/s^2], angular [rad/s^2]) limits the change from the
        previous command, so a carried prop is not flung about by a sudden start or turn."""
        if dt is not None and accel is not None:
            dv, dw = accel[0] * dt, accel[1] * dt
            v = self.twist[0] + min(max(v - self.twist[0], -dv), dv)
            omega = self.twist[1] + min(max(omega - self.twist[1], -dw), dw)
        self.twist = (v, omega)
        left, right = self.drive_geometry.wheel_speeds(v, omega)
        ctrl, wheels = self.views.ctrl, self.wheel_ctrl
        ctrl[wheels[0]], ctrl[wheels[1]] = left, right

    def stop(self) -> None:
        self.twist = (0.0, 0.0)
        self.views.ctrl[self.wheel_ctrl] = 0.0

    def command_arm(self, q: np.ndarray) -> None:
        """Arm joint targets [rad] for the position actuators."""
        self.views.ctrl[self.arm_ctrl] = q

    def arm_target(self) -> np.ndarray:
        return self.views.ctrl[self.arm_ctrl]

    def open_gripper(self) -> None:
        self.views.ctrl[self.gripper_ctrl] = self.spec.gripper_open_m

    def close_gripper(self) -> None:
        self.views.ctrl[self.gripper_ctrl] = self.spec.gripper_closed_m
