"""`WebOperator`: one trial's teleoperated-robot operator, a person at the console's page.

The task calls it at three points (the operator hooks of `CleanupRescue`, see
sitrobot.tasks.cleanup_rescue.task):

    decide(physics, matrix) -> action | None   at the decision point: shows the person their outcome
                                               matrix and the live scene, waits for C / R (or the
                                               timeout: None, and the task's max_own acts instead)
    make_behaviours(scene, physics, actions, joint)
                                               in "web-drive" mode the teleoperated robot gets the
                                               `Teleop` behaviour, driven by the person, instead of the
                                               scripted one (a joint carry stays the pair's own)
    capture(physics, task)                     after every control step (run_trial): the person's
                                               inputs, the page's state and frame, real-time pacing

and `Teleop` reads `command()` (the base twist as fractions of its top speeds) and `take_skills()`.

Everything the person does is recorded in `inputs` (the trial result's ``operator_inputs``): each
entry is the message with ``t_sim`` (simulated time it arrived [s]), ``latency_s`` (wall-clock seconds
since the console asked for that phase's input: the decision question, the start of driving, the page
between trials), ``phase`` and ``client``; inputs that could not apply carry ``ignored`` with the reason.
A timeout is an entry of type "timeout".
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

from sitrobot.errors import UsageError
from sitrobot.tasks.cleanup_rescue.domain import OPERATOR, ROBOT, ROLES

MODES = ("web", "web-drive")
STATE_PERIOD_S = 0.2  # [s] wall time between state messages while running (frames go at their own rate)
_ANY_PHASE = ("camera", "connect", "disconnect")  # inputs that apply whatever the trial is doing


def input_entry(item: Any, phase: str, asked_s: float, t_sim: float) -> dict[str, Any]:
    """An `operator_inputs` entry for a server `Input` received in `phase`."""
    return {**item.message.to_dict(), "phase": phase, "client": item.client, "t_sim": round(float(t_sim), 4),
            "latency_s": round(item.wall_s - asked_s, 4)}


def _robot_colours() -> dict[str, str]:
    """The robots' paint (CSS colours), so the page can say which robot is the person's."""
    from sitrobot.world.robot import ROBOT_PAINTS

    def css(rgba) -> str:
        return "#" + "".join(f"{round(255 * c):02x}" for c in rgba[:3])

    paint = dict(zip(ROLES, ROBOT_PAINTS, strict=False))  # the scene paints its robots in role order
    return {"yours": css(paint[OPERATOR]), "autonomous": css(paint[ROBOT])}


class WebOperator:
    """The person at the console, for one trial. console: the run's `Console`; mode: "web" or "web-drive"."""

    def __init__(self, console: Any, mode: str):
        if mode not in MODES:
            raise UsageError(f"unknown console mode {mode!r}; known: {', '.join(MODES)}")
        self.console = console
        self.mode = mode
        self.inputs: list[dict[str, Any]] = []
        self.phase = "waiting"
        self.decided_by: str | None = None  # "person" or "timeout"
        self.decision_latency_s: float | None = None
        self._matrix: Any = None
        self._situation: dict[str, Any] = {}
        self._asked_s = time.monotonic()
        self._last_input_s = self._asked_s
        self._linear = self._angular = 0.0
        self._skills: list[str] = []
        self._teleop: Any = None
        self._published_s = -1.0
        self._action: str | None = None
        self._robot_action: str | None = None
        self.started_s: float | None = None  # time.monotonic() when the robots began to move [s]

    # -- the decision ----------------------------------------------------------------------------
    def decide(self, physics: Any, matrix: Any, situation: dict[str, Any] | None = None) -> str | None:
        """Ask the person for the teleoperated robot's action; None after the timeout (max_own acts).

        matrix: the Figure 1 `OutcomeMatrix` (robot = rows; the person sees `matrix.human`).
        situation: what the page shows beside it (condition, victims, hazards)."""
        console = self.console
        self._matrix = matrix
        self._situation = dict(situation or {})
        self.phase = "decide"
        self._asked_s = time.monotonic()
        console.message = "choose your robot's action"
        self._publish(physics, None, force=True)
        console.streamer.capture(physics, force=True)
        while True:
            waited = time.monotonic() - self._asked_s
            if waited >= console.timeout_s:
                self.inputs.append({"type": "timeout", "phase": "decide", "latency_s": round(waited, 4),
                                    "t_sim": round(float(physics.data.time), 4), "then": "max_own"})
                self.decided_by, self.decision_latency_s = "timeout", round(waited, 4)
                console.message = f"no answer in {console.timeout_s:g} s: your robot acts max_own"
                self.phase = "decided"
                return None
            item = console.next_input(min(console.timeout_s - waited, 1.0))
            if item is not None:
                entry = self._record(item, physics)
                if item.message.type == "decide":
                    self._action = item.message.get("action")
                    self.decided_by, self.decision_latency_s = "person", entry["latency_s"]
                    console.message = f"you chose {self._action}"
                    self.phase = "decided"
                    return self._action
                if item.message.type not in _ANY_PHASE:
                    entry["ignored"] = "waiting for the decision"
                console.streamer.capture(physics, only_if_changed=True)  # a new camera
            self._publish(physics, None, force=True)  # the countdown, or what changed

    def _record(self, item: Any, physics: Any) -> dict[str, Any]:
        """Append `item`'s entry to `inputs` and apply what applies in every phase (the camera, a
        controller leaving: nobody at the keys any more, so the robot stops). Returns the entry."""
        entry = input_entry(item, self.phase, self._asked_s, physics.data.time)
        self.inputs.append(entry)
        kind = item.message.type
        if kind == "camera":
            self.console.switch_camera(item.message.get("camera"))
        elif kind == "disconnect" and item.message.get("role") == "control":
            self._linear = self._angular = 0.0
        return entry

    # -- behaviours ------------------------------------------------------------------------------
    def make_behaviours(self, scene: Any, physics: Any, actions: Mapping[str, str]) -> dict[str, Any]:
        """The robots' behaviours; in web-drive mode the teleoperated robot's is `Teleop` (the person).

        When the person did not answer (timeout), the scripted behaviour acts for them."""
        from sitrobot.tasks.cleanup_rescue.task import start_behaviours

        self._robot_action = actions[ROBOT]
        self._action = actions[OPERATOR]
        behaviours = start_behaviours(scene, physics, actions)
        joint = behaviours[ROBOT] is behaviours[OPERATOR]  # one JointCarry under both names
        if self.mode == "web-drive" and joint:
            self.console.message = ("you both chose the same heavy object's action: the robots carry it "
                                    "together, under the pair's controller")
        elif self.mode == "web-drive" and self.decided_by != "person":
            self.console.message += "; the scripted behaviour drives your robot"
        if self.mode == "web-drive" and not joint and self.decided_by == "person":
            from sitrobot.behaviours.carry import CarryBehaviour
            from sitrobot.behaviours.teleop import Teleop

            scripted = behaviours[ROBOT]
            # the person's robot joins the scene's shared context (claims, what is carried), which the
            # task's carrying behaviours hold
            if not isinstance(scripted, CarryBehaviour):
                raise TypeError(f"web-drive needs the robot's behaviour to share its context; got "
                                f"{type(scripted).__name__}")
            self._teleop = Teleop(scripted.context, OPERATOR, actions[OPERATOR], source=self)
            behaviours[OPERATOR] = self._teleop
        return behaviours

    # -- what Teleop reads -----------------------------------------------------------------------
    def command(self) -> tuple[float, float]:
        """(linear, angular) the person holds now, fractions of the top speeds in [-1, 1]."""
        return self._linear, self._angular

    def take_skills(self) -> list[str]:
        """Arm skills and "finish" the person asked for since the last call, oldest first."""
        skills, self._skills = self._skills, []
        return skills

    # -- every control step ----------------------------------------------------------------------
    def capture(self, physics: Any, task: Any) -> None:
        """Read the person's inputs, publish the page's state and a frame, hold to real time."""
        console = self.console
        now_sim = float(physics.data.time)
        if self.phase in ("waiting", "decided"):
            self.phase = "drive" if self._teleop is not None else "run"
            self._asked_s = self._last_input_s = self.started_s = time.monotonic()
            console.pacer.reset()
            if self._teleop is not None:
                console.message = "drive your robot: arrows or WASD, G grasp, P put down, F finish"
        for item in console.drain():
            self._on_input(item, physics)
        if self.phase == "drive" and not self._teleop.done:
            idle = time.monotonic() - self._last_input_s
            if idle >= console.timeout_s:
                self.inputs.append({"type": "timeout", "phase": "drive", "t_sim": round(now_sim, 4),
                                    "latency_s": round(time.monotonic() - self._asked_s, 4),
                                    "idle_s": round(idle, 4), "then": "finish"})
                self._skills.append("finish")
                self._linear = self._angular = 0.0
                console.message = f"no input for {console.timeout_s:g} s: your robot stops"
        console.streamer.capture(physics)
        self._publish(physics, task)
        console.pacer.wait(now_sim)

    def _on_input(self, item: Any, physics: Any) -> None:
        entry = self._record(item, physics)
        kind = item.message.type
        if kind in _ANY_PHASE:
            return
        if self.phase != "drive":
            entry["ignored"] = ("the decision is made" if kind == "decide"
                                else "the scripted behaviour drives your robot")
        elif self._teleop.done:
            entry["ignored"] = "you have finished"
        elif kind == "drive":
            self._last_input_s = item.wall_s
            self._linear, self._angular = item.message.get("linear"), item.message.get("angular")
        elif kind in ("grasp", "place", "finish"):
            self._last_input_s = item.wall_s
            self._skills.append(kind)
        else:
            entry["ignored"] = f"{kind} does not apply while driving"

    # -- the page --------------------------------------------------------------------------------
    def _publish(self, physics: Any, task: Any, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._published_s < STATE_PERIOD_S:
            return
        self._published_s = now
        console = self.console
        state: dict[str, Any] = {
            "phase": self.phase, "mode": self.mode, "trial": console.trial_label,
            "situation": self._situation, "camera": console.streamer.camera, "message": console.message,
            "operator_action": self._action if self.phase not in ("decide",) else None,
            "robot_action": self._robot_action, "overlay": None,
            "t_sim": round(float(physics.data.time), 3),  # simulated time [s]
        }
        state["robots"] = _robot_colours()
        if self._matrix is not None:
            state["matrix"] = {"robot_actions": list(self._matrix.robot_actions),
                               "human_actions": list(self._matrix.human_actions),
                               "human": [[float(v) for v in row] for row in self._matrix.human]}
        if self.phase == "decide":
            state["remaining_s"] = max(0.0, console.timeout_s - (now - self._asked_s))
            state["hud"] = {"condition": self._situation.get("condition"),
                            "V, H": f"{self._situation.get('victims')}, {self._situation.get('hazards')}",
                            "t": f"{physics.data.time:5.1f} s", "waiting for": "your decision"}
        elif task is not None:
            from sitrobot.tasks.cleanup_rescue.trial import overlay_text

            state["hud"] = overlay_text(task, physics)
        if self._teleop is not None:
            state["drive"] = {"status": self._teleop.status, "holding": self._teleop.holding}
            if self.phase == "drive" and self._teleop.done:
                state["phase"] = "run"  # finished driving: watch the rest
        console.server.publish_state(state)

    # -- the result ------------------------------------------------------------------------------
    def result_fields(self) -> dict[str, Any]:
        """What the trial's result records of the console: ``operator_inputs`` and ``operator_console``."""
        return {
            "operator_inputs": list(self.inputs),
            "operator_console": {
                "mode": self.mode, "timeout_s": self.console.timeout_s, "decided_by": self.decided_by,
                "decision_latency_s": self.decision_latency_s, "speed": self.console.pacer.speed,
                "teleop": self._teleop.drive_summary() if self._teleop is not None else None,
            },
        }
