"""`CleanupRescueEnv`: the autonomous robot alone, as a Gymnasium environment, against a scripted operator.

One step is one round of the physical task (see `sitrobot.envs.parallel`): the agent chooses cleanup
(0) or rescue (1); the operator acts by its type (`sitrobot.interaction.operators`: any of the nine
transformations, random or a switch); both robots' behaviours execute physically; the reward is the
autonomous robot's outcome of the round. Registered as ``sitrobot/CleanupRescue-v0``.

    >>> env = CleanupRescueEnv(operator="max_joint")
    >>> observation, info = env.reset(seed=0)
    >>> observation.shape, env.action_space.n
    ((7,), 2)
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sitrobot.envs.core import (
    OBS_SIZE,
    ROBOT_AGENT,
    EnvConfig,
    OverheadView,
    RoundEpisode,
    action_name,
    observation_high,
)
from sitrobot.errors import UsageError
from sitrobot.interaction.operators import check_operator, is_interactive


class CleanupRescueEnv(gym.Env):
    """The autonomous robot against a scripted operator type (module docstring).

    operator: the operator's type (default max_own, the paper's static human); not "prompt".
    condition, victims, hazards, rounds, time_limit_s, perception: the episode (`EnvConfig`).
    render_mode: None or "rgb_array" (the overhead camera, 640 x 480).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 1}

    def __init__(self, operator: str = "max_own", condition: str = "independent",
                 victims: tuple[int, int] = (1, 2), hazards: tuple[int, int] = (1, 2), rounds: int = 2,
                 time_limit_s: float = 180.0, perception: str = "state", render_mode: str | None = None):
        check_operator(operator)
        if is_interactive(operator):
            raise UsageError(f"operator {operator!r} needs a person; this environment's operator is scripted")
        self.operator = operator
        self.config = EnvConfig(condition, (victims[0], victims[1]), (hazards[0], hazards[1]), rounds,
                                time_limit_s, perception)
        self.config.trial_config(operator)  # refuse a bad configuration now
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"unknown render_mode {render_mode!r}; known: rgb_array")
        self.render_mode = render_mode
        self.observation_space = spaces.Box(np.zeros(OBS_SIZE, np.float32), observation_high(rounds),
                                            dtype=np.float32)
        self.action_space = spaces.Discrete(2)
        self._episode: RoundEpisode | None = None
        self._view = OverheadView()

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """A new episode: scene and operator draws from the environment's generator (seeded by `seed`)."""
        super().reset(seed=seed)
        del options
        entropy = int(self.np_random.integers(2**63))
        self._view.close()
        self._episode = RoundEpisode(self.config, np.random.SeedSequence(entropy), operator=self.operator)
        return self._episode.observation(ROBOT_AGENT), dict(self._episode.info(), seed=entropy)

    def step(self, action):
        if self._episode is None or self._episode.over:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        record = self._episode.play(action_name(action))
        info = dict(self._episode.info(), operator_action=record["operator_action"],
                    operator_outcome=float(record["outcome"]["operator"]),
                    delivered=dict(record["delivered"]), failure=record["failures"]["robot"])
        return (self._episode.observation(ROBOT_AGENT), float(record["outcome"]["robot"]),
                bool(self._episode.terminated), bool(self._episode.truncated), info)

    def render(self):
        if self.render_mode is None:
            return None
        return self._view.frame(self._episode)

    def close(self) -> None:
        self._view.close()
        self._episode = None
