"""`Console`: the server, the frame streamer and the clock of a run of console trials.

One `Console` serves a whole run (one trial, an experiment, a participant's study): the page stays open
between trials. Per trial it hands out a `WebOperator` (`console.operator(mode)`); between trials it
shows a page and waits for the person (`between`); at the end it shows what happened (`show_result`).

`ConsoleTrial` is the trial function the experiment runner calls, `(config, seed, recorder=None) ->
result`, for runs with a person: the page between trials, then `run_trial` with this console's
operator. Everything runs in the calling process (one person, one trial at a time: jobs = 1).
"""

from __future__ import annotations

import queue
import sys
import time
from collections.abc import Callable
from typing import Any, TextIO

from sitrobot.console.server import DEFAULT_HOST, DEFAULT_PORT, ConsoleServer, Input
from sitrobot.console.stream import DEFAULT_FPS, FrameStreamer
from sitrobot.errors import UsageError

DEFAULT_TIMEOUT_S = 120.0  # [s] of wall-clock time the console waits for the person at each question
POLL_S = 0.05  # [s] how often a wait looks at the inputs (and renders a changed camera)


def check_timeout(value: Any, what: str = "--operator-timeout") -> float:
    """A positive, finite number of seconds; UsageError naming `what` otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 < value < float("inf"):
        raise UsageError(f"{what} must be a positive number of seconds, got {value!r}")
    return float(value)


def check_speed(value: Any, what: str = "--speed") -> float:
    """Simulated seconds per wall second: a finite number >= 0 (0: as fast as the machine runs)."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 <= value < float("inf"):
        raise UsageError(f"{what} must be a number >= 0 (1: real time, 0: unpaced), got {value!r}")
    return float(value)


class Pacer:
    """Holds simulated time to wall-clock time: `speed` simulated seconds per wall second (0: unpaced).

    A machine too slow to keep up runs as fast as it can and, more than `slack_s` behind, re-anchors
    (so it never rushes to catch up)."""

    def __init__(self, speed: float = 1.0, slack_s: float = 0.25):
        self.speed = check_speed(speed)
        self.slack_s = slack_s
        self._anchor: tuple[float, float] | None = None  # (simulated [s], monotonic [s])

    def reset(self) -> None:
        """Forget the anchor (after a pause: the next `wait` anchors afresh)."""
        self._anchor = None

    def wait(self, sim_time: float) -> None:
        """Sleep until the wall clock reaches simulated time `sim_time` [s]."""
        if not self.speed:
            return
        now = time.monotonic()
        if self._anchor is None:
            self._anchor = (sim_time, now)
            return
        due = self._anchor[1] + (sim_time - self._anchor[0]) / self.speed
        if due > now:
            time.sleep(due - now)
        elif now - due > self.slack_s:
            self._anchor = (sim_time, now)


class Console:
    """The operator's console for a run of trials; a context manager (starts and stops the server).

    host, port, token: see `ConsoleServer`. timeout_s: wall-clock seconds the console waits for the
    person at each question (the decision, each input while driving, the page between trials).
    speed: simulated seconds per wall second (1: real time). fps, width, height: the stream (see
    `FrameStreamer`). announce: where the page's address is printed (standard error by default).
    """

    def __init__(self, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT,
                 timeout_s: float = DEFAULT_TIMEOUT_S, speed: float = 1.0, fps: float = DEFAULT_FPS,
                 width: int = 640, height: int = 480, token: str | None = None,
                 announce: TextIO | None = None):
        self.timeout_s = check_timeout(timeout_s)
        self.server = ConsoleServer(host, port, token)
        self.streamer = FrameStreamer(self.server, width, height, fps)
        self.pacer = Pacer(speed)
        self._announce = announce
        self.trial_label = ""
        self.message = ""
        self.last_outcome = ""  # what the last trial came to, in words (shown on the next page)
        self._held: list[Input] = []  # inputs read by a wait that belong to whoever reads next

    # -- lifecycle -------------------------------------------------------------------------------
    def __enter__(self) -> Console:
        self.server.start()
        out = self._announce or sys.stderr
        needs = " (the token in it is required)" if self.server.token else ""
        print(f"sitrobot console: open {self.server.url} in a browser{needs}; it waits "
              f"{self.timeout_s:g} s for each answer", file=out, flush=True)
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self.streamer.close()
        self.server.stop()

    @property
    def url(self) -> str:
        return self.server.url

    # -- trials ----------------------------------------------------------------------------------
    def operator(self, mode: str, label: str = ""):
        """A `WebOperator` for one trial in `mode` ("web" or "web-drive")."""
        from sitrobot.console.operator import WebOperator

        self.trial_label = label
        return WebOperator(self, mode)

    def drain(self) -> list[Input]:
        """Every input that has arrived (held ones first), without waiting."""
        items, self._held = self._held, []
        while True:
            try:
                items.append(self.server.inputs.get_nowait())
            except queue.Empty:
                return items

    def next_input(self, timeout_s: float) -> Input | None:
        """The next input, waiting at most `timeout_s` [s]; None if none came."""
        if self._held:
            return self._held.pop(0)
        try:
            return self.server.inputs.get(timeout=max(0.0, timeout_s))
        except queue.Empty:
            return None

    def switch_camera(self, camera: str) -> None:
        self.streamer.select(camera)

    def between(self, title: str, text: str, button: str = "Start the next trial") -> list[dict[str, Any]]:
        """Show a page between trials and wait for the person's "next" (or the timeout).

        Returns what the person did meanwhile, as `operator_inputs` entries (latency from the page)."""
        from sitrobot.console.operator import input_entry

        asked = time.monotonic()
        record: list[dict[str, Any]] = []
        overlay = {"title": title, "text": text, "button": button}

        def publish() -> None:
            remaining = self.timeout_s - (time.monotonic() - asked)
            self.server.publish_state({"phase": "between", "trial": self.trial_label, "overlay": overlay,
                                       "camera": self.streamer.camera, "remaining_s": remaining,
                                       "message": self.message})

        publish()
        while True:
            left = self.timeout_s - (time.monotonic() - asked)
            if left <= 0:
                record.append({"type": "timeout", "phase": "between", "latency_s": round(self.timeout_s, 3),
                               "t_sim": 0.0})
                return record
            item = self.next_input(min(left, 1.0))
            if item is None:
                continue
            kind = item.message.type
            entry = input_entry(item, "between", asked, 0.0)
            if kind == "camera":
                self.switch_camera(item.message.get("camera"))
                publish()
            elif kind == "next":
                record.append(entry)
                return record
            elif kind not in ("connect", "disconnect"):
                entry["ignored"] = "between trials"
            record.append(entry)
            if kind == "connect":
                publish()

    def show_result(self, result: dict[str, Any], final: bool = False) -> None:
        """Show a finished trial's outcome on the page."""
        outcome = result.get("outcome") or {}
        text = (f"You chose {result.get('operator_action')}, the autonomous robot chose "
                f"{result.get('robot_action')}. Delivered: {result.get('delivered', {}).get('victims', 0)} "
                f"victims, {result.get('delivered', {}).get('hazards', 0)} hazards. Your outcome "
                f"{outcome.get('operator', 0):g}, the robot's {outcome.get('robot', 0):g}.")
        self.last_outcome = text
        title = "The study is over: thank you" if final else "Trial over"
        self.server.publish_state({"phase": "done", "trial": self.trial_label, "camera": self.streamer.camera,
                                   "overlay": {"title": title, "text": text, "button": ""},
                                   "message": f"trial over: {result.get('status')}"})


class ConsoleTrial:
    """The experiment runner's trial function for console runs: the page between trials, then the trial.

    console: the run's `Console`. total: how many trials the run holds; first: the number of the first
    one this call runs (a resumed run starts later), both for the page's "trial k of n". label:
    (config, seed) -> the page's name for a trial ("" for none). intro: also show the page before the
    first trial (a study's welcome). trial_fn: `run_trial`-like, taking ``operator=``.
    """

    def __init__(self, console: Console, total: int, first: int = 1,
                 label: Callable[[Any, Any], str] | None = None, intro: str = "",
                 trial_fn: Callable[..., dict[str, Any]] | None = None):
        self.console = console
        self.total = total
        self.first = first
        self.label = label or (lambda config, seed: f"{config.condition}-{config.strategy}")
        self.intro = intro
        self.count = first - 1
        self._trial_fn = trial_fn

    def __call__(self, config: Any, seed: Any, recorder: Any = None) -> dict[str, Any]:
        from sitrobot.tasks.cleanup_rescue.trial import run_trial

        self.count += 1
        name = self.label(config, seed)
        label = f"trial {self.count} of {self.total}" + (f": {name}" if name else "")
        before: list[dict[str, Any]] = []
        opening = self.count == self.first
        if not opening or self.intro:
            self.console.trial_label = label
            title = self.intro if opening and self.intro else f"Next: trial {self.count} of {self.total}"
            text = ("When you are ready, start the trial. You will see the scene, your outcomes and the "
                    f"question; you have {self.console.timeout_s:g} s for each answer.")
            if not opening and self.console.last_outcome:
                text = f"Last trial: {self.console.last_outcome} {text}"
            before = self.console.between(title, text, "Start the trial")
        operator = self.console.operator(config.operator, label)
        operator.inputs.extend(before)
        result = (self._trial_fn or run_trial)(config, seed, recorder, operator=operator)
        self.console.show_result(result, final=self.count == self.total)
        return result
