"""`Teleop`: the teleoperated robot driven by a person (the operator's console, `--operator web-drive`).

The person holds a twist (arrow keys / WASD: fractions of the top speeds) and asks for arm skills; the
robot does the rest with the behaviours' own parts, so a person's grasp is the same friction grasp as a
scripted one:

    drive        the base follows the person's twist, rate-limited as the behaviours' (NavLeg's limits
                 empty, the carry limits holding a prop); the arm folds to its stowed pose
    G (grasp)    the handle in front of the base, within the arm's reach, is grasped from above: mink IK
                 to a pre-grasp pose, descent, fingers closed until both pads touch, lift, lift check
                 (PickCarry's pre_grasp / grasp / lift states, its retries included); then "transport"
    transport    the person drives with the prop aloft; a drop is detected as PickCarry detects it
    P (put down) lower until the prop is supported, open, raise the hand; back to "drive"
    F (finish)   the person is done (holding a prop, it is put down first); the behaviour ends

A skill that cannot be done now (nothing within reach, a heavy prop that will not leave the floor) says
why in `status` and hands the robot back to the person: it is no failure of the trial. Nothing here
moves a prop but the fingers. The object counted for the person's outcome is the last prop of their
action's category that they lifted (`object_name`), wherever it finally lies.

The person's inputs come from `source`: ``command() -> (linear, angular)`` in [-1, 1] and
``take_skills() -> ["grasp" | "place" | "finish", ...]`` (sitrobot.console.operator.WebOperator).
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np

from sitrobot.adapters.prop_io import PropIO
from sitrobot.behaviours.context import BehaviourContext
from sitrobot.behaviours.params import BehaviourParams
from sitrobot.behaviours.pick_carry import PickCarry
from sitrobot.skills.arm import move_joints, track_arm
from sitrobot.skills.grasp import lifted
from sitrobot.skills.state_machine import StateMachine, StateSpec

SPEED_M_S = 0.5  # [m/s] the person's top speed empty (the wheels allow 0.8)
TURN_RAD_S = 1.2  # [rad/s] top turn rate empty
CARRY_SPEED_M_S = 0.4  # [m/s] holding a prop: slower than the scripted carry, so it does not swing ...
# ... and the turn rate [rad/s] holding one is the params' carry_turn_rad_s
EMPTY_ACCEL = (1.0, 3.0)  # [m/s^2], [rad/s^2]: NavLeg's limits; holding a prop, the params' carry_accel
# Where a handle may lie, seen from the base, for G to go for it: the robot's `grasp_window_m` ahead of
# the base origin (its spec's: the arm's), and this angle off the heading [rad].
REACH_ANGLE_RAD = math.radians(40.0)
STATES = ("drive", "pre_grasp", "grasp", "lift", "transport", "place", "release", "retreat")


class PersonSource(Protocol):
    """The person's inputs, as the console passes them on (sitrobot.console.operator.WebOperator)."""

    def command(self) -> tuple[float, float]:
        """(linear, angular) held now, fractions of the top speeds in [-1, 1]."""
        ...

    def take_skills(self) -> list[str]:
        """The skills ("grasp", "place", "finish") asked for since the last call, oldest first."""
        ...


def teleop_specs(params: BehaviourParams) -> list[StateSpec]:
    """The states and timeouts: the person's own states never time out (the trial's limit ends them)."""
    reasons = {
        "pre_grasp": "the arm did not reach above the handle", "grasp": "the fingers did not close on it",
        "lift": "it did not leave the floor", "place": "could not put it down",
        "release": "gripper did not open", "retreat": "could not raise the hand",
    }
    return [StateSpec(s, math.inf, "") if s in ("drive", "transport")
            else StateSpec(s, getattr(params, f"{s}_s"), reasons[s]) for s in STATES]


class Teleop(PickCarry):
    """The person's behaviour for the teleoperated robot.

    Args:
        context: the scene's shared `BehaviourContext` (the autonomous robot's behaviour uses it too).
        robot: the robot's name (its role, `OPERATOR`).
        action: the person's chosen action; it decides which lifted prop counts.
        source: the person's inputs (see the module docstring).
    """

    _summary_extra = {"driven_by": "person"}

    def __init__(self, context: BehaviourContext, robot: str, action: str, source: PersonSource):
        super().__init__(context, robot, action)
        self.machine = StateMachine(teleop_specs(self.params), "drive", name=f"{robot}:teleop")
        self.source = source
        self.status = "drive with the arrow keys or WASD"
        self.counted: PropIO | None = None
        self.lifted_props: list[str] = []
        self.skills: list[dict[str, Any]] = []  # each skill asked for: when, what, how it went
        self.distance_m = 0.0
        self.start_pose: tuple[float, float, float] | None = None
        self._last_xy: tuple[float, float] | None = None
        self._finishing = False

    @property
    def object_name(self) -> str | None:
        return None if self.counted is None else self.counted.name

    # --- stepping ------------------------------------------------------------------------------
    def step(self, physics) -> None:
        now, first = self._advance_clock(physics)
        io, arm = self.io, self.arm
        if first:
            arm.q = io.arm_target()
            self.start_pose = io.base_pose()
        self._odometry()
        if self.done:
            io.stop()
            return
        for skill in self.source.take_skills():
            self._request(skill, now)
        if self.done:
            io.stop()
            return
        if self.holding and self.prop is not None and self.state in ("lift", "transport"):
            arm.slip.update(io.site_matrix(), self.prop.handle_matrix(arm.handle))
        if self.machine.timed_out(now):
            self._on_timeout(now)
            return
        getattr(self, f"_{self.state}")(now)

    def _odometry(self) -> None:
        x, y, _ = self.io.base_pose()
        if self._last_xy is not None:
            self.distance_m += math.hypot(x - self._last_xy[0], y - self._last_xy[1])
        self._last_xy = (x, y)

    def _twist(self, carrying: bool) -> None:
        """The person's twist, scaled to the top speeds and rate-limited."""
        linear, angular = self.source.command()
        accel: tuple[float, float]
        if carrying:
            v, omega, accel = (linear * CARRY_SPEED_M_S, angular * self.params.carry_turn_rad_s,
                               self.params.carry_accel)
        else:
            v, omega, accel = linear * SPEED_M_S, angular * TURN_RAD_S, EMPTY_ACCEL
        self.io.drive(v, omega, self.dt, accel)

    # --- the person's requests -----------------------------------------------------------------
    def _request(self, skill: str, now: float) -> None:
        record: dict[str, Any] = {"t": round(now, 3), "skill": skill, "state": self.state}
        self.skills.append(record)
        if skill == "finish":
            if self.state == "transport":
                self._finishing = True
                self._put_down(now, "finishing: putting it down first")
            elif self.state == "drive":
                self.io.stop()
                self.status = "finished"
                self.finished_s = now
                self.machine.finish(now, "the person finished")
            else:
                self._finishing = True
                self.status = "finishing once the arm is done"
        elif skill == "grasp":
            if self.state != "drive":
                self.status = f"grasp: not now (the arm is busy: {self.state})"
            else:
                self._start_grasp(now)
        elif skill == "place":
            if self.state != "transport":
                self.status = "put down: you are not holding anything"
            else:
                self._put_down(now, "put down")
        record["result"] = self.status

    def _start_grasp(self, now: float) -> None:
        found = self.handle_in_front()
        if found is None:
            self.status = ("grasp: no handle within reach in front of your robot; drive closer, facing the "
                           "object's end")
            return
        prop, handle = found
        owner = self.context.claims.get(prop.name)
        if owner not in (None, self.robot):
            self.status = f"grasp: the {owner} robot is handling {prop.name}"
            return
        self.io.stop()
        self.prop, self.arm.handle, self.attempts = prop, handle, 0
        self.context.claims[prop.name] = self.robot
        self.status = f"grasping {prop.name}"
        self._go("pre_grasp", now, f"the person asked to grasp {prop.name}, handle_{handle}", "reach")

    def _put_down(self, now: float, why: str) -> None:
        assert self.prop is not None
        self.io.stop()
        self.context.carried.pop(self.robot, None)
        self._z = 0.0
        self.arm.lower_from = self.io.site_matrix()
        self.status = f"putting {self.prop.name} down"
        self._go("place", now, why, "lower")

    def handle_in_front(self) -> tuple[PropIO, int] | None:
        """(prop, handle) of the handle nearest to where a parked arm reaches, among those within
        the robot's `grasp_window_m` ahead of the base and REACH_ANGLE_RAD off its heading; None if none."""
        x, y, yaw = self.io.base_pose()
        heading = np.array([math.cos(yaw), math.sin(yaw)])
        reach_min_m, reach_max_m = self.io.spec.grasp_window_m
        best: tuple[float, PropIO, int] | None = None
        for prop in self.context.props:
            if any(p is prop for p in self.context.carried.values()):
                continue
            for handle in (0, 1):
                offset = prop.handle_matrix(handle)[:2, 3] - np.array([x, y])
                distance = float(np.hypot(*offset))
                if not reach_min_m <= distance <= reach_max_m:
                    continue
                angle = math.acos(max(-1.0, min(1.0, float(offset @ heading) / max(distance, 1e-9))))
                if angle > REACH_ANGLE_RAD:
                    continue
                score = abs(distance - self.io.spec.reach_m) + 0.3 * angle
                if best is None or score < best[0]:
                    best = (score, prop, handle)
        return None if best is None else (best[1], best[2])

    # --- states (pre_grasp, grasp, lift, place and release are PickCarry's) -----------------------
    def _drive(self, now: float) -> None:
        io, arm = self.io, self.arm
        arm.q, _ = move_joints(io, io.stow_pose, arm.q, self._max_step)
        io.open_gripper()
        self._twist(carrying=False)

    def _lift(self, now: float) -> None:
        super()._lift(now)
        if self.state == "transport":  # the lift check passed: the person holds it now
            assert self.prop is not None
            self._held_s = now
            self.context.carried[self.robot] = self.prop
            self.lifted_props.append(self.prop.name)
            if self.prop.category == self.category:
                self.counted = self.prop
            self.status = f"holding {self.prop.name}: drive it to its zone, P puts it down"
            self._set_phase("carry", now)
            if self._finishing:
                self._put_down(now, "finishing: putting it down first")

    def _transport(self, now: float) -> None:
        assert self.prop is not None
        io, arm, params = self.io, self.arm, self.params
        io.close_gripper()
        left, right = io.pad_contacts(self.prop.handle_geom_ids)
        if left or right:
            self._held_s = now
        if now - self._held_s > params.drop_contact_s or arm.slip.last_slip_m > params.drop_slip_m:
            self.holding = False  # PickCarry's drop test
            self._fail(now, f"dropped {self.prop.name}")
            return
        self._twist(carrying=True)

    def _retreat(self, now: float) -> None:
        """Raise the open hand clear of the prop, then hand the robot back to the person."""
        io, arm, params = self.io, self.arm, self.params
        io.stop()
        assert arm.lower_from is not None  # where the hand let go (the release sets it)
        self._z = min(params.retreat_raise_m, self._z + params.retreat_raise_speed_m_s * self.dt)
        arm.q, _ = track_arm(io, lifted(arm.lower_from, self._z), arm.q, self._max_step)
        if self._z >= params.retreat_raise_m:
            self._back_to_person(now, "hand clear")

    def _back_to_person(self, now: float, why: str) -> None:
        if self._finishing:
            self.io.stop()
            self.status = "finished"
            self.finished_s = now
            self.machine.finish(now, f"{why}; the person finished")
            return
        if self.status.startswith("putting") and self.prop is not None:
            self.status = f"put down {self.prop.name}: drive on"
        self._go("drive", now, why)

    # --- failures are the person's to handle, not the trial's -----------------------------------
    def _fail(self, now: float, reason: str) -> None:
        """A skill that did not work: say why, let go if holding, give the robot back to the person."""
        self.status = f"{reason}: drive on, or try again"
        self.context.carried.pop(self.robot, None)
        if self.prop is not None and self.context.claims.get(self.prop.name) == self.robot \
                and self.prop.name not in self.lifted_props:
            self.context.claims.pop(self.prop.name, None)  # never lifted: free for the other robot
        if self.state in ("pre_grasp", "grasp", "lift", "transport", "place"):
            self._go("release", now, reason)
        else:
            self._back_to_person(now, reason)

    def _on_timeout(self, now: float) -> None:
        if self.state == "retreat":
            self._back_to_person(now, "hand raised as far as it went")
            return
        super()._on_timeout(now)

    def drive_summary(self) -> dict[str, Any]:
        """What the person did with the robot: distance driven [m], start and end poses, skills, props."""
        end = None if self._last_xy is None else [round(v, 4) for v in self._last_xy]
        return {
            "distance_m": round(self.distance_m, 4),
            "start": None if self.start_pose is None else [round(v, 4) for v in self.start_pose],
            "end": end,
            "skills": list(self.skills),
            "lifted": list(self.lifted_props),
            "counted": self.object_name,
        }
