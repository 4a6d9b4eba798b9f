"""One episode of the physical cleanup-and-rescue task driven round by round from outside.

The task's chooser is an `ExternalChooser`: at each round's decision point the composer task waits
(`CleanupRescue.awaiting`); `RoundEpisode.play` submits the actions, resumes the task and steps the
physics (the behaviours run as in any trial, one control step of 50 ms per environment step) until the
next decision point or the end of the episode, and returns the round's record. What the reinforcement-
learning interfaces (`parallel`, `single`) observe is made here once, for both.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from sitrobot.interaction.choosers import ExternalChooser
from sitrobot.interaction.operators import OperatorContext, make_operator
from sitrobot.situation import ACTIONS, figure1
from sitrobot.tasks.cleanup_rescue.domain import OPERATOR, ROBOT
from sitrobot.tasks.cleanup_rescue.trial_config import MAX_PER_KIND, TrialConfig

# the agents are the task's roles: "robot" (the autonomous robot) and "operator" (the teleoperated one)
ROBOT_AGENT, OPERATOR_AGENT = ROBOT, OPERATOR
OBS_SIZE = 7  # victims, hazards, the agent's own 2x2 outcomes (row-major, its own action = row), rounds left
OUTCOME_HIGH = float(MAX_PER_KIND)  # the largest Figure 1 cell: H or V


def observation_high(rounds: int) -> np.ndarray:
    """Upper bounds of an observation: counts and outcomes up to MAX_PER_KIND, rounds left up to `rounds`."""
    return np.array([MAX_PER_KIND, MAX_PER_KIND, *[OUTCOME_HIGH] * 4, rounds], dtype=np.float32)


@dataclass(frozen=True)
class EnvConfig:
    """A short episode for learning and API tests.

    condition: "independent" (light objects, one robot each) or "dependent" (heavy, carried together).
    victims, hazards: inclusive ranges spawned per episode (drawn from the episode's seed).
    rounds: decisions per episode at most (fewer when the disaster area is empty earlier).
    time_limit_s: simulated time per round [s]; the episode is truncated at rounds x time_limit_s.
    perception: "state" or "camera" (how the counts are perceived).
    """

    condition: str = "independent"
    victims: tuple[int, int] = (1, 2)
    hazards: tuple[int, int] = (1, 2)
    rounds: int = 2
    time_limit_s: float = 180.0
    perception: str = "state"

    def trial_config(self, operator: str = "max_own") -> TrialConfig:
        return TrialConfig(condition=self.condition, operator=operator, victims=self.victims,
                           hazards=self.hazards, rounds=self.rounds, time_limit_s=self.time_limit_s,
                           perception=self.perception)


class RoundEpisode:
    """The composer environment of one episode, stopped at each round's decision point.

    operator: an operator spec that chooses the teleoperated robot's action itself (seeded by the
        episode), or None when an agent submits it.
    """

    def __init__(self, config: EnvConfig, seed: np.random.SeedSequence, operator: str | None = None):
        from sitrobot.tasks.cleanup_rescue.trial import child_seed, make_environment

        self.config = config
        trial_config = config.trial_config(operator or "max_own")
        scripted = None
        if operator is not None:
            scripted = make_operator(operator, OperatorContext(seed=child_seed(seed, 2)))
        self.chooser = ExternalChooser(scripted)
        self.env, self.task = make_environment(trial_config, seed, chooser=self.chooser)
        self.env.reset()
        self.truncated = False
        self.reason = ""

    @property
    def physics(self):
        return self.env.physics

    @property
    def over(self) -> bool:
        return self.truncated or self.task.awaiting is None

    @property
    def terminated(self) -> bool:
        """Over by the task's own end: the rounds were played or the area is empty."""
        return self.over and not self.truncated

    def play(self, robot_action: str, operator_action: str | None = None) -> dict[str, Any]:
        """Run one round with these actions; the round's record (outcomes, deliveries, failures)."""
        from dm_control.rl.control import PhysicsError

        number = self.task.awaiting.round
        self.chooser.submit(robot_action, operator_action)
        self.task.resume(self.physics)
        try:
            while True:
                timestep = self.env.step(np.zeros(0))
                if timestep.last() or self.task.awaiting is not None:
                    break
        except PhysicsError as error:
            self.truncated, self.reason = True, f"unstable simulation: {error}"
        state = self.task.episode.rounds[number - 1]
        if state.record is None:  # the simulation failed mid-round
            from sitrobot.interaction.record import round_record

            state.record = round_record(self.task, self.physics, state)
        if self.task.episode.ended == "time limit":
            self.truncated, self.reason = True, "time limit"
        return state.record

    def counts(self) -> tuple[int, int]:
        """(victims, hazards) as perceived at the waiting decision point, or now once the episode is over."""
        view = self.task.awaiting
        if view is not None:
            return view.victims, view.hazards
        from sitrobot.tasks.cleanup_rescue.perception import perceive

        perceived = perceive(self.physics, self.task.scene, self.config.perception)
        return perceived["victim"], perceived["hazard"]

    def rounds_left(self) -> int:
        if self.over:
            return 0
        return self.config.rounds - self.task.awaiting.round + 1

    def observation(self, agent: str) -> np.ndarray:
        """[V, H, own outcomes (2x2, row-major, the agent's own action = row), rounds left], float32."""
        victims, hazards = self.counts()
        matrix = figure1(self.config.condition, victims=victims, hazards=hazards)
        own = matrix.robot if agent == ROBOT_AGENT else matrix.swapped().robot
        values = [victims, hazards, *np.asarray(own, dtype=np.float64).ravel(), self.rounds_left()]
        return np.array(values, dtype=np.float32)

    def info(self) -> dict[str, Any]:
        """Plain data about the episode so far (a fresh dictionary each call)."""
        out: dict[str, Any] = {"round": len(self.task.episode.rounds), "ended": self.task.episode.ended,
                               "sim_time_s": float(self.physics.data.time)}
        if self.reason:
            out["reason"] = self.reason
        return out


def action_name(action: Any) -> str:
    """"cleanup" for 0, "rescue" for 1 (a Discrete(2) action, numpy integers included)."""
    index = int(action)
    if index not in (0, 1):
        raise ValueError(f"an action must be 0 (cleanup) or 1 (rescue), got {action!r}")
    return ACTIONS[index]


class OverheadView:
    """An episode's overhead camera as rgb_array frames: opened at the first frame, reused, closed with
    `close()` (a new episode needs a new view: its physics is another)."""

    def __init__(self, width: int = 640, height: int = 480):
        self.width, self.height = width, height  # [px]
        self._camera: Any = None

    def frame(self, episode: RoundEpisode | None) -> np.ndarray:
        """(height, width, 3) uint8: the overhead camera's frame, black before the first reset."""
        from sitrobot.render.cameras import CameraView

        if episode is None:
            return np.zeros((self.height, self.width, 3), dtype=np.uint8)
        if self._camera is None:
            self._camera = CameraView(episode.physics, "overhead", self.width, self.height)
        return np.array(self._camera.render(), copy=True)

    def close(self) -> None:
        if self._camera is not None:
            self._camera.close()
            self._camera = None
