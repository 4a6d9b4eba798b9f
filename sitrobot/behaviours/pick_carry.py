"""`PickCarry`: the `cleanup` and `rescue` behaviours of section 4.1 for one robot.

Cleanup takes the nearest hazard to the disposal area, rescue the nearest victim to the triage area:
the robot parks beside the handle that is free and nearest, grasps it from above, lifts it, backs out
until the prop can swing round the base, carries it to a free drop point in the zone (the path planned
for the prop, which rides ahead of the base), puts it down, lets go and returns to staging. A prop
that drags on the floor on the way is put down and grasped again (bounded). The skeleton (timeouts,
failures, retries, putting down, letting go, backing away) is `CarryBehaviour`'s. The behaviour does
not know which strategy chose it; it writes only its own robot's controls.
"""

from __future__ import annotations

import math

import numpy as np

from sitrobot.adapters.robot_io import RobotIO
from sitrobot.behaviours.carry import Carrier, CarryBehaviour
from sitrobot.behaviours.context import BehaviourContext
from sitrobot.skills.arm import move_joints, track_arm
from sitrobot.skills.grasp import grasp_target, lifted
from sitrobot.skills.legs import CarryLeg, NavLeg, ParkManeuver
from sitrobot.skills.navigation import park_pose, wrap_angle

RAISED_MIN_M = 0.05  # [m] a prop grasped with its frame higher than this stood raised (on a platform)


class PickCarry(CarryBehaviour):
    """One robot's cleanup or rescue behaviour.

    Args:
        context: the shared scene view (`BehaviourContext(scene, physics)`).
        robot: the robot's name (its attachment prefix in the scene, a role: `ROBOT` or `OPERATOR`).
        action: "cleanup" (nearest hazard -> disposal) or "rescue" (nearest victim -> triage).
        target: a prop name to handle instead of the nearest one of the action's category.
        heavy: go only for heavy (True) or light (False) props of the category; None: the nearest of any
            (the "pick_light" behaviour is False: learning trials send a lone robot for a light prop).
    """

    def __init__(self, context: BehaviourContext, robot: str, action: str, target: str | None = None,
                 heavy: bool | None = None):
        params = context.params
        super().__init__(context, (robot,), action, target, params.turn_rate_rad_s, params.place_speed_m_s)
        self.robot = robot
        self._heavy = heavy
        self._held_s = 0.0  # [s] when a pad last touched the handle in transport
        self._aloft_s = 0.0  # [s] when the carried prop last touched nothing but grippers
        self._back_out_m = 0.0  # [m] how far to back out before turning with the prop
        self._approach = (0, 0)  # (handle, closer?) of the park pose in use
        self._tried: set[tuple[int, int]] = set()  # approaches from which the arm did not reach

    @property
    def arm(self) -> Carrier:
        return self.carriers[0]

    @property
    def io(self) -> RobotIO:
        return self.carriers[0].io

    # --- states --------------------------------------------------------------------------------
    def _locate(self, now: float) -> None:
        pose = self.io.base_pose()
        if self._requested is not None:
            found = [p for p in self.context.props if p.name == self._requested]
        else:
            found = self.context.candidates(self.category, np.array(pose[:2]), heavy=self._heavy)
        if self.context.take_check:
            found = [p for p in found if self.context.can_take(self.robot, p)]
        if not found:
            what = "it can take" if self.context.take_check else "left to pick up"
            self._fail(now, f"locate: no {self.category} {what}")
            return
        self.prop = found[0]
        self.context.claims[self.prop.name] = self.robot
        self._tried = set()
        self.arm.handle, park = self._choose_handle(pose)
        self.arm.park = ParkManeuver(self.context, self.robot, park)
        self._go("go_to", now, f"nearest {self.category}: {self.prop.name}, handle_{self.arm.handle}")

    def _approaches(self, pose) -> list[tuple[int, int, float, int, tuple[float, float, float]]]:
        """The ways to park at the prop, best first: (blocked cells, closer?, distance [m], handle, park
        pose) for each handle at `reach_m` and `repark_closer_m` closer. Best: the base footprint free of
        other props and walls, at the usual reach, nearest to the robot."""
        assert self.prop is not None
        params = self.params
        rects, _ = self.context.obstacles(exclude_props=(self.prop.name,))
        planner = self.context.planner
        ways = []
        reach_m = self.io.spec.reach_m  # this robot's: a long arm parks farther out
        for closer, reach in enumerate((reach_m, reach_m - params.repark_closer_m)):
            for handle in (0, 1):
                h = self.prop.handle_matrix(handle)
                outward = h[:2, 0] / max(float(np.hypot(*h[:2, 0])), 1e-9)
                park = park_pose(h[:2, 3], outward, reach)
                back = np.array(park[:2]) + params.approach_back_m * outward
                ways.append((closer, handle, park, back))
        # the planner's occupancy for the base's disc, at the two cells each way asks about
        cells = [cell for _, _, park, back in ways for cell in (planner.cell(park[:2]), planner.cell(back))]
        occupied = planner.occupied_cells(cells, rects, [], self.io.radius_m)
        options = []
        for k, (closer, handle, park, back) in enumerate(ways):
            blocked = int(occupied[2 * k]) + int(occupied[2 * k + 1])
            distance = float(np.hypot(*(back - np.array(pose[:2]))))
            options.append((blocked, closer, distance, handle, park))
        return sorted(options)

    def _choose_handle(self, pose) -> tuple[int, tuple[float, float, float]]:
        """The handle to grasp and the park pose for it, at the usual reach: of the two outward
        approaches, the one whose base footprint is free of other props and walls, nearest to the robot."""
        _, closer, _, handle, park = next(o for o in self._approaches(pose) if o[1] == 0)
        self._approach = (handle, closer)
        return handle, park

    _repark_states = ("go_to", "pre_grasp")

    def _repark_limit(self) -> int:
        return self.params.repark_attempts

    def _repark(self, now: float, why: str) -> bool:
        """The robot could not park at its prop, or its arm not reach the pre-grasp pose from where it
        parked: park again at the best approach not yet tried (the other handle, or the same one
        closer), and once every approach to the prop is tried, at the next-nearest unclaimed prop of
        the kind (a blocked park at a light victim is no reason to give up the rescue)."""
        assert self.prop is not None
        self._tried.add(self._approach)
        pose = self.io.base_pose()
        options = [o for o in self._approaches(pose) if (o[3], o[1]) not in self._tried]
        which = self.prop.name
        if not options:
            others = self.context.candidates(self.category, np.array(pose[:2]), heavy=self.prop.heavy)
            if self.context.take_check:
                others = [p for p in others if self.context.can_take(self.robot, p)]
            if not others:
                return False
            self.context.claims.pop(self.prop.name, None)
            self.prop = others[0]
            self.context.claims[self.prop.name] = self.robot
            self._tried = set()
            options = self._approaches(pose)
            which = f"the next-nearest {self.prop.name}"
        _, closer, _, handle, park = options[0]
        self._approach = (handle, closer)
        self.arm.handle = handle
        self.arm.park = ParkManeuver(self.context, self.robot, park)
        self._go("go_to", now, f"re-park after {why}: {which}, handle_{handle}"
                 + (f", {self.params.repark_closer_m:.2f} m closer" if closer else ""))
        return True

    def _pre_grasp(self, now: float) -> None:
        assert self.prop is not None
        io, arm, params = self.io, self.arm, self.params
        io.stop()
        if self._phase == "open":  # after a failed attempt: open and lift the hand clear first
            io.open_gripper()
            target = lifted(io.site_matrix(), 0.0)
            target[2, 3] = max(target[2, 3], self._handle_height() + params.pre_grasp_height_m)
            arm.q, _ = track_arm(io, target, arm.q, self._max_step)
            if now - self._phase_s > params.reopen_s:
                self._set_phase("reach", now)
            return
        io.open_gripper()
        handle = self.prop.handle_matrix(arm.handle)
        arm.grip = grasp_target(handle, io.site_matrix())
        target = lifted(arm.grip, params.pre_grasp_height_m)
        arm.q, result = track_arm(io, target, arm.q, self._max_step)
        site = io.site_matrix()
        reached = np.linalg.norm(site[:3, 3] - target[:3, 3]) < params.pre_grasp_tolerance_m
        if reached and result.position_error_m < params.ik_tolerance_m:
            self.attempts += 1
            self._z = params.pre_grasp_height_m
            self._go("grasp", now, f"attempt {self.attempts}", "descend")

    def _handle_height(self) -> float:
        assert self.prop is not None
        return float(self.prop.handle_matrix(self.arm.handle)[2, 3])

    def _grasp(self, now: float) -> None:
        assert self.prop is not None
        io, arm, params = self.io, self.arm, self.params
        handle = self.prop.handle_matrix(arm.handle)
        arm.grip = grasp_target(handle, io.site_matrix())
        if self._phase == "descend":
            self._z = max(0.0, self._z - params.descend_speed_m_s * self.dt)
            target = lifted(arm.grip, self._z)
            arm.q, _ = track_arm(io, target, arm.q, self._max_step)
            error = np.linalg.norm(io.site_matrix()[:3, 3] - arm.grip[:3, 3])
            if self._z == 0.0 and error < params.grasp_tolerance_m:
                io.close_gripper()
                self._set_phase("close", now)
        elif self._phase == "close":
            io.close_gripper()
            left, right = io.pad_contacts(self.prop.handle_geom_ids)
            gap = io.gripper_gap()
            if gap < params.grasp_gap_min_m:
                self._attempt_failed(now, "fingers closed on nothing")
            elif left and right and now - self._phase_s > params.grasp_settle_s:
                self.holding = True
                z = float(self.prop.position()[2])
                self.raised_m = z if z > RAISED_MIN_M else 0.0  # exactly 0.0 for a prop on the floor
                arm.slip.start(io.site_matrix(), handle)
                self._z = 0.0
                self._go("lift", now, f"both pads on {self.prop.name}/handle_{arm.handle}, gap {gap:.3f} m",
                         "raise")

    def _lift(self, now: float) -> None:
        assert self.prop is not None
        io, arm, params = self.io, self.arm, self.params
        io.close_gripper()
        if self._phase == "raise":
            assert arm.grip is not None
            self._z = min(params.lift_m, self._z + params.lift_speed_m_s * self.dt)
            target = lifted(arm.grip, self._z)
            arm.q, _ = track_arm(io, target, arm.q, self._max_step)
            if self._z >= params.lift_m:
                self._set_phase("check", now)
        elif self._phase == "check":
            # the lift check: the prop must touch nothing but grippers for a while
            if self.prop.supported(self.context.gripper_geoms):
                self._phase_s = now  # still touching: the lift timeout retries or gives up
            elif now - self._phase_s > params.lift_check_s:
                slip_mm = arm.slip.last_slip_m * 1000
                self._go("transport", now, f"lifted {self.prop.name} (slip {slip_mm:.1f} mm)", "plan")
                return
            left, right = io.pad_contacts(self.prop.handle_geom_ids)
            if not (left and right):
                self._attempt_failed(now, "lost the handle while lifting")

    def _transport(self, now: float) -> None:
        assert self.prop is not None
        io, arm, params, prop = self.io, self.arm, self.params, self.prop
        io.close_gripper()
        if self._phase == "plan":
            self._held_s = self._aloft_s = now
            self.context.carried[self.robot] = prop
            start = prop.position()
            radius = math.hypot(prop.half_x, prop.half_y)
            drop = self.context.drop_point(self.zone, start, radius)
            half_width = max(prop.half_y, io.radius_m) + params.carry_corridor_margin_m
            arm.leg = CarryLeg(self.context, self.robot, prop, drop, half_width, params.carry_speed_m_s,
                               params.carry_turn_rad_s, params.carry_accel)
            arm.line = io.base_pose()
            self._back_out_m = self._turning_room()
            self._set_phase("back_out" if self._back_out_m > 0 else "carry", now)
        if self._phase == "back_out":
            # reverse along the line the robot came in on (free: it just drove it) until the prop can
            # swing round the base without hitting a neighbour
            pose = io.base_pose()
            x0, y0, yaw0 = arm.line
            backed = -((pose[0] - x0) * math.cos(yaw0) + (pose[1] - y0) * math.sin(yaw0))
            v, omega = self.turner.straight(pose, (x0, y0), yaw0, -params.back_out_speed_m_s)
            io.drive(v, omega, self.dt, params.carry_accel)
            # the other robot right behind ends it too: backing on would push it
            assert arm.leg is not None
            if (backed >= self._back_out_m or now - self._phase_s > params.back_out_s
                    or arm.leg.rear_blocked(pose, props=False)):
                self._set_phase("carry", now)
            return
        margin = math.hypot(prop.half_x, prop.half_y) * 0.5 + params.arrive_margin_m
        if self.zone.contains(prop.position(), margin):
            io.stop()
            self._z = 0.0
            arm.lower_from = io.site_matrix()
            self.context.carried.pop(self.robot, None)
            self._go("place", now, f"{prop.name} inside {self.zone.name}", "lower")
            return
        if not prop.supported(self.context.gripper_geoms):
            self._aloft_s = now
        if now - self._aloft_s > params.drag_s:
            # knocked or sagging: it drags on the floor. Put it down and grasp it again (bounded).
            self.context.carried.pop(self.robot, None)
            if self.attempts < params.grasp_attempts:
                self._regrasp = True
                arm.lower_from = io.site_matrix()
                self._z = 0.0
                self._go("place", now, f"{prop.name} drags on the floor: setting it down to grasp "
                         "it again", "lower")
            else:
                self.holding = False
                self._fail(now, f"transport: {prop.name} dragged on the floor after "
                           f"{self.attempts} grasps")
            return
        left, right = io.pad_contacts(prop.handle_geom_ids)
        if left or right:
            self._held_s = now
        # a drop: both pads off the handle for a while (contacts flicker in bumps), or the handle slid out
        if now - self._held_s > params.drop_contact_s or arm.slip.last_slip_m > params.drop_slip_m:
            self.holding = False
            self._fail(now, f"transport: dropped {prop.name} "
                       f"(pad contact lost {now - self._held_s:.1f} s, slip {arm.slip.last_slip_m:.3f} m)")
            return
        assert isinstance(arm.leg, CarryLeg)
        arm.leg.step(now, params.drop_tolerance_m, self.dt)
        if arm.leg.lattice is not None and arm.leg.planned_at == now:  # planned just now
            self._allow_for_path(now, arm.leg.lattice, arm.leg.lattice.corners[0])

    def _turning_room(self) -> float:
        """How far [m] to back up before turning with the prop: 0 if the disc the prop sweeps round the
        base (its far edge's distance) is free here, else the first free spot within `back_out_max_m`
        behind."""
        assert self.prop is not None
        params = self.params
        pose = self.io.base_pose()
        point = self.prop.position()[:2]
        sweep = float(np.hypot(*(point - pose[:2]))) + 0.5 * math.hypot(self.prop.half_x, self.prop.half_y)
        rects, discs = self.context.obstacles((self.prop.name,), (self.robot,), grow=0.0)
        planner = self.context.planner
        back = -np.array([math.cos(pose[2]), math.sin(pose[2])])
        limit = params.back_out_max_m + 0.1 * params.back_out_step_m  # arange's end, past the last spot
        distances = np.arange(0.0, limit, params.back_out_step_m)
        # the planner's occupancy for the swept disc, at the spots behind (not the whole grid)
        cells = [planner.cell(np.array(pose[:2]) + distance * back) for distance in distances]
        occupied = planner.occupied_cells(cells, rects, discs, sweep)
        for distance, taken in zip(distances, occupied, strict=True):
            if not taken:
                return float(distance)
        return 0.0

    def _after_retreat(self, now: float) -> None:
        """Clear of the put-down prop: go home, or, after setting a dragging prop down, grasp it again."""
        if not self._regrasp:
            super()._after_retreat(now)
            return
        assert self.prop is not None
        self._regrasp = False
        self.arm.handle, park = self._choose_handle(self.io.base_pose())
        self.arm.park = ParkManeuver(self.context, self.robot, park)
        self._go("go_to", now, f"back to {self.prop.name}, handle_{self.arm.handle}")

    def _return(self, now: float) -> None:
        io, arm, params = self.io, self.arm, self.params
        arm.q, _ = move_joints(io, io.stow_pose, arm.q, self._max_step)
        io.open_gripper()
        x, y, yaw = self.context.staging[self.robot]
        if arm.leg is None:
            arm.leg = NavLeg(self.context, self.robot, (x, y), io.radius_m, speed_m_s=params.drive_speed_m_s)
        pose = io.base_pose()
        if self._phase == "path":
            if arm.leg.step(now, params.home_tolerance_m, self.dt):
                self._set_phase("align", now)
        else:
            v, omega, error = self.turner.turn_to(pose, yaw)
            io.drive(0.0, omega)
            if abs(wrap_angle(error)) < params.home_yaw_tolerance_rad:
                io.stop()
                self.finished_s = now
                self.machine.finish(now, "back at staging" if not self.failure_reason else "")
