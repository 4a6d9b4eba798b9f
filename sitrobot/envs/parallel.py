"""`CleanupRescueParallelEnv`: the physical cleanup-and-rescue task as a PettingZoo ParallelEnv.

Both robots are agents: "robot" (the autonomous robot) and "operator" (the teleoperated robot). A step
is one round: at the round's decision point each agent chooses cleanup (0) or rescue (1); the
behaviours then execute physically (MuJoCo, pick-carry-drop-return, a joint carry when both chose the
same heavy category) until both robots are back at staging; each agent's reward is its outcome of the
round (its Figure 1 cell when the object it
carried lies in the right zone, else 0). Observations: the perceived victims and hazards, the agent's
own outcome matrix (its own action = row) and the rounds left. The episode terminates after the last
round or when the disaster area is empty, and is truncated at the simulated time limit.

    >>> env = CleanupRescueParallelEnv()
    >>> observations, infos = env.reset(seed=0)
    >>> observations["robot"].shape, env.action_space("operator").n
    ((7,), 2)
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from sitrobot.envs.core import (
    OBS_SIZE,
    OPERATOR_AGENT,
    ROBOT_AGENT,
    EnvConfig,
    OverheadView,
    RoundEpisode,
    action_name,
    observation_high,
)


class CleanupRescueParallelEnv(ParallelEnv):
    """Both robots as agents choosing once per round (module docstring).

    condition, victims, hazards, rounds, time_limit_s, perception: the episode (`EnvConfig`); the
        defaults keep episodes short: light objects, one or two of each, two rounds.
    render_mode: None or "rgb_array" (the overhead camera, 640 x 480).
    """

    metadata: dict[str, Any] = {"name": "sitrobot_cleanup_rescue_v0", "render_modes": ["rgb_array"],
                                "is_parallelizable": True}

    def __init__(self, condition: str = "independent", victims: tuple[int, int] = (1, 2),
                 hazards: tuple[int, int] = (1, 2), rounds: int = 2, time_limit_s: float = 180.0,
                 perception: str = "state", render_mode: str | None = None):
        self.config = EnvConfig(condition, (victims[0], victims[1]), (hazards[0], hazards[1]), rounds,
                                time_limit_s, perception)
        self.config.trial_config()  # refuse a bad configuration now, not at the first reset
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"unknown render_mode {render_mode!r}; known: rgb_array")
        self.render_mode = render_mode
        self.possible_agents = [ROBOT_AGENT, OPERATOR_AGENT]
        self.agents: list[str] = []
        self._episode: RoundEpisode | None = None
        self._rng: np.random.Generator | None = None
        self._view = OverheadView()
        high = observation_high(rounds)
        self._observation_space = spaces.Box(np.zeros(OBS_SIZE, np.float32), high, dtype=np.float32)
        self._action_space = spaces.Discrete(2)

    # one space object shared by both agents, the same at every call (PettingZoo's API test checks it)
    def observation_space(self, agent: str) -> spaces.Box:
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._action_space

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        """A new episode: its scene from `seed` (or, without one, from the generator of the last seed)."""
        del options
        if seed is not None or self._rng is None:
            self._rng = np.random.default_rng(seed)
        entropy = int(self._rng.integers(2**63))
        self._view.close()
        self._episode = RoundEpisode(self.config, np.random.SeedSequence(entropy))
        self.agents = list(self.possible_agents)
        info = self._episode.info()
        return ({a: self._episode.observation(a) for a in self.agents},
                {a: dict(info, seed=entropy) for a in self.agents})

    def step(self, actions: dict[str, Any]):
        """One round: both agents' actions (0 cleanup, 1 rescue) run physically until the next decision."""
        if self._episode is None or not self.agents:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"actions missing for {missing}; each live agent chooses every round")
        record = self._episode.play(action_name(actions[ROBOT_AGENT]), action_name(actions[OPERATOR_AGENT]))
        rewards = {ROBOT_AGENT: float(record["outcome"]["robot"]),
                   OPERATOR_AGENT: float(record["outcome"]["operator"])}
        terminated, truncated = self._episode.terminated, self._episode.truncated
        observations = {a: self._episode.observation(a) for a in self.agents}
        info = self._episode.info()
        infos = {a: dict(info, delivered=dict(record["delivered"]),
                         failure=record["failures"]["robot" if a == ROBOT_AGENT else "operator"])
                 for a in self.agents}
        terminations = dict.fromkeys(self.agents, terminated)
        truncations = dict.fromkeys(self.agents, truncated)
        if terminated or truncated:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def render(self):
        """The overhead camera's frame (rgb_array), or None without a render_mode."""
        if self.render_mode is None:
            return None
        return self._view.frame(self._episode)

    def state(self) -> np.ndarray:
        """Both agents' observations side by side (the global state)."""
        if self._episode is None:
            raise RuntimeError("state() before reset()")
        return np.concatenate([self._episode.observation(a) for a in self.possible_agents])

    def close(self) -> None:
        self._view.close()
        self._episode = None
