"""The `cleanup` and `rescue` behaviours of section 4.1 for one robot.

"locate the closest attractor, pickup the attractor, transport the attractor to a disposal area where
it is dropped off and finally return to a staging area": cleanup takes the nearest hazard to the
disposal area, rescue the nearest victim to the triage area. A state machine over STATES; every state
has a timeout, every failure a reason; a failed grasp or lift is retried a bounded number of times,
after which the robot lets go and returns to staging. The behaviour does not know which strategy chose
it; it writes only its own robot's controls.
"""

from __future__ import annotations

import math

import numpy as np

from sitrobot.adapters.prop_io import PropIO
from sitrobot.adapters.robot_io import STOW_POSE
from sitrobot.behaviours.context import BehaviourContext
from sitrobot.skills.arm import move_joints, track_arm
from sitrobot.skills.grasp import SlipMonitor, grasp_target, lifted
from sitrobot.skills.legs import CarryLeg, NavLeg, ParkManeuver
from sitrobot.skills.navigation import NavParams, UnicycleController, park_pose, wrap_angle
from sitrobot.skills.state_machine import STATES, BehaviourStatus, StateMachine, StateSpec
from sitrobot.world.robot import ROBOT_RADIUS_M

GRASP_GAP_MIN_M = 0.02  # [m] a gap below this after closing means the fingers missed the 3 cm bar


def state_specs(params) -> list[StateSpec]:
    """The states with their timeouts (from `params`) and the reasons they give when they time out."""
    reasons = {
        "locate": "found nothing to pick up",
        "go_to": "could not reach the object",
        "pre_grasp": "arm did not reach the pre-grasp pose",
        "grasp": "fingers did not close on the handle",
        "lift": "the object did not leave the floor",
        "transport": "did not bring the object to the zone in time",
        "place": "could not put the object down",
        "release": "gripper did not open",
        "retreat": "could not back away",
        "return": "did not get back to staging",
    }
    return [StateSpec(s, getattr(params, f"{s}_s"), reasons[s]) for s in STATES]


class PickCarry(BehaviourStatus):
    """One robot's cleanup or rescue behaviour.

    Args:
        context: the shared scene view (`BehaviourContext(scene, physics)`).
        robot: the robot's name (its attachment prefix, e.g. "autonomous").
        action: "cleanup" (nearest hazard -> disposal) or "rescue" (nearest victim -> triage).
        target: a prop name to handle instead of the nearest one of the action's category.
    """

    def __init__(self, context: BehaviourContext, robot: str, action: str, target: str | None = None):
        self.context = context
        self.params = context.params
        self.robot = robot
        self.io = context.robot(robot)
        self.action = action
        self.category, self.zone = context.action(action)
        self._requested = target
        self.machine = StateMachine(state_specs(self.params), "locate", name=f"{robot}:{action}")
        self.prop: PropIO | None = None
        self.handle = 0
        self.slip = SlipMonitor()
        self.attempts = 0
        self.started_s: float | None = None
        self.finished_s: float | None = None
        self.holding = False
        self._phase = ""
        self._phase_s = 0.0
        self._leg: NavLeg | None = None
        self._q: np.ndarray | None = None  # arm command
        self._park_move: ParkManeuver | None = None
        self._grip_target: np.ndarray | None = None
        self._z = 0.0
        self._held_s = 0.0
        self._aloft_s = 0.0
        self._regrasp = False
        self.dt = 0.05  # [s] the last control period, from the physics clock
        self._last_s: float | None = None
        self._lower_from: np.ndarray | None = None
        self._up_from: np.ndarray | None = None
        self._line: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self.turner = UnicycleController(NavParams(max_turn_rad_s=1.5))

    # --- what the task reads (state, done, success, failure_reason, object_name: BehaviourStatus) -
    @property
    def max_slip_m(self) -> float:
        return self.slip.max_slip_m

    @property
    def robots(self) -> tuple[str, ...]:
        return (self.robot,)

    # --- stepping ------------------------------------------------------------------------------
    def step(self, physics) -> None:
        """Advance one control step at simulated time physics.data.time: read, decide, write controls."""
        now, first = self._advance_clock(physics)
        if first:
            self._q = self.io.arm_target(physics)
        if self.done:
            self.io.stop(physics)
            return
        if self.holding and self.prop is not None and self.state in ("lift", "transport"):
            # carry slip: from the confirmed grasp until the prop is lowered (placing it shifts it on purpose)
            self.slip.update(self.io.site_matrix(physics), self.prop.handle_matrix(physics, self.handle))
        if self.machine.timed_out(now):
            self._on_timeout(physics, now)
            return
        getattr(self, f"_{self.state}")(physics, now)

    def _go(self, state: str, now: float, reason: str = "", phase: str = "") -> None:
        self.machine.transition(state, now, reason)
        self._phase, self._phase_s = phase, now

    def _set_phase(self, phase: str, now: float) -> None:
        self._phase, self._phase_s = phase, now

    @property
    def _max_step(self) -> float:
        """[rad] arm command rate limit per control step."""
        return self.params.joint_speed_rad_s * self.dt

    def _fail(self, physics, now: float, reason: str) -> None:
        """Record the failure and let go / go home: release if holding, else retreat or return."""
        self.machine.fail(reason)
        self._regrasp = False
        self.context.carried.pop(self.robot, None)
        if self.prop is not None:
            self.context.claims.pop(self.prop.name, None)
        if self.state in ("pre_grasp", "grasp", "lift", "transport", "place"):
            self._go("release", now, reason)
        elif self.state != "return":
            self._leg = None
            self._go("return", now, reason, "path")
        else:
            self.io.stop(physics)
            self.finished_s = now
            self.machine.finish(now)

    def _on_timeout(self, physics, now: float) -> None:
        spec = self.machine.specs[self.state]
        if self.state == "pre_grasp":
            self.attempts += 1  # an arm that cannot reach the handle uses up an attempt too
        if self.state in ("grasp", "lift", "pre_grasp") and self.attempts < self.params.grasp_attempts:
            self._retry(physics, now, spec.timeout_reason)
            return
        if self.state == "retreat" and not self._regrasp:
            # the prop is down and let go: not backing the full distance is no failure, go home
            self._leg = None
            self._go("return", now, f"retreat: {spec.timeout_reason}; going home anyway", "path")
            return
        self._fail(physics, now, f"{self.state}: {spec.timeout_reason}"
                   + (f" ({self.object_name})" if self.object_name else ""))

    def _retry(self, physics, now: float, why: str) -> None:
        """A failed grasp or lift: open, raise the hand, try again from pre-grasp (bounded by the caller)."""
        self.holding = False
        self.slip.stop()
        self.io.open_gripper(physics)
        self._go("pre_grasp", now, f"retry after: {why}", phase="open")

    # --- states --------------------------------------------------------------------------------
    def _locate(self, physics, now: float) -> None:
        pose = self.io.base_pose(physics)
        if self._requested is not None:
            found = [p for p in self.context.props if p.name == self._requested]
        else:
            found = self.context.candidates(physics, self.category, np.array(pose[:2]))
        if not found:
            self._fail(physics, now, f"locate: no {self.category} left to pick up")
            return
        self.prop = found[0]
        self.context.claims[self.prop.name] = self.robot
        self.handle, park = self._choose_handle(physics, pose)
        self._park_move = ParkManeuver(self.context, self.robot, park)
        self._go("go_to", now, f"nearest {self.category}: {self.prop.name}, handle_{self.handle}")

    def _choose_handle(self, physics, pose) -> tuple[int, tuple[float, float, float]]:
        """The handle to grasp and the park pose for it: of the two outward approaches, the one whose
        base footprint is free of other props and walls, nearest to the robot."""
        rects, _ = self.context.obstacles(physics, exclude_props=(self.prop.name,))
        occupied = self.context.planner.occupancy(rects, [], ROBOT_RADIUS_M)
        options = []
        for handle in (0, 1):
            h = self.prop.handle_matrix(physics, handle)
            outward = h[:2, 0] / max(float(np.hypot(*h[:2, 0])), 1e-9)
            park = park_pose(h[:2, 3], outward, self.params.reach_m)
            back = np.array(park[:2]) + self.params.approach_back_m * outward
            blocked = bool(occupied[self.context.planner.cell(park[:2])]) + bool(
                occupied[self.context.planner.cell(back)])
            distance = float(np.hypot(*(back - np.array(pose[:2]))))
            options.append((blocked, distance, handle, park))
        blocked, _, handle, park = min(options)
        return handle, park

    def _go_to(self, physics, now: float) -> None:
        self._q, _ = move_joints(physics, self.io, STOW_POSE, self._q, self._max_step)
        self.io.open_gripper(physics)
        if self._park_move.step(physics, now, self.dt):
            pose = self.io.base_pose(physics)
            self._go("pre_grasp", now, f"parked at ({pose[0]:.2f}, {pose[1]:.2f})", "reach")

    def _pre_grasp(self, physics, now: float) -> None:
        io = self.io
        io.stop(physics)
        if self._phase == "open":  # after a failed attempt: open and lift the hand clear first
            io.open_gripper(physics)
            target = lifted(io.site_matrix(physics), 0.0)
            target[2, 3] = max(target[2, 3], self._handle_height(physics) + self.params.pre_grasp_height_m)
            self._q, _ = track_arm(physics, io, target, self._q, self._max_step)
            if now - self._phase_s > 0.6:
                self._set_phase("reach", now)
            return
        io.open_gripper(physics)
        handle = self.prop.handle_matrix(physics, self.handle)
        self._grip_target = grasp_target(handle, io.site_matrix(physics))
        target = lifted(self._grip_target, self.params.pre_grasp_height_m)
        self._q, result = track_arm(physics, io, target, self._q, self._max_step)
        site = io.site_matrix(physics)
        if np.linalg.norm(site[:3, 3] - target[:3, 3]) < 0.015 and result.position_error_m < 0.01:
            self.attempts += 1
            self._z = self.params.pre_grasp_height_m
            self._go("grasp", now, f"attempt {self.attempts}", "descend")

    def _handle_height(self, physics) -> float:
        return float(self.prop.handle_matrix(physics, self.handle)[2, 3])

    def _grasp(self, physics, now: float) -> None:
        io = self.io
        dt = self.dt
        handle = self.prop.handle_matrix(physics, self.handle)
        self._grip_target = grasp_target(handle, io.site_matrix(physics))
        if self._phase == "descend":
            self._z = max(0.0, self._z - self.params.descend_speed_m_s * dt)
            target = lifted(self._grip_target, self._z)
            self._q, _ = track_arm(physics, io, target, self._q, self.params.joint_speed_rad_s * dt)
            error = np.linalg.norm(io.site_matrix(physics)[:3, 3] - self._grip_target[:3, 3])
            if self._z == 0.0 and error < 0.012:
                io.close_gripper(physics)
                self._set_phase("close", now)
        elif self._phase == "close":
            io.close_gripper(physics)
            left, right = io.pad_contacts(physics, self.prop.handle_geom_ids)
            gap = io.gripper_gap(physics)
            if gap < GRASP_GAP_MIN_M:
                self._attempt_failed(physics, now, "fingers closed on nothing")
            elif left and right and now - self._phase_s > 0.4:
                self.holding = True
                self.slip.start(io.site_matrix(physics), handle)
                self._z = 0.0
                self._go("lift", now, f"both pads on {self.prop.name}/handle_{self.handle}, gap {gap:.3f} m",
                         "raise")

    def _attempt_failed(self, physics, now: float, why: str) -> None:
        if self.attempts < self.params.grasp_attempts:
            self._retry(physics, now, why)
        else:
            self._fail(physics, now, f"{self.state}: {why} after {self.attempts} attempts ({self.prop.name})")

    def _lift(self, physics, now: float) -> None:
        io = self.io
        dt = self.dt
        io.close_gripper(physics)
        if self._phase == "raise":
            self._z = min(self.params.lift_m, self._z + self.params.lift_speed_m_s * dt)
            target = lifted(self._grip_target, self._z)
            self._q, _ = track_arm(physics, io, target, self._q, self.params.joint_speed_rad_s * dt)
            if self._z >= self.params.lift_m:
                self._set_phase("check", now)
        elif self._phase == "check":
            # the lift check: the prop must touch nothing but grippers for a while
            if self.prop.supported(physics, self.context.gripper_geoms):
                self._phase_s = now  # still touching: the lift timeout retries or gives up
            elif now - self._phase_s > 0.3:
                slip_mm = self.slip.last_slip_m * 1000
                self._go("transport", now, f"lifted {self.prop.name} (slip {slip_mm:.1f} mm)", "plan")
                return
            left, right = io.pad_contacts(physics, self.prop.handle_geom_ids)
            if not (left and right):
                self._attempt_failed(physics, now, "lost the handle while lifting")

    def _transport(self, physics, now: float) -> None:
        io = self.io
        io.close_gripper(physics)
        if self._phase == "plan":
            self._held_s = self._aloft_s = now
            self.context.carried[self.robot] = self.prop
            start = self.prop.position(physics)
            radius = math.hypot(self.prop.half_x, self.prop.half_y)
            drop = self.context.drop_point(physics, self.zone, start, radius)
            half_width = max(self.prop.half_y, ROBOT_RADIUS_M) + 0.05
            self._leg = CarryLeg(self.context, self.robot, self.prop, drop, half_width,
                                 self.params.carry_speed_m_s, self.params.carry_turn_rad_s,
                                 self.params.carry_accel)
            self._line = io.base_pose(physics)
            self._back_out_m = self._turning_room(physics)
            self._set_phase("back_out" if self._back_out_m > 0 else "carry", now)
        if self._phase == "back_out":
            # reverse along the line the robot came in on (free: it just drove it) until the prop can
            # swing round the base without hitting a neighbour
            pose = io.base_pose(physics)
            x0, y0, yaw0 = self._line
            backed = -((pose[0] - x0) * math.cos(yaw0) + (pose[1] - y0) * math.sin(yaw0))
            v, omega = self.turner.straight(pose, (x0, y0), yaw0, -0.2)
            io.drive(physics, v, omega, self.dt, self.params.carry_accel)
            if backed >= self._back_out_m or now - self._phase_s > 8.0:
                self._set_phase("carry", now)
            return
        margin = math.hypot(self.prop.half_x, self.prop.half_y) * 0.5 + 0.1
        if self.zone.contains(self.prop.position(physics), margin):
            io.stop(physics)
            self._z = 0.0
            self._lower_from = io.site_matrix(physics)
            self.context.carried.pop(self.robot, None)
            self._go("place", now, f"{self.prop.name} inside {self.zone.name}", "lower")
            return
        if not self.prop.supported(physics, self.context.gripper_geoms):
            self._aloft_s = now
        if now - self._aloft_s > 1.0:
            # knocked or sagging: it drags on the floor. Put it down and grasp it again (bounded).
            self.context.carried.pop(self.robot, None)
            if self.attempts < self.params.grasp_attempts:
                self._regrasp = True
                self._lower_from = io.site_matrix(physics)
                self._z = 0.0
                self._go("place", now, f"{self.prop.name} drags on the floor: setting it down to grasp "
                         "it again", "lower")
            else:
                self.holding = False
                self._fail(physics, now, f"transport: {self.prop.name} dragged on the floor after "
                           f"{self.attempts} grasps")
            return
        left, right = io.pad_contacts(physics, self.prop.handle_geom_ids)
        if left or right:
            self._held_s = now
        # a drop: both pads off the handle for a while (contacts flicker in bumps), or the handle slid out
        if now - self._held_s > 0.3 or self.slip.last_slip_m > 0.05:
            self.holding = False
            self._fail(physics, now, f"transport: dropped {self.prop.name} "
                       f"(pad contact lost {now - self._held_s:.1f} s, slip {self.slip.last_slip_m:.3f} m)")
            return
        self._leg.step(physics, now, 0.05, self.dt)

    def _turning_room(self, physics) -> float:
        """How far [m] to back up before turning with the prop: 0 if the disc the prop sweeps round the
        base (its far edge's distance) is free here, else the first free spot within 1.5 m behind."""
        pose = self.io.base_pose(physics)
        point = self.prop.position(physics)[:2]
        sweep = float(np.hypot(*(point - pose[:2]))) + 0.5 * math.hypot(self.prop.half_x, self.prop.half_y)
        rects, discs = self.context.obstacles(physics, (self.prop.name,), (self.robot,), grow=0.0)
        occupied = self.context.planner.occupancy(rects, discs, sweep)
        back = -np.array([math.cos(pose[2]), math.sin(pose[2])])
        for distance in np.arange(0.0, 1.51, 0.1):
            if not occupied[self.context.planner.cell(np.array(pose[:2]) + distance * back)]:
                return float(distance)
        return 0.0

    def _place(self, physics, now: float) -> None:
        io = self.io
        io.stop(physics)
        io.close_gripper(physics)
        dt = self.dt
        if self._phase == "lower":
            self._z = min(self.params.lift_m + 0.02, self._z + self.params.descend_speed_m_s * 0.6 * dt)
            target = lifted(self._lower_from, -self._z)
            self._q, _ = track_arm(physics, io, target, self._q, self.params.joint_speed_rad_s * dt)
            down = self._z >= self.params.lift_m + 0.02
            if down or self.prop.supported(physics, self.context.gripper_geoms):
                self._go("release", now, f"{self.prop.name} on the floor", "open")

    def _release(self, physics, now: float) -> None:
        io = self.io
        io.stop(physics)
        io.open_gripper(physics)
        if io.gripper_gap(physics) > 0.07 or now - self.machine.entered_s > 1.0:
            self.holding = False
            self.slip.stop()
            self._up_from = io.site_matrix(physics)
            self._z = 0.0
            pose = io.base_pose(physics)
            self._line = pose
            self._go("retreat", now, "gripper open", "raise")

    def _retreat(self, physics, now: float) -> None:
        io = self.io
        dt = self.dt
        if self._phase == "raise":
            io.stop(physics)
            self._z = min(0.12, self._z + 0.3 * dt)
            self._q, _ = track_arm(physics, io, lifted(self._up_from, self._z), self._q,
                                   self.params.joint_speed_rad_s * dt)
            if self._z >= 0.12:
                self._set_phase("back", now)
        elif self._phase == "back":
            pose = io.base_pose(physics)
            x0, y0, yaw0 = self._line
            backed = -((pose[0] - x0) * math.cos(yaw0) + (pose[1] - y0) * math.sin(yaw0))
            v, omega = self.turner.straight(pose, (x0, y0), yaw0, -0.25)
            io.drive(physics, v, omega)
            if backed > 0.35:
                io.stop(physics)
                self._leg = None
                if self._regrasp:
                    self._regrasp = False
                    self.handle, park = self._choose_handle(physics, io.base_pose(physics))
                    self._park_move = ParkManeuver(self.context, self.robot, park)
                    self._go("go_to", now, f"back to {self.prop.name}, handle_{self.handle}")
                else:
                    self._go("return", now, "clear of the object", "path")

    def _return(self, physics, now: float) -> None:
        io = self.io
        self._q, _ = move_joints(physics, io, STOW_POSE, self._q, self._max_step)
        io.open_gripper(physics)
        x, y, yaw = self.context.staging[self.robot]
        if self._leg is None:
            self._leg = NavLeg(self.context, self.robot, (x, y), ROBOT_RADIUS_M,
                               speed_m_s=self.params.drive_speed_m_s)
        pose = io.base_pose(physics)
        if self._phase == "path":
            if self._leg.step(physics, now, 0.15, self.dt):
                self._set_phase("align", now)
        else:
            v, omega, error = self.turner.turn_to(pose, yaw)
            io.drive(physics, 0.0, omega)
            if abs(wrap_angle(error)) < 0.1:
                io.stop(physics)
                self.finished_s = now
                self.machine.finish(now, "back at staging" if not self.failure_reason else "")
