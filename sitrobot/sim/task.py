"""`CleanupRescue`: the paper's section 4.1 interaction as a dm_control composer Task.

One episode is one interaction:

1. ``initialize_episode`` spawns the victims and hazards at random places in the disaster area (light
   props in the independent condition, heavy ones in the dependent condition) and puts both robots at
   home in the staging area;
2. the autonomous robot perceives V and H (state or camera, `sitrobot.sim.perception`) and chooses its
   action from the Figure 1 matrix through the situation module (`sitrobot.sim.choice`);
3. the teleoperated robot's operator chooses (max_own, or a person at a prompt);
4. both robots execute the chosen behaviours (`sitrobot.sim.behaviours`) physically, one control step
   per environment step; robots that chose the same heavy object carry it together;
5. the episode ends when both behaviours are done (robots back at staging) or at the time limit.

The outcomes come from where the objects physically ended up: a robot receives the matrix cell of the
realised action pair when the object it carried lies in the right zone at the end (victims in triage,
hazards in disposal; for a joint carry, both robots), else 0. The task never does matrix algebra.

The environment's action is empty: the robots are driven by their behaviours, the operator's choice is
made at the start of the episode. The reward of the last step is the autonomous robot's outcome.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TextIO

import numpy as np
from dm_control import composer
from dm_control.composer.observation import observable
from dm_env import specs

from sitrobot.errors import SitrobotError
from sitrobot.sim.arena import zone_of
from sitrobot.sim.choice import Choice, choose
from sitrobot.sim.perception import perceive
from sitrobot.sim.props import Prop
from sitrobot.sim.scene import ROBOT_NAMES, Scene, build_scene
from sitrobot.sim.spawner import DEFAULT_CLEARANCE_M
from sitrobot.sim.trial_config import ACTIONS, TrialConfig

CONTROL_TIMESTEP_S = 0.05  # behaviours run at 20 Hz: 25 physics steps of 2 ms each
GOAL_ZONE = {"victim": "triage", "hazard": "disposal"}  # where each category must arrive
CATEGORY_OF_ACTION = {"rescue": "victim", "cleanup": "hazard"}
# Free space between spawned props [m], tried in turn (the spawner's default first).
SPAWN_CLEARANCES_M = (DEFAULT_CLEARANCE_M, 0.2, 0.12)
ROBOT, OPERATOR = ROBOT_NAMES  # "autonomous" (row chooser), "teleoperated" (column chooser)


@dataclass
class EpisodeState:
    """What one episode decided and did, for the trial's result."""

    clearance_m: float = 0.0  # free space the spawner kept between props [m]
    perceived: dict[str, int] = field(default_factory=dict)
    choice: Choice | None = None
    behaviours: dict[str, Any] = field(default_factory=dict)
    targets: dict[str, Prop | None] = field(default_factory=dict)


class CleanupRescue(composer.Task):
    """One cleanup-and-rescue interaction per episode.

    config: condition, strategy, operator, perception (its victims/hazards ranges are not used here:
        the counts are fixed per task because the props are part of the compiled model).
    victims, hazards: how many props of each category the scene holds.
    make_behaviour: (action, robot name, task, physics, target prop, partner name or None) -> behaviour;
        default `sitrobot.sim.behaviours.make_behaviour`.
    stdin, stdout: where the prompt operator reads and writes (default standard input / error).
    """

    def __init__(
        self,
        config: TrialConfig,
        victims: int,
        hazards: int,
        make_behaviour: Callable[..., Any] | None = None,
        stdin: TextIO | None = None,
        stdout: TextIO | None = None,
        control_timestep: float = CONTROL_TIMESTEP_S,
    ):
        self.config = config
        self.counts = {"victim": int(victims), "hazard": int(hazards)}
        weight = "heavy" if config.condition == "dependent" else "light"
        self.scene: Scene = build_scene({f"victim_{weight}": victims, f"hazard_{weight}": hazards})
        self._make_behaviour = make_behaviour
        self._stdin, self._stdout = stdin, stdout
        self.episode = EpisodeState()
        self._task_observables = {
            "time": observable.Generic(lambda physics: np.array([physics.data.time])),
        }
        for entity_observables in (r.observables for r in self.scene.robots.values()):
            for name in ("base_position", "base_quaternion", "arm_joint_positions", "gripper_opening"):
                getattr(entity_observables, name).enabled = True
        for prop in self.scene.props:
            prop.observables.position.enabled = True
        for obs in self._task_observables.values():
            obs.enabled = True
        physics_timestep = float(self.scene.mjcf_model.option.timestep or 0.002)
        self.set_timesteps(control_timestep=control_timestep, physics_timestep=physics_timestep)

    # -- composer.Task -------------------------------------------------------------------------
    @property
    def root_entity(self):
        return self.scene.arena

    @property
    def task_observables(self):
        return self._task_observables

    def action_spec(self, physics):
        del physics
        return specs.BoundedArray(shape=(0,), dtype=np.float64, minimum=(), maximum=(), name="none")

    def initialize_episode(self, physics, random_state):
        state = EpisodeState()
        state.clearance_m = self._spawn(physics, random_state)
        state.perceived = perceive(physics, self.scene, self.config.perception)
        state.choice = choose(
            self.config.condition, state.perceived["victim"], state.perceived["hazard"], self.config.strategy,
            self.config.operator, self.config.convention, stdin=self._stdin, stdout=self._stdout,
        )
        actions = {ROBOT: state.choice.robot_action, OPERATOR: state.choice.operator_action}
        state.targets = self._assign_targets(physics, actions)
        joint = self.config.condition == "dependent" and actions[ROBOT] == actions[OPERATOR]
        make = self._make_behaviour or _default_behaviour_factory()
        for name, action in actions.items():
            partner = (OPERATOR if name == ROBOT else ROBOT) if joint else None
            state.behaviours[name] = make(action, name, self, physics, state.targets[name], partner)
        self.episode = state

    def before_step(self, physics, action, random_state):
        del action, random_state
        now = float(physics.data.time)
        for behaviour in self.episode.behaviours.values():
            if not behaviour.done:
                behaviour.step(physics, now)

    def should_terminate_episode(self, physics):
        del physics
        return bool(self.episode.behaviours) and all(b.done for b in self.episode.behaviours.values())

    def get_reward(self, physics):
        return float(self.outcomes(physics)[ROBOT]) if self.should_terminate_episode(physics) else 0.0

    def get_discount(self, physics):
        return 0.0 if self.should_terminate_episode(physics) else 1.0

    # -- the interaction -----------------------------------------------------------------------
    def _spawn(self, physics, random_state) -> float:
        """Spawn the props; when they do not fit with the usual clearance (six heavy victims and six
        heavy hazards rarely do), try again with less. Returns the clearance used [m]."""
        for clearance in SPAWN_CLEARANCES_M[:-1]:
            try:
                self.scene.reset(physics, random_state, clearance=clearance)
                return clearance
            except SitrobotError:
                continue
        self.scene.reset(physics, random_state, clearance=SPAWN_CLEARANCES_M[-1])
        return SPAWN_CLEARANCES_M[-1]

    def _assign_targets(self, physics, actions: dict[str, str]) -> dict[str, Prop | None]:
        """Each robot's object: the nearest prop of its action's category to its base.

        Robots with the same action in the dependent condition share one object (a joint carry): the
        one nearest to the pair. In the independent condition they take different objects (the
        autonomous robot chooses first); a robot left without one gets None.
        """
        targets: dict[str, Prop | None] = {}
        taken: set[str] = set()  # prop names (their attachment prefixes)
        joint = self.config.condition == "dependent" and actions[ROBOT] == actions[OPERATOR]
        if joint:
            bases = [self.scene.robots[n].base_pose(physics)[:2] for n in ROBOT_NAMES]
            target = self._nearest(physics, CATEGORY_OF_ACTION[actions[ROBOT]], np.mean(bases, axis=0), taken)
            return {n: target for n in ROBOT_NAMES}
        for name in ROBOT_NAMES:
            base = self.scene.robots[name].base_pose(physics)[:2]
            target = self._nearest(physics, CATEGORY_OF_ACTION[actions[name]], np.asarray(base), taken)
            if target is not None:
                taken.add(prop_name(target))
            targets[name] = target
        return targets

    def _nearest(self, physics, category: str, point: np.ndarray, taken: set[str]) -> Prop | None:
        candidates = [p for p in self.scene.props_of(category) if prop_name(p) not in taken]
        if not candidates:
            return None
        distances = [float(np.linalg.norm(p.position(physics)[:2] - point)) for p in candidates]
        return candidates[int(np.argmin(distances))]

    def delivered(self, physics) -> dict[str, int]:
        """Victims lying in the triage area and hazards in the disposal area, now (zone queries)."""
        return {
            f"{c}s": sum(zone_of(p.position(physics)) == GOAL_ZONE[c] for p in self.scene.props_of(c))
            for c in ("victim", "hazard")
        }

    def arrived(self, physics, name: str) -> bool:
        """Whether the object robot `name` carried lies in its category's goal zone now."""
        target = self.episode.targets.get(name)
        return target is not None and zone_of(target.position(physics)) == GOAL_ZONE[target.category]

    def outcomes(self, physics) -> dict[str, float]:
        """Each robot's outcome: the realised cell if its object arrived in the right zone, else 0."""
        choice = self.episode.choice
        if choice is None:
            return {ROBOT: 0.0, OPERATOR: 0.0}
        robot_cell, operator_cell = choice.cell()
        return {
            ROBOT: robot_cell if self.arrived(physics, ROBOT) else 0.0,
            OPERATOR: operator_cell if self.arrived(physics, OPERATOR) else 0.0,
        }

    def failures(self) -> dict[str, str]:
        """Each robot's behaviour failure reason ("" when none)."""
        out = {}
        for key, name in (("robot", ROBOT), ("operator", OPERATOR)):
            behaviour = self.episode.behaviours.get(name)
            out[key] = "" if behaviour is None else str(getattr(behaviour, "failure_reason", "") or "")
        return out


def prop_name(prop: Prop) -> str:
    """The prop's name in the scene ("victim_heavy_0"...), its attachment prefix."""
    return str(prop.mjcf_model.model)


def _default_behaviour_factory() -> Callable[..., Any]:
    try:
        from sitrobot.sim.behaviours import make_behaviour
    except ImportError:
        return Unavailable
    return make_behaviour


class Unavailable:
    """A robot whose behaviour cannot run in this installation: it stays at home and reports why."""

    state = "unavailable"
    done = True

    def __init__(self, action: str, name: str, task, physics, target, partner) -> None:
        del task, physics, target, partner
        self.failure_reason = f"{name}: no '{action}' behaviour (no sitrobot.sim.behaviours.make_behaviour)"

    def step(self, physics, now_s: float) -> None:
        del physics, now_s


__all__ = ["CleanupRescue", "CONTROL_TIMESTEP_S", "GOAL_ZONE", "ACTIONS"]
