"""`JointCarry`: two robots carry one heavy prop together: opposite handles, side by side, one twist.

Both robots park on the same side of the prop, each facing one handle (the handles lie on the prop's
x axis, so the robots stand side by side along it), grasp in step, lift in step, and then move as one
differential-drive vehicle: a single desired twist (v, omega) of the pair, steering it along a planned
path, gives each robot the base twist (v - omega * y_i, omega) for its lateral offset
y_i in the pair's frame, plus small corrections that keep the formation. The pair plans on the
(x, y, heading) lattice by its true shape (`sitrobot.skills.lattice`: it is 2 m wide, wider than most
gaps between props, but fits through them at the right heading), and checks that it can leave with the
prop before it grasps, parking elsewhere if it cannot. They lower the prop and open
their grippers in step, back away and each returns to its staging pose (`CarryBehaviour`'s skeleton,
for two carriers). Friction only, as for one robot.
"""

from __future__ import annotations

import math

import numpy as np

from sitrobot.adapters.prop_io import PropIO
from sitrobot.behaviours.carry import CarryBehaviour
from sitrobot.behaviours.context import BehaviourContext
from sitrobot.errors import SitrobotError
from sitrobot.skills.arm import move_joints, track_arm
from sitrobot.skills.grasp import grasp_target, lifted
from sitrobot.skills.lattice import HEADINGS, LatticeCosts, LatticeFollower, LatticePlanner
from sitrobot.skills.legs import NavLeg, ParkManeuver, keep_out_discs
from sitrobot.skills.navigation import PointFollower, park_pose, wrap_angle
from sitrobot.skills.planner import Rect

UNPLANNED_DRIVE = 3.0  # a drive the grid finds no path for counts as this many times the straight line


def joint_reach(context: BehaviourContext, robots: tuple[str, ...]) -> float:
    """[m] how far from its handle each robot of the pair parks: their robots' `joint_reach_m`, which
    must agree (the pair drives as one rigid body with both bases level); SitrobotError naming them if
    not."""
    reaches = {name: context.robot(name).spec.joint_reach_m for name in robots}
    if len(set(reaches.values())) != 1:
        told = ", ".join(f"{name} ({context.robot(name).spec.name}) {reach:.2f} m"
                         for name, reach in reaches.items())
        raise SitrobotError(f"a joint carry needs two robots that park alike beside a heavy prop; "
                            f"their joint reach differs: {told}")
    return next(iter(reaches.values()))


class JointCarry(CarryBehaviour):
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
            raise SitrobotError(f"a joint carry needs two different robots, got {robots!r}")
        params = context.params
        self.joint_reach_m = joint_reach(context, robots)
        super().__init__(context, robots, action, target, params.joint_turn_rate_rad_s,
                         params.joint_place_speed_m_s)
        self._held_s = 0.0  # [s] when both grippers last touched their handles in transport
        self._follower: PointFollower | None = None  # the disc plan's, where the lattice found none
        self._lattice: LatticeFollower | None = None
        self._lattice_planner: LatticePlanner | None = None
        self._planned_s = -math.inf
        self._drop = np.zeros(2)
        self._progress = (math.inf, 0.0, 0.0)  # (best distance, time it was reached, pair heading then)
        self._twist = (0.0, 0.0)  # the pair's last commanded (v, omega), rate limited as one body
        self._side: tuple[str, float] = ("", 1.0)  # (prop, side) the pair parks at now
        self._tried: set[tuple[str, float]] = set()  # (prop, side) where the pair could not park

    def _set_down_to_regrasp(self, now: float, slip: float) -> None:
        """Put the prop down where the pair stands to grasp it afresh: a handle has crept `slip` [m]
        in its pads (a heavy victim can roll in the grips as the pair turns and reverses in a tight
        spot; at `drop_slip_m` it slips out)."""
        assert self.prop is not None
        self._regrasp = True
        self._put_down(now, f"{self.prop.name} slipped {1000 * slip:.0f} mm in a grip: setting it down "
                       "to grasp it again")

    def _put_down(self, now: float, reason: str) -> None:
        """Stop both robots and start lowering the prop from where the hands are (`place`)."""
        for c in self.carriers:
            c.io.stop()
            c.lower_from = c.io.site_matrix()
        self._z = 0.0
        for robot in self.robots:
            self.context.carried.pop(robot, None)
        self._go("place", now, reason, "lower")

    def _after_retreat(self, now: float) -> None:
        """Clear of the put-down prop: go home; or, after setting a slipping prop down, park at its
        handles again (the same side) to grasp it afresh."""
        if not self._regrasp:
            super()._after_retreat(now)
            return
        assert self.prop is not None
        self._regrasp = False
        for c in self.carriers:
            c.leg = None
        self._park_at(self.prop, self._side[1])
        self._go("go_to", now, f"back to {self.prop.name} to grasp it again: "
                 + ", ".join(f"{c.name} at handle_{c.handle}" for c in self.carriers))

    def _on_timeout(self, now: float) -> None:
        if self.state == "retreat" and self._regrasp:  # backed what it could: grasp the prop again anyway
            self._after_retreat(now)
            return
        super()._on_timeout(now)

    def _home_anyway(self, now: float, reason: str) -> None:
        for c in self.carriers:
            c.io.stop()
        super()._home_anyway(now, reason)

    # --- states --------------------------------------------------------------------------------
    def _locate(self, now: float) -> None:
        poses = [c.io.base_pose() for c in self.carriers]
        middle = np.mean([p[:2] for p in poses], axis=0)
        if self._requested is not None:
            found = [p for p in self.context.props if p.name == self._requested]
        else:
            found = self.context.candidates(self.category, middle, heavy=True)
            found = found or self.context.candidates(self.category, middle)
        if not found:
            self._fail(now, f"locate: no {self.category} left to pick up")
            return
        self._tried = set()
        choice = self._choose_park(found)
        assert choice is not None  # nothing is tried yet: every side of the first prop is open
        prop, sign, skipped = choice
        self._park_at(prop, sign)
        self._go("go_to", now, f"joint carry of {prop.name}{skipped}: "
                 + ", ".join(f"{c.name} at handle_{c.handle}" for c in self.carriers))

    def _park_at(self, prop, sign: float) -> None:
        """Claim `prop` and send both robots to park on its side `sign` (+1: along the prop's +y)."""
        if self.prop is not None and self.prop is not prop:
            self.context.claims.pop(self.prop.name, None)
        self.prop = prop
        self._side = (prop.name, sign)
        self.context.claims[prop.name] = "+".join(self.robots)
        parks = self._side_parks(prop, sign)
        for c, handle in zip(self.carriers, self._handle_order(parks), strict=True):
            c.handle = handle
            c.park = ParkManeuver(self.context, c.name, parks[handle])

    def _handle_order(self, parks) -> tuple[int, int]:
        """The handle each carrier takes: the assignment whose longer drive to its approach is the
        shorter (the pair is parked when the later robot is), drives measured along the grid's paths
        round the props (ties: the shorter total). Along a corridor this sends the robot ahead to the
        far handle, so the one behind need not pass it where it parks."""
        rects, _ = self.context.obstacles(exclude_robots=tuple(self.context.robots))
        drives = []
        for c in self.carriers:
            occupied = self.context.planner.occupancy(rects, [], c.io.radius_m)
            drives.append([self._drive_m(c, park, occupied) for park in parks])
        straight = (max(drives[0][0], drives[1][1]), drives[0][0] + drives[1][1])
        crossed = (max(drives[0][1], drives[1][0]), drives[0][1] + drives[1][0])
        return (0, 1) if straight <= crossed else (1, 0)

    def _drive_m(self, carrier, park: tuple[float, float, float], occupied: np.ndarray) -> float:
        """How far [m] `carrier` drives to the start of the approach to `park`: along the grid's path
        through the free cells of `occupied` (the props grown by its radius; the other robot moves and
        is not counted), or a straight line x `UNPLANNED_DRIVE` where the grid finds none."""
        x, y, yaw = park
        back_m = self.params.approach_back_m
        goal = np.array([x - back_m * math.cos(yaw), y - back_m * math.sin(yaw)])
        pose = carrier.io.base_pose()
        start = np.asarray(pose[:2], dtype=float)
        path = self.context.planner.plan(start, goal, occupied, start_clearance_m=carrier.io.radius_m)
        if path is None:
            return UNPLANNED_DRIVE * float(np.hypot(*(goal - start)))
        steps = np.diff(np.vstack([start, np.asarray(path, dtype=float)]), axis=0)
        return float(np.hypot(steps[:, 0], steps[:, 1]).sum())

    def _side_parks(self, prop, sign: float) -> list[tuple[float, float, float]]:
        """Park poses for handle_0 and handle_1 of `prop`, side by side on its side `sign`."""
        handles = [prop.handle_matrix(k) for k in (0, 1)]
        side = handles[0][:2, 1] / max(float(np.hypot(*handles[0][:2, 1])), 1e-9)  # the prop's y axis
        return [park_pose(h[:2, 3], sign * side, self.joint_reach_m) for h in handles]

    def _choose_park(self, props: list[PropIO]) -> tuple[PropIO, float, str] | None:
        """The first (prop, side) of `props` (nearest first) and their `_sides` not tried yet where the
        pair can leave once parked (`_park_problem`), checked before driving there: (prop, sign, a note
        of what was passed over), or None when every place was tried. At most `pair_park_checks` places
        are checked; where none passes, the first untried one (the props may have moved by the time the
        pair gets there)."""
        options = [(prop, sign) for prop in props for _, _, sign in self._sides(prop)
                   if (prop.name, sign) not in self._tried]
        if not options:
            return None
        passed: list[str] = []
        for prop, sign in options[:self.params.pair_park_checks]:
            problem = self._park_problem(prop, sign)
            if not problem:
                note = f" (passed over: {'; '.join(passed)})" if passed else ""
                return prop, sign, note
            self._tried.add((prop.name, sign))
            passed.append(f"{prop.name} side {sign:+.0f}: {problem}")
        prop, sign = options[0]
        return prop, sign, f" (no place passed the check: {'; '.join(passed)})" if passed else ""

    def _park_problem(self, prop: PropIO, sign: float) -> str:
        """Why the pair, parked at `prop`'s side `sign`, could not carry it off ("" if it could), as the
        scene stands now: no lattice path with the prop to the zone from the park poses (the check
        `_no_way_out` makes again once parked). Whether each robot can get there is left to its park
        leg: a park's approach often starts in a cell the planner counts as blocked, which the leg's
        straight approach reaches all the same."""
        parks = self._side_parks(prop, sign)
        order = self._handle_order(parks)
        frame = self._frame_of([parks[h] for h in order])
        drop = self._drop_for(prop, prop.position()[:2])
        if self._lattice_path(drop, prop, frame, order) is None:
            return "no way out with it from there"
        return ""

    def _sides(self, prop) -> list[tuple[int, float, float]]:
        """The prop's two sides for the pair to park on, best first: (blocked cells, facing, sign). Best:
        the park poses and the points the final straight approaches start from free, on the side that
        faces away from the destination (the pair then drives forward, prop first, into the zone)."""
        centre = prop.position()[:2]
        drop = self._drop_for(prop, centre)
        to_zone = (drop - centre) / max(float(np.hypot(*(drop - centre))), 1e-9)
        handles = [prop.handle_matrix(k) for k in (0, 1)]
        side = handles[0][:2, 1] / max(float(np.hypot(*handles[0][:2, 1])), 1e-9)  # the prop's y axis
        rects, _ = self.context.obstacles(exclude_props=(prop.name,))
        radius = max(c.io.radius_m for c in self.carriers)
        options: list[tuple[int, float, float]] = []
        for sign in (1.0, -1.0):
            n = sign * side  # robots stand on this side, facing -n
            parks = [park_pose(h[:2, 3], n, self.joint_reach_m) for h in handles]
            backs = [np.array(p[:2]) + self.params.approach_back_m * n for p in parks]
            cell = self.context.planner.cell
            cells = [cell(p[:2]) for p in parks] + [cell(b[:2]) for b in backs]
            # the planner's occupancy for the larger base's disc, at those cells (not the whole grid)
            blocked = sum(self.context.planner.occupied_cells(cells, rects, [], radius))
            options.append((blocked, float(np.dot(n, to_zone)), sign))
        options.sort()
        return options

    _repark_states = ("go_to", "pre_grasp")

    def _repark_limit(self) -> int:
        return self.params.pair_repark_attempts

    def _repark(self, now: float, why: str) -> bool:
        """The pair could not park at its prop (or an arm not reach from there): the other side of the
        same prop first, then the next-nearest unclaimed heavy prop of the kind, both robots together."""
        assert self.prop is not None
        self._tried.add(self._side)
        middle = np.mean([c.io.base_pose()[:2] for c in self.carriers], axis=0)
        others = [p for p in self.context.candidates(self.category, middle, heavy=self.prop.heavy)
                  if p.name != self.prop.name]
        candidates = [self.prop, *others]
        choice = self._choose_park(candidates)
        if choice is None:
            return False
        prop, sign, skipped = choice
        which = "the other side of" if prop is self.prop else "the next-nearest"
        self._park_at(prop, sign)
        self._go("go_to", now, f"re-park after {why}: {which} {prop.name}{skipped}, "
                 + ", ".join(f"{c.name} at handle_{c.handle}" for c in self.carriers))
        return True

    def _drop_for(self, prop: PropIO, start) -> np.ndarray:
        """Where `prop`, carried from `start` (x, y [m]), is to be put down in the zone."""
        return self.context.drop_point(self.zone, np.asarray(start, dtype=float),
                                       math.hypot(prop.half_x, prop.half_y), (prop.half_x, prop.half_y))

    def _footprint(self) -> float:
        assert self.prop is not None
        return math.hypot(self.prop.half_x, self.prop.half_y)

    def _pre_grasp(self, now: float) -> None:
        assert self.prop is not None
        params = self.params
        ready = True
        for c in self.carriers:
            io = c.io
            io.stop()
            io.open_gripper()
            handle = self.prop.handle_matrix(c.handle)
            c.grip = grasp_target(handle, io.site_matrix())
            if self._phase == "open":
                target = io.site_matrix()
                target[2, 3] = max(target[2, 3], handle[2, 3] + params.pre_grasp_height_m)
                c.q, _ = track_arm(io, target, c.q, self._max_step)
                ready = False
                continue
            target = lifted(c.grip, params.pre_grasp_height_m)
            c.q, result = track_arm(io, target, c.q, self._max_step)
            error = np.linalg.norm(io.site_matrix()[:3, 3] - target[:3, 3])
            reached = error < params.pre_grasp_tolerance_m
            ready &= bool(reached and result.position_error_m < params.ik_tolerance_m)
        if self._phase == "open" and now - self._phase_s > params.reopen_s:
            self._phase = "reach"
        elif ready and self._phase == "reach":
            self.attempts += 1
            self._z = params.pre_grasp_height_m
            self._go("grasp", now, f"attempt {self.attempts}", "descend")

    def _grasp(self, now: float) -> None:
        assert self.prop is not None
        params = self.params
        if self._phase == "descend":
            self._z = max(0.0, self._z - params.descend_speed_m_s * self.dt)
        close = self._phase == "close"
        errors, holds = [], []
        for c in self.carriers:
            io = c.io
            handle = self.prop.handle_matrix(c.handle)
            c.grip = grasp_target(handle, io.site_matrix())
            if not close:
                c.q, _ = track_arm(io, lifted(c.grip, self._z), c.q, self._max_step)
                errors.append(float(np.linalg.norm(io.site_matrix()[:3, 3] - c.grip[:3, 3])))
            else:
                io.close_gripper()
                left, right = io.pad_contacts(self.prop.handle_geom_ids)
                holds.append((left and right, io.gripper_gap()))
        if not close and self._z == 0.0 and max(errors) < params.grasp_tolerance_m:
            self._phase, self._phase_s = "close", now
        elif close:
            if any(gap < params.grasp_gap_min_m for _, gap in holds):
                self._attempt_failed(now, "a gripper closed on nothing")
            elif all(h for h, _ in holds) and now - self._phase_s > params.grasp_settle_s:
                self.holding = True
                for c in self.carriers:
                    c.slip.start(c.io.site_matrix(), self.prop.handle_matrix(c.handle))
                self._z = 0.0
                self._go("lift", now, "both robots hold a handle", "raise")

    def _lift(self, now: float) -> None:
        assert self.prop is not None
        params = self.params
        if self._phase == "raise":
            self._z = min(params.lift_m, self._z + params.joint_lift_speed_m_s * self.dt)
        for c in self.carriers:
            c.io.close_gripper()
            c.io.stop()
            assert c.grip is not None
            c.q, _ = track_arm(c.io, lifted(c.grip, self._z), c.q, self._max_step)
        if self._phase == "raise" and self._z >= params.lift_m:
            self._phase, self._phase_s = "check", now
        elif self._phase == "check":
            if self.prop.supported(self.context.gripper_geoms):
                self._phase_s = now  # still touching: the lift timeout retries or gives up
            elif now - self._phase_s > params.lift_check_s:
                slip = max(c.slip.last_slip_m for c in self.carriers) * 1000
                self._held_s = now
                for robot in self.robots:
                    self.context.carried[robot] = self.prop
                self._go("transport", now, f"lifted {self.prop.name} together (slip {slip:.1f} mm)", "plan")

    # the pair as one vehicle -------------------------------------------------------------------
    def _pair_frame(self):
        """(centre (2,), heading [rad], lateral offsets y_i [m], poses) of the pair as it stands."""
        return self._frame_of([c.io.base_pose() for c in self.carriers])

    @staticmethod
    def _frame_of(poses):
        """(centre (2,), heading [rad], lateral offsets y_i [m], poses) of a pair whose bases stand at
        `poses` (x, y, yaw): heading is the robots' common facing, the centre the midpoint of their
        bases."""
        centre = np.mean([p[:2] for p in poses], axis=0)
        heading = math.atan2(sum(math.sin(p[2]) for p in poses), sum(math.cos(p[2]) for p in poses))
        left = np.array([-math.sin(heading), math.cos(heading)])
        offsets = [float(np.dot(np.array(p[:2]) - centre, left)) for p in poses]
        return centre, heading, offsets, poses

    def _ensemble(self, frame=None):
        """The disc that bounds the pair and its prop: (centre (2,), radius [m], offset of the centre
        ahead of the pair's midpoint [m]); the pair is steered by this point. `frame`: the pair's
        `_pair_frame` now, when the caller has it already."""
        assert self.prop is not None
        centre, heading, offsets, _ = frame if frame is not None else self._pair_frame()
        forward = np.array([math.cos(heading), math.sin(heading)])
        ahead = max(0.0, float(np.dot(self.prop.position()[:2] - centre, forward)))
        half_width = 0.5 * abs(offsets[0] - offsets[1]) + max(c.io.radius_m for c in self.carriers)
        offset = 0.5 * ahead
        radius = math.hypot(max(offset, ahead + self.prop.half_y - offset), half_width)
        return centre + offset * forward, radius, offset

    def _transport(self, now: float) -> None:
        assert self.prop is not None
        params = self.params
        point = self.prop.position()[:2]
        if self._phase == "plan":
            self._drop = self._drop_for(self.prop, point)
            self._progress = (math.inf, now, self._pair_frame()[1])
        inside = self.zone.contains(point, 0.5 * self._footprint() + params.arrive_margin_m)
        if inside and self._lattice is not None:
            # on a lattice path the pair drives on to the drop point (chosen clear of what lies in the
            # zone already), not to the zone's edge, where a bump or a robot leaving pushes it out; but
            # a pair stuck inside the zone puts the prop down where it is
            # (near the drop point, a heavy victim is put down only once it lies along its slot: a
            # path that ends with a turn in place brings it near before the turn)
            stuck = self._phase == "carry" and now - self._progress[1] > params.pair_stall_s
            yaw = self.context.slot_yaw(self.zone, self._footprint())
            aligned = yaw is None or (abs(math.remainder(self.prop.yaw() - yaw, math.pi))
                                      <= params.slot_put_down_rad)
            near = float(np.hypot(*(self._drop - point))) < params.pair_goal_tolerance_m
            inside = self._lattice.done or stuck or (near and aligned)
        if inside:
            self._put_down(now, f"{self.prop.name} inside {self.zone.name}")
            return
        holding = [any(c.io.pad_contacts(self.prop.handle_geom_ids)) for c in self.carriers]
        if all(holding):
            self._held_s = now
        slip = max(c.slip.last_slip_m for c in self.carriers)
        if now - self._held_s > params.drop_contact_s or slip > params.drop_slip_m:
            self.holding = False
            self._fail(now,
                       f"transport: {self.prop.name} slipped out of a gripper (slip {slip:.3f} m)")
            return
        if slip > params.pair_regrasp_slip_m and self.attempts < params.grasp_attempts:
            self._set_down_to_regrasp(now, slip)
            return
        frame = self._pair_frame()
        control, radius, offset = self._ensemble(frame)
        centre, heading, offsets, poses = frame
        distance = float(np.hypot(*(self._drop - point)))
        if self._lattice is not None:  # a lattice path may lead away from the goal to get round a prop
            distance = self._lattice.remaining_m((float(centre[0]), float(centre[1]), heading))
        # progress: `progress_m` nearer the drop point (or the lattice path's end), or a turn of the
        # pair toward the path (turning on the spot is not being stuck)
        turned = abs(wrap_angle(heading - self._progress[2])) > params.pair_progress_rad
        if distance < self._progress[0] - params.progress_m or turned:
            self._progress = (min(distance, self._progress[0]), now, heading)
        if self._phase == "carry" and now - self._progress[1] > params.pair_stall_s:
            # stuck against something: back the pair off, then plan again with the full corridor
            self._phase, self._phase_s = "back_off", now
            self._progress = (distance, now + params.pair_back_off_grace_s, heading)
        if self._phase == "back_off":
            v, omega = -params.pair_back_off_speed_m_s, 0.0
            if now - self._phase_s > params.pair_back_off_s:
                self._phase = "plan"
        else:
            pair_pose = (float(centre[0]), float(centre[1]), heading)
            if self._phase == "plan" or self._replan_due(now, pair_pose):
                self._plan_pair(control, radius, now)
                self._phase = "carry"
            if self._lattice is not None:
                v, omega = self._lattice.step(pair_pose)
            else:
                assert self._follower is not None
                v, omega, _ = self._follower.step(pair_pose, control, max(offset, params.pair_min_offset_m))
        # Rate limit the pair's twist, once, as one rigid body. Limiting each robot's own twist instead
        # (as a lone carrier does) breaks the formation whenever omega changes: the outer robot's speed
        # v - omega * y_i must then change by |y_i| (0.78 m) times omega's change, more than the
        # per-robot limit allows, so one robot runs ahead of the other, the rigid prop is yawed against
        # both grips, and a heavy victim (centre of mass ~5 cm above its handle axis) rolls over in the
        # pads and slips out. A robot 0.78 m off the pair's centre sees at most 0.3 + 0.3 x 0.78 =
        # 0.53 m/s^2 under the default `pair_accel`.
        dv, dw = params.pair_accel[0] * self.dt, params.pair_accel[1] * self.dt
        v = self._twist[0] + min(max(v - self._twist[0], -dv), dv)
        omega = self._twist[1] + min(max(omega - self._twist[1], -dw), dw)
        self._twist = (v, omega)
        forward = np.array([math.cos(heading), math.sin(heading)])
        for c, y_i, pose in zip(self.carriers, offsets, poses, strict=True):
            # the pair's twist at this robot, plus formation keeping: heading toward the pair's, and
            # along-track position level with the partner's
            along = float(np.dot(np.array(pose[:2]) - centre, forward))
            v_i = v - omega * y_i - params.formation_along_gain * along
            omega_i = omega + params.formation_heading_gain * wrap_angle(heading - pose[2])
            c.io.drive(v_i, omega_i)

    def _replan_due(self, now: float, pose) -> bool:
        """Plan again: a lattice path every `pair_lattice_replan_s` (the other robot moves), when done
        short of the zone or `pair_off_path_m` off it; a disc path every `replan_s`."""
        params = self.params
        if self._lattice is None:
            return now - self._planned_s > params.replan_s
        return (now - self._planned_s > params.pair_lattice_replan_s or self._lattice.done
                or self._lattice.off_path_m(pose) > params.pair_off_path_m)

    def _plan_pair(self, control, radius: float, now: float) -> None:
        """Plan the pair to the pose that puts the prop on the drop point: on the (x, y, heading) lattice
        by the ensemble's true shape; where that finds nothing, the ensemble's centre on the grid by its
        bounding disc (`radius` [m]), as before the lattice."""
        assert self.prop is not None
        params = self.params
        self._planned_s = now
        path = self._lattice_path(self._drop)
        if path is not None and len(path) > 1:  # (a path of one pose: there already, by the lattice)
            self._lattice = LatticeFollower(path, params.carry_speed_m_s * params.pair_speed_fraction,
                                            lookahead_m=params.pair_lattice_lookahead_m,
                                            max_turn_rad_s=params.pair_turn_rad_s)
            self._progress = (math.inf, now, path[0][2])  # progress is measured along the new path
            self._allow_for_path(now, self._lattice, path[0])
            return
        self._lattice = None
        rects, _ = self.context.obstacles((self.prop.name,), tuple(self.context.robots))
        # robots outside the pair (and what they carry) kept out by the traffic gap, as for a lone leg
        discs = keep_out_discs(self.context, self.robots[0], exclude=self.robots)
        point = self.prop.position()[:2]
        goal = self._drop + (control - point)  # the prop rides this far from the control point
        disc_path = None
        for scale in params.pair_corridor_scales:  # narrow the corridor if the area is too cluttered
            occupied = self.context.planner.occupancy(rects, discs, radius * scale)
            # the pair stands where it is now: the cells within the corridor radius of the start count
            # as free (as for NavLeg); otherwise, with props close around the pair, the full corridor
            # has no path and the pair would be steered along a narrowed one (or straight at the goal)
            # that its wheels and the carried prop do not clear
            disc_path = self.context.planner.plan(control, goal, occupied, start_clearance_m=radius * scale)
            if disc_path is not None:
                break
        if disc_path is None:
            disc_path = [tuple(goal)]
        self._follower = PointFollower(disc_path, params.carry_speed_m_s * params.pair_speed_fraction,
                                       lookahead_m=params.pair_lookahead_m,
                                       max_turn_rad_s=params.pair_turn_rad_s)

    def _lattice_path(self, drop, prop=None, frame=None, handles=None):
        """The pair's path on the lattice (poses of its centre) until the prop lies on `drop` (x, y) [m],
        or None. By default from where the pair stands with its prop; or with `prop` from `frame` (as
        `_pair_frame`'s, e.g. the poses it would park at), the carriers holding `handles`."""
        prop = prop if prop is not None else self.prop
        assert prop is not None
        params = self.params
        # props grown by what the pair strays from its path in a turn, not only the planner's margin
        rects, _ = self.context.obstacles((prop.name,), tuple(self.context.robots),
                                          grow=params.pair_lattice_clearance_m)
        discs = keep_out_discs(self.context, self.robots[0], exclude=self.robots)
        frame = frame if frame is not None else self._pair_frame()
        centre, heading, _, _ = frame
        parts = self._footprint_parts(frame, prop, handles)
        carried = parts[-1]  # the prop, in the pair's frame
        if self._lattice_planner is None:  # one planner: it keeps the props' occupancy between plans
            self._lattice_planner = LatticePlanner(self.context.planner, LatticeCosts(
                turn=params.pair_lattice_turn_cost, max_expansions=params.pair_lattice_expansions),
                wall_clearance_m=params.pair_lattice_clearance_m)
        planner = self._lattice_planner
        # near its start the pair may graze the margin (it parked within it), not the props themselves
        bare, _ = self.context.obstacles((prop.name,), tuple(self.context.robots), grow=0.0)
        start = (float(centre[0]), float(centre[1]), heading)
        # laid along its slot where the pair can get it there so (the room of the props to come), else
        # at whatever heading it can (a prop delivered askew is better than none)
        headings = self._slot_headings(prop, carried)
        for goal_headings in ([headings, None] if headings is not None else [None]):
            path = planner.plan(rects, discs, parts, start, drop, (carried.x, carried.y),
                                params.pair_goal_tolerance_m, escape_m=params.lattice_escape_m,
                                near_start_rects=bare, goal_headings=goal_headings)
            if path is not None:
                return path
        return None

    def _slot_headings(self, prop: PropIO, carried: Rect) -> list[int] | None:
        """The pair's lattice headings that put `prop` (`carried`: its rectangle in the pair's frame)
        down lying along its slot, within `slot_yaw_tolerance_rad` (the nearest one if none is), or None
        where it may lie at any yaw (`BehaviourContext.slot_yaw`)."""
        yaw = self.context.slot_yaw(self.zone, math.hypot(prop.half_x, prop.half_y))
        if yaw is None:
            return None
        off = [abs(math.remainder(h + carried.yaw - yaw, math.pi)) for h in HEADINGS]
        within = [k for k, a in enumerate(off) if a <= self.params.slot_yaw_tolerance_rad]
        return within or [int(np.argmin(off))]

    def _no_way_out(self) -> str:
        """Why the parked pair could not carry its prop to the zone from here ("" if it can): checked
        before the grasp, so that a pair boxed in by the props around it parks elsewhere."""
        assert self.prop is not None
        drop = self._drop_for(self.prop, self.prop.position()[:2])
        if self._lattice_path(drop) is None:
            return f"no way out with {self.prop.name} from this side"
        return ""

    def _footprint_parts(self, frame, prop=None, handles=None) -> list[Rect]:
        """The pair's shape as rectangles in its frame (`frame`, as `_pair_frame`'s: origin its
        centre, x along its heading):
        both bases, both arms (base centre to its handle, a bar of the arm's width: where the arm is while
        carrying, and will be once it grasps) and the prop (default: its own, each carrier at its handle;
        or `prop`, the carriers at `handles`)."""
        prop = prop if prop is not None else self.prop
        assert prop is not None
        handles = handles if handles is not None else tuple(c.handle for c in self.carriers)
        origin, heading, _, poses = frame
        c, s = math.cos(heading), math.sin(heading)

        def local(x: float, y: float) -> tuple[float, float]:
            dx, dy = x - float(origin[0]), y - float(origin[1])
            return c * dx + s * dy, -s * dx + c * dy

        parts = []
        for carrier, handle, pose in zip(self.carriers, handles, poses, strict=True):
            half_length, half_width = carrier.io.footprint_half_m
            parts.append(Rect(*local(pose[0], pose[1]), float(pose[2]) - heading, half_length, half_width))
            grip = prop.handle_matrix(handle)[:2, 3]
            base = np.array(pose[:2])
            arm = float(np.hypot(*(grip - base)))
            middle = 0.5 * (grip + base)
            parts.append(Rect(*local(*middle), math.atan2(*(grip - base)[::-1]) - heading,
                              0.5 * arm, self.params.arm_half_width_m))
        rect = prop.rect()
        parts.append(Rect(*local(rect.x, rect.y), rect.yaw - heading, rect.half_x, rect.half_y))
        return parts

    def _return(self, now: float) -> None:
        params = self.params
        for c in self.carriers:
            io = c.io
            c.q, _ = move_joints(io, io.stow_pose, c.q, self._max_step)
            io.open_gripper()
            x, y, yaw = self.context.staging[io.name]
            if c.leg is None:
                c.leg = NavLeg(self.context, io.name, (x, y), io.radius_m, speed_m_s=params.drive_speed_m_s)
                c.home_done = False
            if c.home_done:
                io.stop()
            elif c.leg.step(now, params.home_tolerance_m, self.dt):
                _, omega, error = self.turner.turn_to(io.base_pose(), yaw)
                io.drive(0.0, omega)
                if abs(error) < params.home_yaw_tolerance_rad:
                    io.stop()
                    c.home_done = True
        if all(c.home_done for c in self.carriers):
            self.finished_s = now
            self.machine.finish(now, "both back at staging" if not self.failure_reason else "")
