"""Two robots carry one heavy prop together: opposite handles, side by side, one twist for both.

Both robots park on the same side of the prop, each facing one handle (the handles lie on the prop's
x axis, so the robots stand side by side along it), grasp in step, lift in step, and then move as one
differential-drive vehicle: a single desired twist (v, omega) of the pair, steering the prop's centre
along a planned path, gives each robot the base twist (v - omega * y_i, omega) for its lateral offset
y_i in the pair's frame, plus small corrections that keep the formation. They lower the prop and open
their grippers in step, back away and each returns to its staging pose. Friction only, as for one robot.
"""

from __future__ import annotations

import math

import numpy as np

from sitrobot.adapters.prop_io import PropIO
from sitrobot.adapters.robot_io import STOW_POSE
from sitrobot.behaviours.context import BehaviourContext
from sitrobot.behaviours.pick_carry import GRASP_GAP_MIN_M, state_specs
from sitrobot.skills.arm import move_joints, track_arm
from sitrobot.skills.grasp import SlipMonitor, grasp_target, lifted
from sitrobot.skills.legs import NavLeg, ParkManeuver
from sitrobot.skills.navigation import (
    NavParams,
    PointFollower,
    UnicycleController,
    park_pose,
    wrap_angle,
)
from sitrobot.skills.state_machine import BehaviourStatus, StateMachine
from sitrobot.world.robot import ROBOT_RADIUS_M

# [m/s^2], [rad/s^2] limits on the pair's twist while carrying; a robot 0.78 m off the pair's centre
# then sees at most 0.3 + 0.3 x 0.78 = 0.53 m/s^2
PAIR_ACCEL = (0.3, 0.3)


class _Arm:
    """Per-robot arm state inside a joint carry."""

    def __init__(self, io, q):
        self.io = io
        self.q = q
        self.handle = 0
        self.slip = SlipMonitor()
        self.park: ParkManeuver | None = None
        self.leg: NavLeg | None = None
        self.home_done = False
        self.grip: np.ndarray | None = None
        self.lower_from: np.ndarray | None = None
        self.line = (0.0, 0.0, 0.0)


class JointCarry(BehaviourStatus):
    """A joint carry of one (heavy) prop of the action's category by two robots.

    Args:
        context: the shared scene view; robots: the two robots' names;
        action: "cleanup" or "rescue"; target: the prop's name (default: the nearest heavy one of the
        category to the pair).
    """

    _summary_extra = {"joint_carry": True}

    def __init__(self, context: BehaviourContext, robots: tuple[str, str], action: str,
                 target: str | None = None):
        if len(robots) != 2 or robots[0] == robots[1]:
            from sitrobot.errors import SitrobotError

            raise SitrobotError(f"a joint carry needs two different robots, got {robots!r}")
        self.context = context
        self.params = context.params
        self.robots = tuple(robots)
        self.action = action
        self.category, self.zone = context.action(action)
        self._requested = target
        self.machine = StateMachine(state_specs(self.params), "locate", name=f"{'+'.join(robots)}:{action}")
        self.prop: PropIO | None = None
        self.arms: list[_Arm] = []
        self.attempts = 0
        self.started_s: float | None = None
        self.finished_s: float | None = None
        self.holding = False
        self.dt = 0.05
        self._last_s: float | None = None
        self._phase = ""
        self._phase_s = 0.0
        self._z = 0.0
        self._held_s = 0.0
        self._follower: PointFollower | None = None
        self._planned_s = -math.inf
        self._drop = np.zeros(2)
        self._progress = (math.inf, 0.0, 0.0)  # (best distance, time it was reached, pair heading then)
        self._twist = (0.0, 0.0)  # the pair's last commanded (v, omega), rate limited as one body
        self.turner = UnicycleController(NavParams(max_turn_rad_s=1.0))

    # --- what the task reads (as PickCarry; the rest in BehaviourStatus) -------------------------
    @property
    def max_slip_m(self) -> float:
        return max([a.slip.max_slip_m for a in self.arms], default=0.0)

    # --- stepping ------------------------------------------------------------------------------
    def step(self, physics) -> None:
        """Advance one control step for both robots (writes both robots' controls)."""
        now, first = self._advance_clock(physics)
        if first:
            self.arms = [_Arm(self.context.robot(r), self.context.robot(r).arm_target(physics))
                         for r in self.robots]
        if self.done:
            for arm in self.arms:
                arm.io.stop(physics)
            return
        if self.holding and self.state in ("lift", "transport"):
            for arm in self.arms:
                arm.slip.update(arm.io.site_matrix(physics), self.prop.handle_matrix(physics, arm.handle))
        if self.machine.timed_out(now):
            spec = self.machine.specs[self.state]
            if self.state == "pre_grasp":
                self.attempts += 1  # arms that cannot reach the handles use up an attempt too
            if self.state in ("pre_grasp", "grasp", "lift") and self.attempts < self.params.grasp_attempts:
                self._retry(physics, now, spec.timeout_reason)
            elif self.state == "retreat":  # the prop is down and let go: go home anyway
                for arm in self.arms:
                    arm.io.stop(physics)
                    arm.leg = None
                self._go("return", now, f"retreat: {spec.timeout_reason}; going home anyway")
            else:
                self._fail(physics, now, f"{self.state}: {spec.timeout_reason} ({self.object_name})")
            return
        getattr(self, f"_{self.state}")(physics, now)

    def _go(self, state: str, now: float, reason: str = "", phase: str = "") -> None:
        self.machine.transition(state, now, reason)
        self._phase, self._phase_s = phase, now

    def _fail(self, physics, now: float, reason: str) -> None:
        self.machine.fail(reason)
        for robot in self.robots:
            self.context.carried.pop(robot, None)
        if self.prop is not None:
            self.context.claims.pop(self.prop.name, None)
        if self.state in ("pre_grasp", "grasp", "lift", "transport", "place"):
            self._go("release", now, reason)
        elif self.state != "return":
            for arm in self.arms:
                arm.leg = None
            self._go("return", now, reason)
        else:
            for arm in self.arms:
                arm.io.stop(physics)
            self.finished_s = now
            self.machine.finish(now)

    def _retry(self, physics, now: float, why: str) -> None:
        self.holding = False
        for arm in self.arms:
            arm.slip.stop()
            arm.io.open_gripper(physics)
        self._go("pre_grasp", now, f"retry after: {why}", "open")

    @property
    def _max_step(self) -> float:
        return self.params.joint_speed_rad_s * self.dt

    # --- states --------------------------------------------------------------------------------
    def _locate(self, physics, now: float) -> None:
        poses = [a.io.base_pose(physics) for a in self.arms]
        middle = np.mean([p[:2] for p in poses], axis=0)
        if self._requested is not None:
            found = [p for p in self.context.props if p.name == self._requested]
        else:
            found = self.context.candidates(physics, self.category, middle, heavy=True)
            found = found or self.context.candidates(physics, self.category, middle)
        if not found:
            self._fail(physics, now, f"locate: no {self.category} left to pick up")
            return
        self.prop = found[0]
        self.context.claims[self.prop.name] = "+".join(self.robots)
        parks = self._choose_side(physics)
        # each robot takes the handle whose park pose is nearer to it (the assignment of least travel)
        straight = sum(np.hypot(*(np.array(parks[k][:2]) - poses[k][:2])) for k in (0, 1))
        crossed = sum(np.hypot(*(np.array(parks[1 - k][:2]) - poses[k][:2])) for k in (0, 1))
        order = (0, 1) if straight <= crossed else (1, 0)
        for arm, handle in zip(self.arms, order, strict=True):
            arm.handle = handle
            arm.park = ParkManeuver(self.context, arm.io.name, parks[handle])
        self._go("go_to", now, f"joint carry of {self.prop.name}: "
                 + ", ".join(f"{a.io.name} at handle_{a.handle}" for a in self.arms))

    def _choose_side(self, physics) -> list[tuple[float, float, float]]:
        """Park poses for handle_0 and handle_1, side by side on the side of the prop that faces away
        from the destination (the pair then drives forward, prop first, into the zone)."""
        centre = self.prop.position(physics)[:2]
        drop = self.context.drop_point(physics, self.zone, centre, self._footprint())
        to_zone = (drop - centre) / max(float(np.hypot(*(drop - centre))), 1e-9)
        handles = [self.prop.handle_matrix(physics, k) for k in (0, 1)]
        side = handles[0][:2, 1] / max(float(np.hypot(*handles[0][:2, 1])), 1e-9)  # the prop's y axis
        rects, _ = self.context.obstacles(physics, exclude_props=(self.prop.name,))
        occupied = self.context.planner.occupancy(rects, [], ROBOT_RADIUS_M)
        options = []
        for sign in (1.0, -1.0):
            n = sign * side  # robots stand on this side, facing -n
            parks = [park_pose(h[:2, 3], n, self.params.joint_reach_m) for h in handles]
            # the park poses and the points the final straight approaches start from must be free
            backs = [np.array(p[:2]) + self.params.approach_back_m * n for p in parks]
            cells = [self.context.planner.cell(q[:2]) for q in [*parks, *backs]]
            blocked = sum(bool(occupied[c]) for c in cells)
            options.append((blocked, float(np.dot(n, to_zone)), parks))
        options.sort(key=lambda o: (o[0], o[1]))
        return options[0][2]

    def _footprint(self) -> float:
        return math.hypot(self.prop.half_x, self.prop.half_y)

    def _go_to(self, physics, now: float) -> None:
        for arm in self.arms:
            arm.q, _ = move_joints(physics, arm.io, STOW_POSE, arm.q, self._max_step)
            arm.io.open_gripper(physics)
            arm.park.step(physics, now, self.dt)
        if all(a.park.done for a in self.arms):
            self._go("pre_grasp", now, "both parked", "reach")

    def _pre_grasp(self, physics, now: float) -> None:
        ready = True
        for arm in self.arms:
            io = arm.io
            io.stop(physics)
            io.open_gripper(physics)
            handle = self.prop.handle_matrix(physics, arm.handle)
            arm.grip = grasp_target(handle, io.site_matrix(physics))
            if self._phase == "open":
                target = io.site_matrix(physics)
                target[2, 3] = max(target[2, 3], handle[2, 3] + self.params.pre_grasp_height_m)
                arm.q, _ = track_arm(physics, io, target, arm.q, self._max_step)
                ready = False
                continue
            target = lifted(arm.grip, self.params.pre_grasp_height_m)
            arm.q, result = track_arm(physics, io, target, arm.q, self._max_step)
            error = np.linalg.norm(io.site_matrix(physics)[:3, 3] - target[:3, 3])
            ready &= bool(error < 0.015 and result.position_error_m < 0.01)
        if self._phase == "open" and now - self._phase_s > 0.6:
            self._phase = "reach"
        elif ready and self._phase == "reach":
            self.attempts += 1
            self._z = self.params.pre_grasp_height_m
            self._go("grasp", now, f"attempt {self.attempts}", "descend")

    def _grasp(self, physics, now: float) -> None:
        if self._phase == "descend":
            self._z = max(0.0, self._z - self.params.descend_speed_m_s * self.dt)
        close = self._phase == "close"
        errors, holds = [], []
        for arm in self.arms:
            io = arm.io
            handle = self.prop.handle_matrix(physics, arm.handle)
            arm.grip = grasp_target(handle, io.site_matrix(physics))
            if not close:
                arm.q, _ = track_arm(physics, io, lifted(arm.grip, self._z), arm.q, self._max_step)
                errors.append(float(np.linalg.norm(io.site_matrix(physics)[:3, 3] - arm.grip[:3, 3])))
            else:
                io.close_gripper(physics)
                left, right = io.pad_contacts(physics, self.prop.handle_geom_ids)
                holds.append((left and right, io.gripper_gap(physics)))
        if not close and self._z == 0.0 and max(errors) < 0.012:
            self._phase, self._phase_s = "close", now
        elif close:
            if any(gap < GRASP_GAP_MIN_M for _, gap in holds):
                if self.attempts < self.params.grasp_attempts:
                    self._retry(physics, now, "a gripper closed on nothing")
                else:
                    self._fail(physics, now, f"grasp: a gripper closed on nothing ({self.prop.name})")
            elif all(h for h, _ in holds) and now - self._phase_s > 0.4:
                self.holding = True
                for arm in self.arms:
                    arm.slip.start(arm.io.site_matrix(physics), self.prop.handle_matrix(physics, arm.handle))
                self._z = 0.0
                self._go("lift", now, "both robots hold a handle", "raise")

    def _lift(self, physics, now: float) -> None:
        if self._phase == "raise":
            self._z = min(self.params.lift_m, self._z + 0.5 * self.params.lift_speed_m_s * self.dt)
        for arm in self.arms:
            arm.io.close_gripper(physics)
            arm.io.stop(physics)
            arm.q, _ = track_arm(physics, arm.io, lifted(arm.grip, self._z), arm.q, self._max_step)
        if self._phase == "raise" and self._z >= self.params.lift_m:
            self._phase, self._phase_s = "check", now
        elif self._phase == "check":
            if self.prop.supported(physics, self.context.gripper_geoms):
                self._phase_s = now  # still touching: the lift timeout retries or gives up
            elif now - self._phase_s > 0.3:
                slip = max(a.slip.last_slip_m for a in self.arms) * 1000
                self._held_s = now
                for robot in self.robots:
                    self.context.carried[robot] = self.prop
                self._go("transport", now, f"lifted {self.prop.name} together (slip {slip:.1f} mm)", "plan")

    # the pair as one vehicle -------------------------------------------------------------------
    def _pair_frame(self, physics):
        """(centre (2,), heading [rad], lateral offsets y_i [m]) of the pair: heading is the robots'
        common facing, the centre the midpoint of their bases."""
        poses = [a.io.base_pose(physics) for a in self.arms]
        centre = np.mean([p[:2] for p in poses], axis=0)
        heading = math.atan2(sum(math.sin(p[2]) for p in poses), sum(math.cos(p[2]) for p in poses))
        left = np.array([-math.sin(heading), math.cos(heading)])
        offsets = [float(np.dot(np.array(p[:2]) - centre, left)) for p in poses]
        return centre, heading, offsets, poses

    def _ensemble(self, physics, frame=None):
        """The disc that bounds the pair and its prop: (centre (2,), radius [m], offset of the centre
        ahead of the pair's midpoint [m]); the pair is steered by this point. `frame`: the pair's
        `_pair_frame` now, when the caller has it already."""
        centre, heading, offsets, _ = frame if frame is not None else self._pair_frame(physics)
        forward = np.array([math.cos(heading), math.sin(heading)])
        ahead = max(0.0, float(np.dot(self.prop.position(physics)[:2] - centre, forward)))
        half_width = 0.5 * abs(offsets[0] - offsets[1]) + ROBOT_RADIUS_M
        offset = 0.5 * ahead
        radius = math.hypot(max(offset, ahead + self.prop.half_y - offset), half_width)
        return centre + offset * forward, radius, offset

    def _transport(self, physics, now: float) -> None:
        point = self.prop.position(physics)[:2]
        if self._phase == "plan":
            self._drop = self.context.drop_point(physics, self.zone, point, self._footprint())
            self._progress = (math.inf, now, self._pair_frame(physics)[1])
        if self.zone.contains(point, 0.5 * self._footprint() + 0.1):
            for arm in self.arms:
                arm.io.stop(physics)
                arm.lower_from = arm.io.site_matrix(physics)
            self._z = 0.0
            for robot in self.robots:
                self.context.carried.pop(robot, None)
            self._go("place", now, f"{self.prop.name} inside {self.zone.name}", "lower")
            return
        holding = [any(a.io.pad_contacts(physics, self.prop.handle_geom_ids)) for a in self.arms]
        if all(holding):
            self._held_s = now
        slip = max(a.slip.last_slip_m for a in self.arms)
        if now - self._held_s > 0.3 or slip > 0.05:
            self.holding = False
            self._fail(physics, now,
                       f"transport: {self.prop.name} slipped out of a gripper (slip {slip:.3f} m)")
            return
        frame = self._pair_frame(physics)
        control, radius, offset = self._ensemble(physics, frame)
        centre, heading, offsets, poses = frame
        distance = float(np.hypot(*(self._drop - point)))
        # progress: 5 cm nearer the drop point, or a turn of the pair toward the path (turning on the
        # spot is not being stuck)
        if distance < self._progress[0] - 0.05 or abs(wrap_angle(heading - self._progress[2])) > 0.25:
            self._progress = (min(distance, self._progress[0]), now, heading)
        if self._phase == "carry" and now - self._progress[1] > 4.0:
            # stuck against something: back the pair off, then plan again with the full corridor
            self._phase, self._phase_s = "back_off", now
            self._progress = (distance, now + 3.0, heading)
        if self._phase == "back_off":
            v, omega = -0.12, 0.0
            if now - self._phase_s > 2.5:
                self._phase = "plan"
        else:
            if self._phase == "plan" or now - self._planned_s > self.params.replan_s:
                self._plan_pair(physics, control, radius, now)
                self._phase = "carry"
            pair_pose = (float(control[0] - offset * math.cos(heading)),
                         float(control[1] - offset * math.sin(heading)), heading)
            v, omega, _ = self._follower.step(pair_pose, control, max(offset, 0.25))
        # Rate limit the pair's twist, once, as one rigid body. Limiting each robot's own twist instead
        # (as a lone carrier does) broke the formation whenever omega changed: the outer robot's speed
        # v - omega * y_i must then change by |y_i| (0.78 m) times omega's change, more than the
        # per-robot limit allowed, so one robot ran up to 0.24 m ahead of the other, the rigid prop
        # was yawed ~9 degrees against both grips, and a heavy victim (centre of mass ~5 cm above its
        # handle axis) rolled over in the pads and slipped out.
        dv, dw = PAIR_ACCEL[0] * self.dt, PAIR_ACCEL[1] * self.dt
        v = self._twist[0] + min(max(v - self._twist[0], -dv), dv)
        omega = self._twist[1] + min(max(omega - self._twist[1], -dw), dw)
        self._twist = (v, omega)
        forward = np.array([math.cos(heading), math.sin(heading)])
        for arm, y_i, pose in zip(self.arms, offsets, poses, strict=True):
            # the pair's twist at this robot, plus formation keeping: heading toward the pair's, and
            # along-track position level with the partner's
            along = float(np.dot(np.array(pose[:2]) - centre, forward))
            v_i = v - omega * y_i - 0.8 * along
            omega_i = omega + 1.5 * wrap_angle(heading - pose[2])
            arm.io.drive(physics, v_i, omega_i)

    def _plan_pair(self, physics, control, radius: float, now: float) -> None:
        """Plan the ensemble's centre to the point that puts the prop on the drop point."""
        rects, discs = self.context.obstacles(physics, (self.prop.name,), self.robots)
        point = self.prop.position(physics)[:2]
        goal = self._drop + (control - point)  # the prop rides this far from the control point
        path = None
        for scale in (1.0, 0.8, 0.6):  # narrow the corridor if the disaster area is too cluttered
            occupied = self.context.planner.occupancy(rects, discs, radius * scale)
            # the pair stands where it is now: the cells within the corridor radius of the start count
            # as free (as for NavLeg); otherwise, with props within 1.25 m of the pair, the full
            # corridor never had a path and the pair was steered along a narrowed one (or straight at
            # the goal) that its wheels and the carried prop did not clear
            path = self.context.planner.plan(control, goal, occupied, start_clearance_m=radius * scale)
            if path is not None:
                break
        if path is None:
            path = [tuple(goal)]
        self._follower = PointFollower(path, self.params.carry_speed_m_s * 0.6, lookahead_m=0.6,
                                       max_turn_rad_s=0.3)
        self._planned_s = now

    def _place(self, physics, now: float) -> None:
        self._z = min(self.params.lift_m + 0.02, self._z + self.params.descend_speed_m_s * 0.4 * self.dt)
        for arm in self.arms:
            arm.io.stop(physics)
            arm.io.close_gripper(physics)
            arm.q, _ = track_arm(physics, arm.io, lifted(arm.lower_from, -self._z), arm.q, self._max_step)
        down = self._z >= self.params.lift_m + 0.02
        if down or self.prop.supported(physics, self.context.gripper_geoms):
            self._go("release", now, f"{self.prop.name} on the floor", "open")

    def _release(self, physics, now: float) -> None:
        gaps = []
        for arm in self.arms:
            arm.io.stop(physics)
            arm.io.open_gripper(physics)
            gaps.append(arm.io.gripper_gap(physics))
        if min(gaps) > 0.07 or now - self.machine.entered_s > 1.0:
            self.holding = False
            for arm in self.arms:
                arm.slip.stop()
                arm.lower_from = arm.io.site_matrix(physics)
                arm.line = arm.io.base_pose(physics)
            self._z = 0.0
            self._go("retreat", now, "both grippers open", "raise")

    def _retreat(self, physics, now: float) -> None:
        if self._phase == "raise":
            self._z = min(0.12, self._z + 0.3 * self.dt)
            for arm in self.arms:
                arm.io.stop(physics)
                arm.q, _ = track_arm(physics, arm.io, lifted(arm.lower_from, self._z), arm.q, self._max_step)
            if self._z >= 0.12:
                self._phase = "back"
            return
        backed = []
        for arm in self.arms:
            pose = arm.io.base_pose(physics)
            x0, y0, yaw0 = arm.line
            backed.append(-((pose[0] - x0) * math.cos(yaw0) + (pose[1] - y0) * math.sin(yaw0)))
            v, omega = self.turner.straight(pose, (x0, y0), yaw0, -0.25)
            arm.io.drive(physics, v, omega)
        if min(backed) > 0.35:
            for arm in self.arms:
                arm.io.stop(physics)
                arm.leg = None
            self._go("return", now, "clear of the object")

    def _return(self, physics, now: float) -> None:
        for arm in self.arms:
            io = arm.io
            arm.q, _ = move_joints(physics, io, STOW_POSE, arm.q, self._max_step)
            io.open_gripper(physics)
            x, y, yaw = self.context.staging[io.name]
            if arm.leg is None:
                arm.leg = NavLeg(self.context, io.name, (x, y), ROBOT_RADIUS_M,
                                 speed_m_s=self.params.drive_speed_m_s)
                arm.home_done = False
            if arm.home_done:
                io.stop(physics)
            elif arm.leg.step(physics, now, 0.15, self.dt):
                _, omega, error = self.turner.turn_to(io.base_pose(physics), yaw)
                io.drive(physics, 0.0, omega)
                if abs(error) < 0.1:
                    io.stop(physics)
                    arm.home_done = True
        if all(a.home_done for a in self.arms):
            self.finished_s = now
            self.machine.finish(now, "both back at staging" if not self.failure_reason else "")
