"""The wheeled mobile manipulator as a dm_control composer Entity (model: models/wheeled_manipulator).

Attach it twice with different names (`WheeledManipulator(name="operator")`): PyMJCF prefixes every
element with `<name>/`, so the same MJCF names (below) serve both robots. The MJCF's free joint and
`home` keyframe are removed on load because PyMJCF only allows a free joint at the top level: the arena
adds one to the attachment frame (`arena.add_free_entity(robot)`), and `set_home` puts the joints at
the keyframe's values.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from dm_control import composer, mjcf
from dm_control.composer.observation import observable

from sitrobot.errors import SitrobotError
from sitrobot.world.assets import model_path


@dataclass(frozen=True)
class RobotSpec:
    """What the skills and adapters need to know of a robot model beyond its MJCF: the numbers a
    differential-drive mobile manipulator's behaviours depend on, and the names of its parts.

    model_folder / model_file: the robot's MJCF, `models/<model_folder>/<model_file>`; it compiles alone
        (free base) for the IK's robot-only model.
    wheel_radius_m [m], track_m [m] (between the wheel centres), max_wheel_speed_rad_s [rad/s] (the
        wheel actuators' ctrlrange): the drive's kinematics.
    radius_m [m]: the disc bounding the base, for planning and keeping robots apart.
    chassis_geom: the base's chassis geom; with the wheels' tyres it gives the base's footprint, its
        true shape for planning where the bounding disc is too coarse (two robots carrying a prop), read
        from the compiled model (`sitrobot.adapters.footprint`, `RobotIO.footprint_half_m`).
    gripper_open_m / gripper_closed_m [m]: gripper actuator commands for open and for closed (mean
        finger opening; the gap is twice it).
    arm_joints: the arm's joints (and its position actuators, same names), base to wrist.
    grasp_site / base_body / gripper_body: the site between the fingertips, the base body (whose pose
        the IK takes), the body whose subtree holds the gripper's geoms.
    stow_pose [rad]: the arm folded over the base (the model's `home` keyframe), while driving empty.
    ik_posture [rad]: the arm pose the IK is pulled toward (keeps solutions on one branch).
    name: the robot's name in the robot registry (`sitrobot.world.robots`), in trials and results.
    reach_m [m]: a lone robot parks with the handle it grasps this far ahead of its base origin.
    joint_reach_m [m]: the same for each robot of a pair beside a heavy prop (its body then clears the
        chassis front); two robots carry together only with the same value.
    grasp_window_m [m]: where a handle may lie ahead of the base origin for a person's grasp (teleop).
    edit: a change made to the base MJCF once loaded (a variant: `sitrobot.world.robots.variant`), or
        None; the IK and everything else read the model as edited, never the file.
    card: where the robot's model card is (a README and its section).
    """

    model_folder: str
    model_file: str
    wheel_radius_m: float
    track_m: float
    max_wheel_speed_rad_s: float
    radius_m: float
    gripper_open_m: float
    gripper_closed_m: float
    arm_joints: tuple[str, ...]
    grasp_site: str
    base_body: str
    gripper_body: str
    stow_pose: tuple[float, ...]
    ik_posture: tuple[float, ...]
    chassis_geom: str = "chassis"
    name: str = "wheeled_manipulator"
    reach_m: float = 0.52
    joint_reach_m: float = 0.60
    grasp_window_m: tuple[float, float] = (0.30, 0.72)
    edit: Callable[[Any], None] | None = None
    card: str = "models/wheeled_manipulator/README.md"

    def __post_init__(self) -> None:
        if min(self.wheel_radius_m, self.track_m, self.max_wheel_speed_rad_s, self.radius_m,
               self.reach_m, self.joint_reach_m, *self.grasp_window_m) <= 0:
            raise SitrobotError("robot spec needs positive wheel radius, track, wheel speed, radius, "
                                f"reaches and grasp window: {self}")
        if not self.name or "/" in self.name:
            raise SitrobotError(f"robot spec needs a name without '/': {self.name!r}")
        for what in ("stow_pose", "ik_posture"):
            if len(getattr(self, what)) != len(self.arm_joints):
                raise SitrobotError(f"robot spec {what} needs one value per arm joint {self.arm_joints}")

    @property
    def model_path(self) -> Path:
        """The robot's MJCF file; SitrobotError if it is missing."""
        return model_path(self.model_folder, self.model_file)


# models/wheeled_manipulator (its README gives the dimensions and limits these come from)
WHEELED_MANIPULATOR = RobotSpec(
    model_folder="wheeled_manipulator",
    model_file="wheeled_manipulator.xml",
    wheel_radius_m=0.08,
    track_m=0.46,
    max_wheel_speed_rad_s=10.0,
    radius_m=0.34,  # 0.5 x 0.5 m with the wheels
    gripper_open_m=0.045,
    gripper_closed_m=0.0,  # on a 3 cm handle the fingers then squeeze with 26 N per pad
    arm_joints=("arm_yaw", "shoulder", "elbow", "wrist_pitch", "wrist_roll"),
    grasp_site="grasp_site",
    base_body="base",
    gripper_body="gripper",
    stow_pose=(0.0, -0.6, 2.4, 1.2, 0.0),
    ik_posture=(0.0, 0.8, 1.2, 1.2, 0.0),  # reaching forward, elbow up
)

WHEEL_JOINTS = ("left_wheel", "right_wheel")
FINGER_JOINTS = ("left_finger", "right_finger")
WHEEL_ACTUATORS = ("left_wheel", "right_wheel")
GRIPPER_ACTUATOR = "gripper"

# Robot colours (rgba) in the order a scene attaches its robots (blue, magenta): the chassis and arm
# links are painted with it.
ROBOT_PAINTS: tuple[tuple[float, float, float, float], ...] = (
    (0.15, 0.35, 0.85, 1.0),
    (0.85, 0.3, 0.65, 1.0),
)


class WheeledManipulatorObservables(composer.Observables):
    """Base pose and velocity (world frame), arm joints, gripper opening, finger contacts, camera."""

    @composer.observable
    def base_position(self):
        """[m] position of the base frame (on the floor, between the wheels)."""
        return observable.MJCFFeature("sensordata", self._entity.mjcf_model.find("sensor", "base_pos"))

    @composer.observable
    def base_quaternion(self):
        """(w, x, y, z) orientation of the base."""
        return observable.MJCFFeature("sensordata", self._entity.mjcf_model.find("sensor", "base_quat"))

    @composer.observable
    def base_linear_velocity(self):
        """[m/s] linear velocity of the base frame, world axes."""
        return observable.MJCFFeature("sensordata", self._entity.mjcf_model.find("sensor", "base_linvel"))

    @composer.observable
    def base_angular_velocity(self):
        """[rad/s] angular velocity of the base, world axes."""
        return observable.MJCFFeature("sensordata", self._entity.mjcf_model.find("sensor", "base_angvel"))

    @composer.observable
    def arm_joint_positions(self):
        """[rad] arm joints in the order of `spec.arm_joints`."""
        return observable.MJCFFeature("qpos", self._entity.arm_joints)

    @composer.observable
    def gripper_opening(self):
        """[m] gap between the finger pads (sum of both finger joints)."""
        joints = self._entity.finger_joints
        return observable.Generic(lambda physics: np.array([np.sum(physics.bind(joints).qpos)]))

    @composer.observable
    def finger_contacts(self):
        """[N] normal contact force on the left and right finger pads (touch sensors)."""
        sensors = [self._entity.mjcf_model.find("sensor", n) for n in ("left_touch", "right_touch")]
        return observable.MJCFFeature("sensordata", sensors)

    @composer.observable
    def camera(self):
        """The robot's forward camera, 64 x 48 RGB (disabled unless enabled: rendering is slow on CPU)."""
        return observable.MJCFCamera(self._entity.camera, width=64, height=48)


class WheeledManipulator(composer.Entity):
    """A differential-drive base (two velocity-servoed wheels, two ball casters) with a 5-DoF arm and a
    parallel-jaw gripper. Controls (physics.bind(robot.actuators).ctrl): left, right wheel [rad/s],
    arm_yaw, shoulder, elbow, wrist_pitch, wrist_roll [rad], gripper [m, mean finger opening].
    `spec` (`WHEELED_MANIPULATOR`, or a variant's) gives the numbers the skills and adapters use; the
    MJCF is the spec's file with the spec's `edit` applied."""

    spec: RobotSpec = WHEELED_MANIPULATOR

    def _build(self, name: str = "robot", rgba: Sequence[float] | None = None,
               spec: RobotSpec | None = None) -> None:
        """name: the attachment prefix (a scene names its robots by the task's roles); rgba: paint
        colour, default the first of `ROBOT_PAINTS`; spec: the robot (default `WHEELED_MANIPULATOR`)."""
        if "/" in name or not name:
            raise SitrobotError(f"robot name must be non-empty without '/': {name!r}")
        if spec is not None:
            self.spec = spec
        self._mjcf_root = mjcf.from_path(str(self.spec.model_path))
        if self.spec.edit is not None:
            self.spec.edit(self._mjcf_root)
        self._mjcf_root.model = name
        key = self._mjcf_root.find("key", "home")
        # The keyframe covers the free joint (7 values) then the hinge/slide joints in tree order.
        self._home_qpos = np.asarray(key.qpos[7:], dtype=float)
        self._home_ctrl = np.asarray(key.ctrl, dtype=float)
        key.remove()
        self._mjcf_root.find("body", self.spec.base_body).freejoint.remove()
        colour = rgba if rgba is not None else ROBOT_PAINTS[0]
        if len(colour) != 4:
            raise SitrobotError(f"robot colour must be rgba (4 numbers): {colour!r}")
        self._mjcf_root.find("material", "paint").rgba = colour
        self._joints = tuple(self._mjcf_root.find_all("joint"))
        self._actuators = tuple(self._mjcf_root.find_all("actuator"))

    def _build_observables(self) -> WheeledManipulatorObservables:
        return WheeledManipulatorObservables(self)

    @property
    def mjcf_model(self):
        return self._mjcf_root

    @property
    def base(self):
        """The base body (the free joint sits on its attachment frame)."""
        return self._mjcf_root.find("body", self.spec.base_body)

    @property
    def joints(self) -> tuple:
        """All hinge/slide joints: wheels, arm, fingers (keyframe order)."""
        return self._joints

    @property
    def wheel_joints(self) -> list:
        return [self._mjcf_root.find("joint", n) for n in WHEEL_JOINTS]

    @property
    def arm_joints(self) -> list:
        return [self._mjcf_root.find("joint", n) for n in self.spec.arm_joints]

    @property
    def finger_joints(self) -> list:
        return [self._mjcf_root.find("joint", n) for n in FINGER_JOINTS]

    @property
    def actuators(self) -> tuple:
        """All actuators: left_wheel, right_wheel, 5 arm joints, gripper."""
        return self._actuators

    @property
    def wheel_actuators(self) -> list:
        return [self._mjcf_root.find("actuator", n) for n in WHEEL_ACTUATORS]

    @property
    def arm_actuators(self) -> list:
        return [self._mjcf_root.find("actuator", n) for n in self.spec.arm_joints]

    @property
    def gripper_actuator(self):
        return self._mjcf_root.find("actuator", GRIPPER_ACTUATOR)

    @property
    def grasp_site(self):
        """Between the fingertips; frame: z = approach direction out of the palm, y = finger closing axis."""
        return self._mjcf_root.find("site", self.spec.grasp_site)

    @property
    def gripper_body(self):
        """The body whose subtree is the gripper (palm and finger pads)."""
        return self._mjcf_root.find("body", self.spec.gripper_body)

    @property
    def finger_geoms(self) -> list:
        return [self._mjcf_root.find("geom", n) for n in ("left_pad", "right_pad")]

    @property
    def camera(self):
        return self._mjcf_root.find("camera", "robot_camera")

    @property
    def home_qpos(self) -> np.ndarray:
        """Joint values of the `home` keyframe, in `joints` order."""
        return self._home_qpos.copy()

    @property
    def home_ctrl(self) -> np.ndarray:
        """Actuator commands of the `home` keyframe, in `actuators` order (wheels still)."""
        return self._home_ctrl.copy()

    def set_home(self, physics) -> None:
        """Joints and commands to the `home` keyframe (arm folded, gripper open, wheels still)."""
        physics.bind(self._joints).qpos = self._home_qpos
        physics.bind(self._joints).qvel = 0.0
        physics.bind(self._actuators).ctrl = self._home_ctrl

    def set_wheel_speeds(self, physics, left: float, right: float) -> None:
        """Wheel speed commands [rad/s] (clipped by the actuators' ctrlrange)."""
        physics.bind(self.wheel_actuators).ctrl = (left, right)

    def drive(self, physics, v: float, omega: float) -> None:
        """Command the base twist v [m/s] forward, omega [rad/s] counter-clockwise (no speed scaling)."""
        spec = self.spec
        left = (v - 0.5 * omega * spec.track_m) / spec.wheel_radius_m
        right = (v + 0.5 * omega * spec.track_m) / spec.wheel_radius_m
        self.set_wheel_speeds(physics, left, right)

    def base_pose(self, physics) -> tuple[float, float, float]:
        """(x [m], y [m], yaw [rad]) of the base on the floor."""
        xpos = physics.bind(self.base).xpos
        xmat = physics.bind(self.base).xmat.reshape(3, 3)
        return float(xpos[0]), float(xpos[1]), float(np.arctan2(xmat[1, 0], xmat[0, 0]))
