"""`CarryBehaviour`: the pick-carry-drop-return skeleton shared by one carrier and by two.

"locate the closest attractor, pickup the attractor, transport the attractor to a disposal area where
it is dropped off and finally return to a staging area": a state machine over `STATES`, every state
with a timeout and a failure reason. What does not depend on how many robots carry lives here, once:
the per-robot `Carrier` state, the carry's states and their timeouts, failures (let go, then go home),
bounded retries of a grasp or lift, driving to the park poses, putting the prop down, letting go, backing
away, and what the summary adds (the clock, the state machine and the summary itself are
`BehaviourBase`'s). `PickCarry` (one carrier) and `JointCarry` (two) add how they locate, grasp,
lift, transport and return.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from sitrobot.adapters.robot_io import RobotIO
from sitrobot.behaviours.base import BehaviourBase
from sitrobot.behaviours.context import BehaviourContext
from sitrobot.behaviours.params import BehaviourParams
from sitrobot.skills.arm import move_joints, track_arm
from sitrobot.skills.grasp import SlipMonitor, lifted
from sitrobot.skills.lattice import LatticeFollower
from sitrobot.skills.legs import NavLeg, ParkManeuver
from sitrobot.skills.navigation import NavParams, UnicycleController
from sitrobot.skills.state_machine import STATES, StateSpec

# The states in which the carriers may have a hand on the prop: a failure there lets go first.
HANDLING_STATES = ("pre_grasp", "grasp", "lift", "transport", "place")
TIMEOUT_REASONS = {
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


def state_specs(params: BehaviourParams) -> list[StateSpec]:
    """The states with their timeouts (`params.<state>_s`) and the reasons they give when they time out."""
    return [StateSpec(s, getattr(params, f"{s}_s"), TIMEOUT_REASONS[s]) for s in STATES]


class Carrier:
    """One robot's part in a carry: its adapter, arm command, handle, slip monitor, legs and the poses
    its moves start from."""

    def __init__(self, io: RobotIO):
        self.io = io
        self.name: str = io.name
        self.q = np.zeros(0)  # [rad] the arm command, from the scene at the first step
        self.handle = 0  # the prop handle this robot grasps (0 or 1)
        self.slip = SlipMonitor()
        self.park: ParkManeuver | None = None
        self.leg: NavLeg | None = None
        self.home_done = False
        self.grip: np.ndarray | None = None  # the grasp site's 4x4 target on the handle
        self.lower_from: np.ndarray | None = None  # the grasp-site pose a vertical move starts from
        self.line: tuple[float, float, float] = (0.0, 0.0, 0.0)  # (x, y, yaw) a straight back-off follows


class CarryBehaviour(BehaviourBase):
    """The shared skeleton of a carry by the robots `robots` (see the module docstring).

    A subclass implements the states `_locate`, `_pre_grasp`, `_grasp`, `_lift`, `_transport` and
    `_return` (`_go_to`, `_place`, `_release` and `_retreat` are common), and sets `turn_rate_rad_s`
    (its turns in place) and `place_speed_m_s` (how fast it lowers the prop) from its parameters.

    Args:
        context: the shared scene view (`BehaviourContext(scene, physics)`).
        robots: the carriers' names (their attachment prefixes in the scene, roles of the domain).
        action: "cleanup" (a hazard to the disposal area) or "rescue" (a victim to triage).
        target: a prop name to handle instead of the nearest one of the action's category.
    """

    def __init__(self, context: BehaviourContext, robots: Sequence[str], action: str,
                 target: str | None, turn_rate_rad_s: float, place_speed_m_s: float):
        self.carriers = [Carrier(context.robot(name)) for name in robots]
        for name in robots:  # this behaviour's robots carry together (a lone carrier has no partner)
            context.partners[name] = frozenset(robots) - {name}
        super().__init__(context, robots, action, state_specs(context.params), "locate")
        self._requested = target
        self.attempts = 0
        self.reparks = 0  # times it parked somewhere else because the arm or the pair could not get there
        self._no_repark = False  # every other place to park was tried
        self.holding = False
        self._z = 0.0  # [m] the vertical offset of the move in progress (descend, lift, lower, raise)
        self._regrasp = False  # a prop set down to be grasped again (a lone carrier's drag recovery)
        # [m] how far above the floor the prop stood when grasped (on a platform; 0.0 on the floor): it is
        # lowered that much further to reach the floor
        self.raised_m = 0.0
        self.place_speed_m_s = place_speed_m_s
        self.turner = UnicycleController(NavParams(max_turn_rad_s=turn_rate_rad_s))

    @property
    def max_slip_m(self) -> float:
        """[m] the largest slip of a handle in its grasp so far (over the carriers)."""
        return max(c.slip.max_slip_m for c in self.carriers)

    def _summary_fields(self) -> dict[str, Any]:
        return {"grasp_attempts": self.attempts, "reparks": self.reparks,
                "max_slip_m": round(self.max_slip_m, 5)}

    # --- stepping (`BehaviourBase.step` calls these) -------------------------------------------
    def _on_first_step(self, now: float) -> None:
        for c in self.carriers:
            c.q = c.io.arm_target()

    def _hold(self) -> None:
        for c in self.carriers:
            c.io.stop()

    def _before_state(self, now: float) -> None:
        if self.holding and self.prop is not None and self.state in ("lift", "transport"):
            # carry slip: from the confirmed grasp until the prop is lowered (placing it shifts it on purpose)
            for c in self.carriers:
                c.slip.update_at(*c.io.site_frame(), self.prop.handle_position(c.handle))

    @property
    def _max_step(self) -> float:
        """[rad] arm command rate limit per control step."""
        return self.params.joint_speed_rad_s * self.dt

    # --- failing, retrying, timing out ---------------------------------------------------------
    def _allow_for_path(self, now: float, follower: LatticeFollower, pose) -> None:
        """A new path was planned for the transport: let the transport last as long as following it from
        `pose` takes (x `transport_path_slack`, + `transport_path_margin_s`), where that is longer than
        its timeout, up to `transport_max_s` after the transport began. A long detour round clutter is
        no failure; a carrier that plans again and again without getting anywhere is stopped by the cap."""
        params = self.params
        needed = params.transport_path_slack * follower.time_left_s(pose) + params.transport_path_margin_s
        self.machine.allow_until(min(now + needed, self.machine.entered_s + params.transport_max_s))

    def _fail(self, now: float, reason: str) -> None:
        """Record the failure and let go / go home: release if handling the prop, else return."""
        self.machine.fail(reason)
        self._regrasp = False
        for name in self.robots:
            self.context.carried.pop(name, None)
        if self.prop is not None:
            self.context.claims.pop(self.prop.name, None)
        if self.state in HANDLING_STATES:
            self._go("release", now, reason)
        elif self.state != "return":
            for c in self.carriers:
                c.leg = None
            self._go("return", now, reason, "path")
        else:
            for c in self.carriers:
                c.io.stop()
            self.finished_s = now
            self.machine.finish(now)

    # the states whose timeout first tries another place to park (`_repark`), and how often
    _repark_states: tuple[str, ...] = ()

    def _repark_limit(self) -> int:
        return 0

    def _repark(self, now: float, why: str) -> bool:
        """Park somewhere else (another approach pose, another side, another prop) after `why`; False
        when there is nowhere else to try."""
        return False

    def _on_timeout(self, now: float) -> None:
        spec = self.machine.specs[self.state]
        if (self.state in self._repark_states and self.reparks < self._repark_limit() and not self._no_repark
                and self._repark(now, f"{self.state}: {spec.timeout_reason}")):
            self.reparks += 1
            self.holding = False
            for c in self.carriers:
                c.slip.stop()
                c.io.open_gripper()
            return
        if self.state == "pre_grasp":
            self.attempts += 1  # an arm that cannot reach the handle uses up an attempt too
        if self.state in ("grasp", "lift", "pre_grasp") and self.attempts < self.params.grasp_attempts:
            self._retry(now, spec.timeout_reason)
            return
        if self.state == "retreat" and not self._regrasp:
            # the prop is down and let go: not backing the full distance is no failure, go home
            self._home_anyway(now, f"retreat: {spec.timeout_reason}; going home anyway")
            return
        self._fail(now, f"{self.state}: {spec.timeout_reason}"
                   + (f" ({self.object_name})" if self.object_name else ""))

    def _home_anyway(self, now: float, reason: str) -> None:
        """Leave a retreat that timed out for the return home."""
        for c in self.carriers:
            c.leg = None
        self._go("return", now, reason, "path")

    def _retry(self, now: float, why: str) -> None:
        """A failed grasp or lift: open, raise the hand, try again from pre-grasp (bounded by the caller)."""
        self.holding = False
        for c in self.carriers:
            c.slip.stop()
            c.io.open_gripper()
        self._go("pre_grasp", now, f"retry after: {why}", phase="open")

    def _attempt_failed(self, now: float, why: str) -> None:
        """Retry, or fail once `grasp_attempts` attempts are used up."""
        if self.attempts < self.params.grasp_attempts:
            self._retry(now, why)
        else:
            assert self.prop is not None
            self._fail(now, f"{self.state}: {why} after {self.attempts} attempts ({self.prop.name})")

    # --- the states every carry shares ---------------------------------------------------------
    def _no_way_out(self) -> str:
        """Why the carriers, parked, could not carry the prop away from here ("" if they can): a carrier
        that knows checks before it grasps, and parks elsewhere instead."""
        return ""

    def _go_to(self, now: float) -> None:
        """Drive each carrier to its park pose, arm stowed and gripper open."""
        for c in self.carriers:
            assert c.park is not None
            c.q, _ = move_joints(c.io, c.io.stow_pose, c.q, self._max_step)
            c.io.open_gripper()
            c.park.step(now, self.dt)
        if "go_to" in self._repark_states and self.reparks < self._repark_limit() and not self._no_repark:
            for c in self.carriers:
                assert c.park is not None
                why = c.park.blocked(now)
                if why:
                    if self._repark(now, f"go_to: {c.name} could not park ({why})"):
                        self.reparks += 1
                        return
                    self._no_repark = True  # nowhere else left: go on until go_to times out
                    break
        if all(c.park is not None and c.park.done for c in self.carriers):
            blocked = self._no_way_out()
            if (blocked and "go_to" in self._repark_states and self.reparks < self._repark_limit()
                    and not self._no_repark):
                if self._repark(now, f"go_to: {blocked}"):
                    self.reparks += 1
                    return
                self._no_repark = True  # nowhere better left: try from here
            if len(self.carriers) == 1:
                pose = self.carriers[0].io.base_pose()
                reason = f"parked at ({pose[0]:.2f}, {pose[1]:.2f})"
            else:
                reason = "both parked"
            self._go("pre_grasp", now, reason, "reach")

    def _place(self, now: float) -> None:
        """Lower the prop from where each hand stopped until it rests on the floor."""
        assert self.prop is not None
        params = self.params
        depth = params.lift_m + params.place_extra_m + self.raised_m
        self._z = min(depth, self._z + self.place_speed_m_s * self.dt)
        for c in self.carriers:
            c.io.stop()
            c.io.close_gripper()
            assert c.lower_from is not None
            c.q, _ = track_arm(c.io, lifted(c.lower_from, -self._z), c.q, self._max_step)
        if self._z >= depth or self.prop.supported(self.context.gripper_geoms):
            self._go("release", now, f"{self.prop.name} on the floor", "open")

    def _release(self, now: float) -> None:
        """Open the grippers; then raise the hands from where they let go."""
        gaps = []
        for c in self.carriers:
            c.io.stop()
            c.io.open_gripper()
            gaps.append(c.io.gripper_gap())
        if min(gaps) > self.params.release_gap_m or now - self.machine.entered_s > self.params.release_wait_s:
            self.holding = False
            for c in self.carriers:
                c.slip.stop()
                c.lower_from = c.io.site_matrix()
                c.line = c.io.base_pose()
            self._z = 0.0
            self._go("retreat", now, "gripper open" if len(self.carriers) == 1 else "both grippers open",
                     "raise")

    def _retreat(self, now: float) -> None:
        """Raise the hands clear of the prop, then back the bases straight away from it."""
        params = self.params
        if self._phase == "raise":
            self._z = min(params.retreat_raise_m, self._z + params.retreat_raise_speed_m_s * self.dt)
            for c in self.carriers:
                c.io.stop()
                assert c.lower_from is not None
                c.q, _ = track_arm(c.io, lifted(c.lower_from, self._z), c.q, self._max_step)
            if self._z >= params.retreat_raise_m:
                self._set_phase("back", now)
            return
        backed = []
        for c in self.carriers:
            pose = c.io.base_pose()
            x0, y0, yaw0 = c.line
            backed.append(-((pose[0] - x0) * math.cos(yaw0) + (pose[1] - y0) * math.sin(yaw0)))
            v, omega = self.turner.straight(pose, (x0, y0), yaw0, -params.retreat_speed_m_s)
            c.io.drive(v, omega)
        if min(backed) > params.retreat_m:
            for c in self.carriers:
                c.io.stop()
                c.leg = None
            self._after_retreat(now)

    def _after_retreat(self, now: float) -> None:
        """Backed clear of the put-down prop: go home."""
        self._go("return", now, "clear of the object", "path")
