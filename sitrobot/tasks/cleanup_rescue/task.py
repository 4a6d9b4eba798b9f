"""`CleanupRescue`: the paper's section 4.1 interaction as a dm_control composer Task.

One episode is one interaction:

1. ``initialize_episode`` spawns the victims and hazards at random places in the disaster area (light
   props in the independent condition, heavy ones in the dependent condition) and puts both robots at
   home in the staging area;
2. the autonomous robot perceives V and H (state or camera, `perception`) and chooses its
   action from the Figure 1 matrix through the situation module (`choice`);
3. the teleoperated robot's operator chooses (max_own, a person at a prompt, or a person at the
   operator's console, who may also drive the robot: sitrobot.console);
4. both robots execute the chosen behaviours (`sitrobot.behaviours`) physically, one control step
   per environment step; robots that chose the same heavy object carry it together;
5. the episode ends when both behaviours are done (robots back at staging) or at the time limit.

The outcomes come from where the objects physically ended up: a robot receives the matrix cell of the
realised action pair when the object it carried lies in the right zone at the end (victims in triage,
hazards in disposal; for a joint carry, both robots), else 0. The task never does matrix algebra.

The environment's action is empty: the robots are driven by their behaviours, the operator's choice is
made at the start of the episode. The reward of the last step is the autonomous robot's outcome.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TextIO

import numpy as np
from dm_control import composer
from dm_control.composer.observation import observable
from dm_env import specs

from sitrobot.errors import SitrobotError
from sitrobot.tasks.cleanup_rescue.choice import Choice, choose
from sitrobot.tasks.cleanup_rescue.perception import perceive
from sitrobot.tasks.cleanup_rescue.trial_config import ACTIONS, TrialConfig
from sitrobot.world.arena import zone_of
from sitrobot.world.parking import Parking
from sitrobot.world.props import Prop
from sitrobot.world.scene import ROBOT_NAMES, Scene, build_scene
from sitrobot.world.spawner import DEFAULT_CLEARANCE_M

CONTROL_TIMESTEP_S = 0.05  # behaviours run at 20 Hz: 25 physics steps of 2 ms each
GOAL_ZONE = {"victim": "triage", "hazard": "disposal"}  # where each category must arrive
# Free space between spawned props [m], tried in turn (the spawner's default first).
SPAWN_CLEARANCES_M = (DEFAULT_CLEARANCE_M, 0.2, 0.12)
ROBOT, OPERATOR = ROBOT_NAMES  # "autonomous" (row chooser), "teleoperated" (column chooser)


@dataclass
class EpisodeState:
    """What one episode decided and did, for the trial's result."""

    clearance_m: float = 0.0  # free space the spawner kept between props [m]
    perceived: dict[str, int] = field(default_factory=dict)
    choice: Choice | None = None
    behaviours: dict[str, Any] = field(default_factory=dict)  # robot name -> behaviour (shared if joint)

    def unique_behaviours(self) -> list[Any]:
        """The behaviour objects, each once (a joint carry drives both robots), autonomous first."""
        unique: list[Any] = []
        for behaviour in self.behaviours.values():
            if all(behaviour is not other for other in unique):
                unique.append(behaviour)
        return unique


class CleanupRescue(composer.Task):
    """One cleanup-and-rescue interaction per episode.

    config: condition, strategy, operator, perception (its victims/hazards ranges are not used here:
        the counts are given).
    victims, hazards: how many props of each category are in play.
    make_behaviours: (scene, physics, {robot name: action}, joint) -> {robot name: behaviour}; default
        `start_behaviours` (the behaviours of `sitrobot.behaviours`).
    stdin, stdout: where the prompt operator reads and writes (default standard input / error).
    operator: the console operator (a `sitrobot.console.operator.WebOperator`) for the "web" operators:
        its ``decide(physics, matrix, situation)`` answers at the decision point and its
        ``make_behaviours`` (unless `make_behaviours` is given) makes the robots' behaviours.
    slots: how many props of each category the scene holds (default: exactly `victims` and `hazards`).
        With more slots than props in play, the rest are parked out of play (`sitrobot.world.parking`)
        and `prepare` can set up a later episode with other counts, or another config of the same
        condition, on the same compiled model.
    """

    def __init__(
        self,
        config: TrialConfig,
        victims: int,
        hazards: int,
        make_behaviours: Callable[..., dict[str, Any]] | None = None,
        stdin: TextIO | None = None,
        stdout: TextIO | None = None,
        control_timestep: float = CONTROL_TIMESTEP_S,
        operator: Any = None,
        slots: int | None = None,
    ):
        self.weight = _weight(config)
        per_category = {"victim": int(victims if slots is None else slots),
                        "hazard": int(hazards if slots is None else slots)}
        self.scene: Scene = build_scene({f"{c}_{self.weight}": n for c, n in per_category.items()})
        self.episode = EpisodeState()
        self._task_observables = {
            "time": observable.Generic(lambda physics: np.array([physics.data.time])),
        }
        physics_timestep = float(self.scene.mjcf_model.option.timestep or 0.002)
        self.set_timesteps(control_timestep=control_timestep, physics_timestep=physics_timestep)
        # A compact set: composer's updater visits every enabled observable at every physics substep, so
        # the props' positions are one (N, 3) observable rather than N. Robots' other observables
        # (velocities, arm joints, finger contacts, camera) can be enabled by whoever needs them.
        self._prop_bodies = [prop.body for prop in self.scene.slots]
        self._prop_body_ids = np.zeros(0, dtype=int)  # set in after_compile
        self._parking: Parking  # set in after_compile
        self._task_observables["prop_positions"] = observable.Generic(self._prop_positions)
        enabled = list(self._task_observables.values())
        for robot in self.scene.robots.values():
            enabled += [robot.observables.base_position, robot.observables.base_quaternion]
        for obs in enabled:
            obs.enabled = True
        self.prepare(config, victims, hazards, make_behaviours=make_behaviours, stdin=stdin, stdout=stdout,
                     operator=operator)

    def prepare(
        self,
        config: TrialConfig,
        victims: int,
        hazards: int,
        *,
        make_behaviours: Callable[..., dict[str, Any]] | None = None,
        stdin: TextIO | None = None,
        stdout: TextIO | None = None,
        operator: Any = None,
    ) -> None:
        """Set up the next episode (the arguments as in the constructor): the config, which may differ in
        all but its condition (the weight of the props the scene holds), and the props in play.
        SitrobotError when the condition's props differ or the scene holds too few slots."""
        if _weight(config) != self.weight:
            raise SitrobotError(f"this task's scene holds {self.weight} props; a {config.condition} trial "
                                f"needs {_weight(config)} ones")
        counts = {"victim": int(victims), "hazard": int(hazards)}
        self.scene.select({f"{c}_{self.weight}": n for c, n in counts.items()})  # first: it may refuse
        self.config, self.counts = config, counts
        self._make_behaviours = make_behaviours
        self._stdin, self._stdout = stdin, stdout
        self._operator = operator

    def _prop_positions(self, physics) -> np.ndarray:
        """[m] world positions of every prop slot, (N, 3) in slot order (victims first, then hazards);
        a slot out of play lies parked below the floor."""
        return physics.data.xpos[self._prop_body_ids].copy()

    def after_compile(self, physics, random_state):
        del random_state
        # body ids once per compiled model: physics.bind costs tens of microseconds per call
        self._prop_body_ids = np.array(physics.bind(self._prop_bodies).element_id, dtype=int).reshape(-1)
        self._parking = Parking(physics, self.scene.slots)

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
            ask=None if self._operator is None else functools.partial(self._operator.decide, physics),
        )
        actions = {ROBOT: state.choice.robot_action, OPERATOR: state.choice.operator_action}
        joint = self.config.condition == "dependent" and actions[ROBOT] == actions[OPERATOR]
        make = self._make_behaviours or getattr(self._operator, "make_behaviours", None) or start_behaviours
        state.behaviours = make(self.scene, physics, actions, joint)
        self.episode = state

    def before_step(self, physics, action, random_state):
        del action, random_state
        for behaviour in self.episode.unique_behaviours():
            behaviour.step(physics)  # a done behaviour holds its robot still

    def should_terminate_episode(self, physics):
        del physics
        return bool(self.episode.behaviours) and all(b.done for b in self.episode.behaviours.values())

    def _last_step(self, physics) -> bool:
        """Whether this control step ends the episode (both done, or the config's time limit)."""
        return self.should_terminate_episode(physics) or physics.data.time >= self.config.time_limit_s

    def get_reward(self, physics):
        """The autonomous robot's outcome, given once, at the episode's last step; 0 before."""
        return float(self.outcomes(physics)[ROBOT]) if self._last_step(physics) else 0.0

    def get_discount(self, physics):
        return 0.0 if self.should_terminate_episode(physics) else 1.0  # a time limit is a truncation

    # -- the interaction -----------------------------------------------------------------------
    def _spawn(self, physics, random_state) -> float:
        """Park the slots out of play, then spawn the props in play; when they do not fit with the usual
        clearance (six heavy victims and six heavy hazards rarely do), try again with less. Returns the
        clearance used [m]."""
        self._parking.apply(physics, self.scene.props)
        for clearance in SPAWN_CLEARANCES_M[:-1]:
            try:
                self.scene.reset(physics, random_state, clearance=clearance)
                return clearance
            except SitrobotError:
                continue
        self.scene.reset(physics, random_state, clearance=SPAWN_CLEARANCES_M[-1])
        return SPAWN_CLEARANCES_M[-1]

    def delivered(self, physics) -> dict[str, int]:
        """Victims lying in the triage area and hazards in the disposal area, now (zone queries)."""
        return {
            f"{c}s": sum(zone_of(p.position(physics)) == GOAL_ZONE[c] for p in self.scene.props_of(c))
            for c in ("victim", "hazard")
        }

    def target(self, name: str) -> Prop | None:
        """The prop robot `name`'s behaviour went for (None before it located one, or if none was left)."""
        behaviour = self.episode.behaviours.get(name)
        object_name = getattr(behaviour, "object_name", None)
        return next((p for p in self.scene.props if prop_name(p) == object_name), None)

    def arrived(self, physics, name: str) -> bool:
        """Whether the object robot `name` went for lies in its category's goal zone now."""
        target = self.target(name)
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
        """Each robot's behaviour failure reason ("" when none); a behaviour still running when the
        episode ended was cut off by the time limit."""
        out = {}
        for key, name in (("robot", ROBOT), ("operator", OPERATOR)):
            behaviour = self.episode.behaviours.get(name)
            reason = "" if behaviour is None else str(getattr(behaviour, "failure_reason", "") or "")
            if behaviour is not None and not reason and not behaviour.done:
                reason = f"time limit ({self.config.time_limit_s:g} s) reached in state {behaviour.state!r}"
            out[key] = reason
        return out


def _weight(config: TrialConfig) -> str:
    """"heavy" props in the dependent condition (two robots must carry one), "light" otherwise."""
    return "heavy" if config.condition == "dependent" else "light"


def prop_name(prop: Prop) -> str:
    """The prop's name in the scene ("victim_heavy_0"...), its attachment prefix."""
    return str(prop.mjcf_model.model)


def start_behaviours(scene: Scene, physics, actions: dict[str, str], joint: bool) -> dict[str, Any]:
    """Each robot's behaviour for its action (`sitrobot.behaviours`), sharing one scene context.

    A joint carry is one JointCarry object driving both robots. Otherwise each robot gets its own
    PickCarry; the autonomous robot's comes first, so when both go for the same category it claims
    the nearest object first and the teleoperated robot takes the next one.
    """
    from sitrobot.behaviours.context import BehaviourContext
    from sitrobot.behaviours.pick_carry import PickCarry

    context = BehaviourContext(scene, physics)
    if joint:
        from sitrobot.behaviours.joint_carry import JointCarry

        carry = JointCarry(context, (ROBOT, OPERATOR), actions[ROBOT])
        return {ROBOT: carry, OPERATOR: carry}
    return {name: PickCarry(context, name, actions[name]) for name in (ROBOT, OPERATOR)}


__all__ = ["CleanupRescue", "CONTROL_TIMESTEP_S", "GOAL_ZONE", "ACTIONS"]
