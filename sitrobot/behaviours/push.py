"""`Push`: one robot pushes a light prop of its action's category into the goal zone, without lifting it.

The worked example of a behaviour built on `BehaviourBase` (docs/extending.md). Its states:

    locate   the nearest unclaimed light prop of the category (claimed), and where in the zone it goes
    go_to    drive to a point behind the prop, on the far side from that drop point, and face it
    push     drive on, the chassis front against the prop, steering the prop's centre along a planned
             path to the drop point (`PushLeg`: the grid path of the prop's disc, off-axle point
             control), until it lies deep in the zone
    retreat  turn away from it in place (a drum's handle may lie on the chassis front's top edge:
             backing straight off would drag the drum by it), then back away
    return   drive home to the staging pose and face its heading

The pushed prop counts as moved by the robot (`context.carried`), so the traffic rules see its disc
and the other robot keeps its distance. A prop that slips off the front is approached again (at most
`PushParams.approaches` times); a state's timeout is a failure, after which the robot goes home. The
arm stays stowed and the gripper is never used: nothing is lifted. Where the prop lies when the robot is
home again decides its success: a drum dragged back out of the zone (its handle caught on the chassis)
is a failure, said so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sitrobot.adapters.prop_io import PropIO
from sitrobot.behaviours.base import BehaviourBase
from sitrobot.behaviours.context import BehaviourContext
from sitrobot.skills.legs import CarryLeg, NavLeg
from sitrobot.skills.navigation import NavParams, PointFollower, UnicycleController, wrap_angle
from sitrobot.skills.state_machine import StateSpec


@dataclass(frozen=True)
class PushParams:
    """The push's numbers: lengths [m], speeds [m/s], rates [rad/s], times [s]."""

    standoff_m: float = 0.30  # the approach ends this far behind the prop's edge ...
    align_rad: float = 0.08  # ... facing the push direction this closely
    push_speed_m_s: float = 0.25  # slow: a drum pushed faster rolls off the chassis front
    push_turn_rad_s: float = 0.6
    push_accel: tuple[float, float] = (0.5, 1.0)  # [m/s^2], [rad/s^2]
    lookahead_m: float = 0.5  # pursuit distance of the prop's centre along its path
    lost_lateral_m: float = 0.22  # the prop this far off the base's centre line has slipped off ...
    lost_ahead_m: float = 1.1  # ... or this far ahead of the base origin has been left behind
    approaches: int = 3  # approaches at most (the first included) before the push fails
    inside_margin_m: float = 0.3  # pushed on until its disc is this far inside the zone (deep: a nudge
    # on the way home must not put it out again)
    retreat_turn_rad: float = 1.6  # turned in place before backing away
    retreat_m: float = 0.6  # then backed away, clear of the prop for the drive home
    retreat_speed_m_s: float = 0.2
    locate_s: float = 2.0
    go_to_s: float = 60.0
    push_s: float = 90.0
    retreat_s: float = 10.0
    return_s: float = 90.0


STATES = ("locate", "go_to", "push", "retreat", "return")
REASONS = {"locate": "found nothing to push", "go_to": "could not get behind the object",
           "push": "did not push the object into the zone in time", "retreat": "could not back away",
           "return": "did not get back to staging"}


class PushLeg(CarryLeg):
    """A drive that pushes a prop's centre to a goal: the prop's disc planned on the grid (never the
    lattice: a pushed prop does not follow a turn in place) and followed by off-axle point control."""

    def _plan(self, now: float, pose) -> None:
        self.planned_at = now
        self.lattice = None
        path = self._plan_path(self._point(pose))
        if path is None:
            self.failed_plans += 1
            path = [tuple(self.goal)]
        self.follower = PointFollower(path, self.speed_m_s, lookahead_m=self.lookahead_m,
                                      max_turn_rad_s=self.controller.params.max_turn_rad_s)

    lookahead_m = PushParams.lookahead_m


class Push(BehaviourBase):
    """One robot pushes the nearest light prop of `action`'s category into its goal zone.

    Args:
        context: the shared scene view; robot: the pushing robot's name; action: "cleanup" or "rescue".
        push: the push's numbers (`PushParams`); the drives' own come from `context.params`.
    """

    def __init__(self, context: BehaviourContext, robot: str, action: str, push: PushParams | None = None):
        self.push = push if push is not None else PushParams()
        p = self.push
        timeouts = {"locate": p.locate_s, "go_to": p.go_to_s, "push": p.push_s, "retreat": p.retreat_s,
                    "return": p.return_s}
        super().__init__(context, (robot,), action, [StateSpec(s, timeouts[s], REASONS[s]) for s in STATES],
                         "locate")
        self.robot = robot
        self.io = context.robot(robot)
        context.partners[robot] = frozenset()
        self.turner = UnicycleController(NavParams(max_turn_rad_s=p.push_turn_rad_s))
        self.leg: NavLeg | None = None
        self.drop = np.zeros(2)  # [m] where the prop's centre is pushed to
        self.approaches = 0
        self._line: tuple[float, float, float] = (0.0, 0.0, 0.0)  # (x, y, yaw) a retreat backs along

    def _summary_fields(self) -> dict[str, object]:
        return {"approaches": self.approaches}

    # --- states --------------------------------------------------------------------------------
    def _locate(self, now: float) -> None:
        pose = self.io.base_pose()
        found = self.context.candidates(self.category, np.array(pose[:2]), heavy=False)
        if not found:
            self._fail(now, f"locate: no light {self.category} left to push")
            return
        self.prop = found[0]
        self.context.claims[self.prop.name] = self.robot
        self.drop = self.context.drop_point(self.zone, self.prop.position(), self._radius(self.prop))
        self._approach(now, f"nearest light {self.category}: {self.prop.name}")

    def _approach(self, now: float, reason: str) -> None:
        """Head for the point behind the prop (seen from the drop point) and face the push direction."""
        assert self.prop is not None
        self.approaches += 1
        self.context.carried.pop(self.robot, None)
        centre = self.prop.position()[:2]
        direction = (self.drop - centre) / max(float(np.hypot(*(self.drop - centre))), 1e-9)
        front = self.io.footprint_half_m[0]
        behind = centre - (self._radius(self.prop) + front + self.push.standoff_m) * direction
        self._line = (float(behind[0]), float(behind[1]), math.atan2(direction[1], direction[0]))
        self.leg = NavLeg(self.context, self.robot, behind, self.io.radius_m, exclude_props=(),
                          speed_m_s=self.params.drive_speed_m_s)
        self._go("go_to", now, reason, "path")

    def _go_to(self, now: float) -> None:
        assert self.leg is not None and self.prop is not None
        if self._phase == "path":
            if self.leg.step(now, self.params.park_tolerance_m, self.dt):
                self._set_phase("align", now)
            return
        _, omega, error = self.turner.turn_to(self.io.base_pose(), self._line[2])
        self.io.drive(0.0, omega)
        if abs(error) < self.push.align_rad:
            self.io.stop()
            self.context.carried[self.robot] = self.prop  # moved by this robot now: others see its disc
            p = self.push
            self.leg = PushLeg(self.context, self.robot, self.prop, self.drop, self._radius(self.prop),
                               p.push_speed_m_s, p.push_turn_rad_s, p.push_accel)
            self._go("push", now, f"behind {self.prop.name}, pushing it to "
                                  f"({self.drop[0]:.2f}, {self.drop[1]:.2f})")

    def _push(self, now: float) -> None:
        assert self.leg is not None and self.prop is not None
        centre = self.prop.position()
        if self.zone.contains(centre, self._radius(self.prop) + self.push.inside_margin_m):
            self._start_retreat(now, f"{self.prop.name} in {self.zone.name}")
            return
        x, y, yaw = self.io.base_pose()
        dx, dy = centre[0] - x, centre[1] - y
        ahead = dx * math.cos(yaw) + dy * math.sin(yaw)
        lateral = -dx * math.sin(yaw) + dy * math.cos(yaw)
        if abs(lateral) > self.push.lost_lateral_m or not 0.0 < ahead < self.push.lost_ahead_m:
            self.io.stop()
            why = f"{self.prop.name} slipped off the front ({ahead:.2f} m ahead, {lateral:+.2f} m aside)"
            if self.approaches >= self.push.approaches:
                self._fail(now, f"push: {why} after {self.approaches} approaches")
                return
            self._approach(now, f"{why}: approach again")
            return
        if self.leg.step(now, 0.1, self.dt):
            self._start_retreat(now, f"{self.prop.name} at its drop point")

    def _start_retreat(self, now: float, reason: str) -> None:
        self.io.stop()
        self.context.carried.pop(self.robot, None)
        self._line = self.io.base_pose()
        self._go("retreat", now, reason, "turn")

    def _retreat(self, now: float) -> None:
        x0, y0, yaw = self._line
        pose = self.io.base_pose()
        if self._phase == "turn":
            # turn toward home's side: the prop stays in the zone, the chassis front slides off it
            home = self.context.staging[self.robot]
            side = 1.0 if wrap_angle(math.atan2(home[1] - y0, home[0] - x0) - yaw) >= 0 else -1.0
            _, omega, error = self.turner.turn_to(pose, wrap_angle(yaw + side * self.push.retreat_turn_rad))
            self.io.drive(0.0, omega)
            if abs(error) < self.push.align_rad:
                self.io.stop()
                self._line = pose
                self._set_phase("back", now)
            return
        backed = -((pose[0] - x0) * math.cos(yaw) + (pose[1] - y0) * math.sin(yaw))
        if backed >= self.push.retreat_m:
            self.io.stop()
            self._go_home(now, f"backed {backed:.2f} m away")
            return
        v, omega = self.turner.straight(pose, (x0, y0), yaw, -self.push.retreat_speed_m_s)
        self.io.drive(v, omega)

    def _go_home(self, now: float, reason: str) -> None:
        x, y, _ = self.context.staging[self.robot]
        self.leg = NavLeg(self.context, self.robot, (x, y), self.io.radius_m,
                          speed_m_s=self.params.drive_speed_m_s)
        self._go("return", now, reason, "path")

    def _return(self, now: float) -> None:
        assert self.leg is not None
        params = self.params
        if self._phase == "path":
            if self.leg.step(now, params.home_tolerance_m, self.dt):
                self._set_phase("align", now)
            return
        _, _, yaw = self.context.staging[self.robot]
        _, omega, error = self.turner.turn_to(self.io.base_pose(), yaw)
        self.io.drive(0.0, omega)
        if abs(wrap_angle(error)) < params.home_yaw_tolerance_rad:
            prop = self.prop
            if not self.failure_reason and prop is not None and not self.zone.contains(prop.position()):
                # its own view of success is where the prop lies: a drum whose handle rode onto the
                # chassis top can be dragged out again by the retreat
                self.machine.fail(f"return: {prop.name} left {self.zone.name} after the push")
            self.finish(now, "back at staging" if not self.failure_reason else "")

    # --- failing -------------------------------------------------------------------------------
    def _fail(self, now: float, reason: str) -> None:
        """Record the failure, let the prop go (unclaimed), and go home unless already on the way."""
        self.machine.fail(reason)
        self.context.carried.pop(self.robot, None)
        if self.prop is not None:
            self.context.claims.pop(self.prop.name, None)
        if self.state == "return":
            self.finish(now)
        else:
            self._go_home(now, reason)

    @staticmethod
    def _radius(prop: PropIO) -> float:
        """[m] the disc bounding the prop's footprint (handles included)."""
        return math.hypot(prop.half_x, prop.half_y)


__all__ = ["Push", "PushLeg", "PushParams"]
