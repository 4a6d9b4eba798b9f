"""SituationWrapper: a dm_env wrapper that lets SituationControllers act in any dm_control environment.

Works on `dm_control.suite` environments and on composer environments alike, single- or multi-agent
(composer tasks whose action spec is a list, one spec per agent). The wrapped task is not changed or
subclassed: each control step the wrapper asks each controller for its agent's action (the controller
decides when its period has passed), steps the environment, and adds the decision in force on the new
state to the observation (`sitrobot.plugin.encoding`), so an agent or a logger sees location, area,
transformation and chosen action at every step.

Multi-agent observations come in two layouts, told apart by the environment's observation spec:

* per agent (a list of dicts, one per agent, as soccer's task returns): agent k's controller reads
  ``observation[k]`` and its decision is added to that dict as ``situation_location`` ...;
* flat (one dict for everyone, composer's default): every controller reads the whole dict and agent k's
  decision is added to it with the agent's index in the name: ``situation_<k>_location``,
  ``situation_<k>_area``, ``situation_<k>_transformation``, ``situation_<k>_action``.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Mapping, Sequence
from typing import Any

import dm_env

from sitrobot.errors import UsageError

from .controller import SituationController
from .encoding import decision_arrays, decision_specs


def _is_multi(spec: Any) -> bool:
    return isinstance(spec, (list, tuple))


class SituationWrapper(dm_env.Environment):
    """Wraps `env`; `controllers` drive its agents.

    Args:
        env: a dm_control environment (suite `control.Environment` or `composer.Environment`).
        controllers: one SituationController for a single-agent environment, or a dict
            agent index -> SituationController for a multi-agent one (action spec a list).
        prefix: the observation entries' name prefix (``<prefix>_location`` ..., or in a flat multi-agent
            observation ``<prefix>_<agent>_location`` ...).

    `step(action)`: for a single-agent environment call ``step()`` (the controller chooses the whole
    action); for a multi-agent one pass the list of all agents' actions, with anything (e.g. None) in
    the slots the controllers fill, or ``step()`` when every agent has a controller.

    `reset()` also runs every controller's behaviours once on the first state and checks their actions
    against the agent's action spec (`SituationController.check_behaviours`), so a broken behaviour
    fails at once even if situation analysis would never choose it.
    """

    def __init__(self, env: Any, controllers: SituationController | Mapping[int, SituationController],
                 prefix: str = "situation") -> None:
        self._env = env
        self._prefix = prefix
        spec = env.action_spec()
        if isinstance(controllers, SituationController):
            if _is_multi(spec):
                raise UsageError(f"this environment has {len(spec)} agents (its action spec is a list): "
                                 "give controllers as a dict agent index -> SituationController")
            self._controllers: dict[int | None, SituationController] = {None: controllers}
            controllers.bind_action_spec(spec)
        elif isinstance(controllers, Mapping) and controllers:
            if not _is_multi(spec):
                raise UsageError("this environment has a single agent: give one SituationController, "
                                 "not a dict")
            self._controllers = {}
            for agent, controller in controllers.items():
                if not isinstance(agent, int) or not 0 <= agent < len(spec):
                    raise UsageError(f"agent index {agent!r} is not one of the environment's agents "
                                     f"0..{len(spec) - 1}")
                if not isinstance(controller, SituationController):
                    raise UsageError(f"agent {agent}: expected a SituationController, "
                                     f"got {type(controller).__name__}")
                controller.bind_action_spec(spec[agent])
                self._controllers[agent] = controller
        else:
            raise UsageError("controllers must be a SituationController or a non-empty dict "
                             f"agent index -> SituationController, got {type(controllers).__name__}")
        self._n_agents = len(spec) if _is_multi(spec) else None
        self._flat = self._n_agents is None or not _is_multi(env.observation_spec())
        observed = env.observation_spec()
        if not self._flat and len(observed) != self._n_agents:
            raise UsageError(f"this environment has {self._n_agents} agents but its observation is a list of "
                             f"{len(observed)}; expected one observation per agent, or one dict")
        # the entries' prefix per agent: the agent's index is in the name when all share one dict
        self._prefixes = {agent: prefix if (agent is None or not self._flat) else f"{prefix}_{agent}"
                          for agent in self._controllers}
        self._refuse_clashes(observed)
        self._last: dm_env.TimeStep | None = None  # as returned, with the decision entries
        self._raw: dm_env.TimeStep | None = None  # as the environment returned it
        self._encoded: dict[int | None, tuple[Any, dict[str, Any]]] = {}

    def _refuse_clashes(self, spec: Any) -> None:
        """A decision entry must not hide one of the environment's own observations."""
        for agent in self._controllers:
            own = spec if self._flat else spec[agent]
            clash = sorted(set(decision_specs(self._prefixes[agent])) & set(own))
            if clash:
                raise UsageError(f"the environment's observation already has {', '.join(clash)}: choose "
                                 "another prefix= for the decision entries")

    @property
    def layout(self) -> str:
        """How decisions appear: "single" (one agent), "per_agent" (one dict each) or "flat" (one dict)."""
        if self._n_agents is None:
            return "single"
        return "flat" if self._flat else "per_agent"

    def observation_keys(self, agent: int | None = None) -> tuple[str, ...]:
        """The names of `agent`'s decision entries (None for a single-agent environment)."""
        if agent not in self._controllers:
            raise UsageError(f"agent {agent!r} has no controller; agents with one: "
                             f"{', '.join(map(str, self._controllers))}")
        return tuple(decision_specs(self._prefixes[agent]))

    # -- dm_env.Environment ------------------------------------------------------------------------
    def reset(self) -> dm_env.TimeStep:
        for controller in self._controllers.values():
            controller.reset()
        timestep = self._env.reset()
        physics = self._env.physics
        for agent, controller in self._controllers.items():
            controller.check_behaviours(self._state(controller, agent, physics, timestep))
        return self._annotate(timestep)

    def step(self, action: Any = None) -> dm_env.TimeStep:
        if self._last is None or self._last.last():
            return self.reset()  # dm_env semantics: stepping after LAST starts a new episode
        physics = self._env.physics
        time_s = float(physics.time())
        actions = self._joint_action(action)
        for agent, controller in self._controllers.items():
            # behaviours read what the situation function read: the environment's own observation
            own = controller.act(time_s, self._state(controller, agent, physics, self._raw))
            if agent is None:
                actions = own
            else:
                actions[agent] = own
        return self._annotate(self._env.step(actions))

    def _joint_action(self, action: Any) -> Any:
        if self._n_agents is None:
            if action is not None:
                raise UsageError("the SituationController chooses this environment's action: "
                                 "call step() without an action")
            return None
        if action is None:
            free = sorted(set(range(self._n_agents)) - set(self._controllers))
            if free:
                raise UsageError(f"agents {free} have no controller: pass step(actions) with their actions")
            return [None] * self._n_agents
        if not isinstance(action, Sequence) or len(action) != self._n_agents:
            raise UsageError(f"step() needs a list of {self._n_agents} actions, one per agent "
                             "(any value in the slots a controller fills)")
        return list(action)

    def _state(self, controller: SituationController, agent: int | None, physics: Any,
               timestep: dm_env.TimeStep) -> Any:
        if controller.reads == "physics":
            return physics
        return timestep.observation if self._flat else timestep.observation[agent]

    def _annotate(self, timestep: dm_env.TimeStep) -> dm_env.TimeStep:
        """Decide on the new state where due and add each agent's decision to the observation."""
        time_s = float(self._env.physics.time())
        observation = timestep.observation
        if self._flat:
            observation = OrderedDict(observation)
            for agent in self._controllers:
                observation.update(self._entries(agent, time_s, timestep))
        else:
            observation = list(observation)
            for agent in self._controllers:
                assert agent is not None  # several agents: the controllers are keyed by agent index
                entry = OrderedDict(observation[agent])
                entry.update(self._entries(agent, time_s, timestep))
                observation[agent] = entry
        self._raw = timestep
        self._last = timestep._replace(observation=observation)
        return self._last

    def _entries(self, agent: int | None, time_s: float, timestep: dm_env.TimeStep) -> dict[str, Any]:
        """The decision entries of one agent; encoded once per decision (they change only then)."""
        controller = self._controllers[agent]
        record = controller.decision(time_s, self._state(controller, agent, self._env.physics, timestep))
        cached = self._encoded.get(agent)
        if cached is None or cached[0] is not record:
            cached = (record, decision_arrays(record, controller.mapping, self._prefixes[agent]))
            self._encoded[agent] = cached
        location = f"{self._prefixes[agent]}_location"
        return {**cached[1], location: cached[1][location].copy()}  # the agent may write to its arrays

    def observation_spec(self) -> Any:
        spec = self._env.observation_spec()
        if self._flat:
            spec = OrderedDict(spec)
            for agent in self._controllers:
                spec.update(decision_specs(self._prefixes[agent]))
            return spec
        spec = [OrderedDict(s) for s in spec]
        for agent in self._controllers:
            assert agent is not None
            spec[agent].update(decision_specs(self._prefixes[agent]))
        return spec

    def action_spec(self) -> Any:
        return self._env.action_spec()

    def reward_spec(self) -> Any:
        return self._env.reward_spec()

    def discount_spec(self) -> Any:
        return self._env.discount_spec()

    def close(self) -> None:
        self._env.close()

    @property
    def controllers(self) -> dict[int | None, SituationController]:
        """agent index (None for a single-agent environment) -> its controller."""
        return dict(self._controllers)

    def __getattr__(self, name: str) -> Any:
        # physics, task, control_timestep ... of the wrapped environment
        if name == "_env":  # not set yet (e.g. during unpickling): no endless recursion
            raise AttributeError(name)
        return getattr(self._env, name)
