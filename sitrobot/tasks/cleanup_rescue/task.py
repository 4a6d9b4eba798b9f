"""`CleanupRescue`: the paper's section 4.1 interaction as a dm_control composer Task.

One episode is one interaction:

1. ``initialize_episode`` spawns the victims and hazards at random places in the disaster area (light
   props in the independent condition, heavy ones in the dependent condition) and puts both robots at
   home in the staging area;
2. the autonomous robot perceives V and H (state or camera, `perception`) and chooses its action from
   the Figure 1 matrix through the situation module (`choice`);
3. the teleoperated robot's operator chooses (max_own, a person at a prompt, or a person at the
   operator's console, who may also drive the robot: sitrobot.console);
4. both robots execute the chosen behaviours (`sitrobot.behaviours.make_behaviours`) physically, one
   control step per environment step; robots that chose the same action carry a heavy object together;
5. when both behaviours are done (robots back at staging) the round is over; with more rounds allowed
   (`TrialConfig.rounds`) the robot perceives what is left in the disaster area and steps 2-4 repeat;
   the episode ends after the last round, when the area is empty, or at the time limit.

The outcomes come from where the objects physically ended up: a robot receives the matrix cell of the
realised action pair when the object it carried lies in the right zone at the end of the round (victims
in triage, hazards in disposal; for a joint carry, both robots), else 0. The task never does matrix
algebra: the choosers of `sitrobot.interaction` do.

The environment's action is empty: the robots are driven by their behaviours, both choices are made at
each round's decision point (by the chooser; an outside agent's chooser makes the task wait, see
`awaiting` and `resume`). The reward of the step that ends a round is the autonomous robot's outcome of it.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TextIO

import numpy as np
from dm_control import composer
from dm_control.composer.observation import observable
from dm_env import specs

from sitrobot.errors import SitrobotError
from sitrobot.interaction.choosers import Chooser, make_chooser
from sitrobot.interaction.rounds import ENDED_EMPTY, ENDED_ROUNDS, ENDED_TIME, RoundState, area_empty, history
from sitrobot.interaction.view import RoundView, round_view
from sitrobot.tasks.cleanup_rescue.choice import Choice
from sitrobot.tasks.cleanup_rescue.domain import (
    ACTION_CATEGORY,
    CATEGORIES,
    CONTROL_TIMESTEP_S,
    GOAL_ZONE,
    OPERATOR,
    PHYSICS_TIMESTEP_S,
    ROBOT,
    ROLES,
    SEARCH_ZONE,
)
from sitrobot.tasks.cleanup_rescue.perception import capabilities, perceive
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig
from sitrobot.world.arena import zone_of
from sitrobot.world.parking import Parking
from sitrobot.world.platform import PLATFORM
from sitrobot.world.props import Prop
from sitrobot.world.scene import Scene, build_scene
from sitrobot.world.spawner import DEFAULT_CLEARANCE_M

if TYPE_CHECKING:
    from sitrobot.behaviours.protocol import Behaviour

RAISED_KINDS = ("victim_light", "hazard_light")  # what stands on the platform (one robot lifts it)
# Free space between spawned props [m], tried in turn (the spawner's default first).
SPAWN_CLEARANCES_M = (DEFAULT_CLEARANCE_M, 0.2, 0.12)


@dataclass
class EpisodeState:
    """What one episode decided and did, for the trial's result: its rounds, the current one last."""

    clearance_m: float = 0.0  # free space the spawner kept between props [m]
    rounds: list[RoundState] = field(default_factory=list)
    ended: str = ""  # why no round follows the current one ("" while one may)

    @property
    def current(self) -> RoundState | None:
        return self.rounds[-1] if self.rounds else None

    @property
    def perceived(self) -> dict[str, int]:
        return self.current.perceived if self.current else {}

    @property
    def choice(self) -> Choice | None:
        return self.current.choice if self.current else None

    @property
    def behaviours(self) -> dict[str, Behaviour]:
        return self.current.behaviours if self.current else {}

    @property
    def joint_carry(self) -> bool:
        """Whether one behaviour drives both robots in the current round (a joint carry)."""
        return self.current.joint_carry if self.current else False

    def unique_behaviours(self) -> list[Behaviour]:
        """The current round's behaviour objects, each once, autonomous first."""
        return self.current.unique_behaviours() if self.current else []


class CleanupRescue(composer.Task):
    """One cleanup-and-rescue interaction per episode.

    config: condition, strategy, operator, perception (its victims/hazards ranges are not used here:
        the counts are given).
    victims, hazards: how many props of each category are in play.
    make_behaviours: (scene, physics, {robot name: action}) -> {robot name: `Behaviour`}; default
        `start_behaviours` (the behaviours of `sitrobot.behaviours`).
    stdin, stdout: where the prompt operator reads and writes (default standard input / error).
    chooser: both robots' decider at each round (`sitrobot.interaction.choosers`); default the config's
        strategy and operator (an operator that draws at random then needs `operator_seed`).
    operator_seed: the seed of the default chooser's operator.
    operator: the console operator (a `sitrobot.console.operator.WebOperator`) for the "web" operators:
        its ``decide(physics, matrix, situation)`` answers at the decision point and its
        ``make_behaviours`` (unless `make_behaviours` is given) makes the robots' behaviours.
    learned: a `learned_choice.LearnedSituation` when the robot's matrix is learned (config.situation
        "learned"; `trial.make_environment` builds it from the config and the trial's seed).
    slots: how many props of each category the scene holds (default: exactly `victims` and `hazards`).
        With more slots than props in play, the rest are parked out of play (`sitrobot.world.parking`)
        and `prepare` can set up a later episode with other counts, or another config of the same
        condition, on the same compiled model.
    raised: in the platform layout, (victims, hazards) of the totals that stand on the platform (light
        props; the rest are heavy ones on the floor); the scene then also holds `PLATFORM.capacity`
        light slots of each category.
    """

    roles: tuple[str, ...] = ROLES  # the robots' names in the scene and in the result, autonomous first

    def __init__(
        self,
        config: TrialConfig,
        victims: int,
        hazards: int,
        make_behaviours: Callable[[Scene, Any, Mapping[str, str]], dict[str, Behaviour]] | None = None,
        stdin: TextIO | None = None,
        stdout: TextIO | None = None,
        control_timestep: float = CONTROL_TIMESTEP_S,
        chooser: Chooser | None = None,
        operator_seed: np.random.SeedSequence | None = None,
        operator: Any = None,
        learned: Any = None,
        slots: int | None = None,
        raised: tuple[int, int] | None = None,
    ):
        self.weight = _weight(config)
        self.layout = config.layout
        per_category = {"victim": int(victims if slots is None else slots),
                        "hazard": int(hazards if slots is None else slots)}
        self.robot_models = tuple(config.robots)  # each role's robot (sitrobot.world.robots)
        objects = {f"{c}_{self.weight}": n for c, n in per_category.items()}
        platform = None
        if self.layout == "platform":
            platform = PLATFORM
            light = dict(zip(CATEGORIES, raised or (0, 0), strict=True)) if slots is None else {}
            objects.update({f"{c}_light": light.get(c, platform.capacity) for c in CATEGORIES})
        self.scene: Scene = build_scene(objects, robots=self.roles, spawn_zone=SEARCH_ZONE,
                                        models=self.robot_models, platform=platform,
                                        raised_kinds=RAISED_KINDS if platform else ())
        self.chooser: Chooser | None = None  # made afresh for each episode unless given
        self._step_reward = 0.0
        self.episode = EpisodeState()
        self._task_observables = {
            "time": observable.Generic(lambda physics: np.array([physics.data.time])),
        }
        physics_timestep = float(self.scene.mjcf_model.option.timestep or PHYSICS_TIMESTEP_S)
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
                     chooser=chooser, operator_seed=operator_seed, operator=operator, learned=learned,
                     raised=raised)

    def prepare(
        self,
        config: TrialConfig,
        victims: int,
        hazards: int,
        *,
        make_behaviours: Callable[[Scene, Any, Mapping[str, str]], dict[str, Behaviour]] | None = None,
        stdin: TextIO | None = None,
        stdout: TextIO | None = None,
        chooser: Chooser | None = None,
        operator_seed: np.random.SeedSequence | None = None,
        operator: Any = None,
        learned: Any = None,
        raised: tuple[int, int] | None = None,
    ) -> None:
        """Set up the next episode (the arguments as in the constructor): the config, which may differ in
        all but its condition (the weight of the props the scene holds), and the props in play.
        SitrobotError when the condition's props differ or the scene holds too few slots."""
        if _weight(config) != self.weight:
            raise SitrobotError(f"this task's scene holds {self.weight} props; a {config.condition} trial "
                                f"needs {_weight(config)} ones")
        if tuple(config.robots) != self.robot_models:
            raise SitrobotError(f"this task's scene holds the robots {self.robot_models}; the trial asks "
                                f"for {tuple(config.robots)}")
        if config.layout != self.layout:
            raise SitrobotError(f"this task's scene has the {self.layout} layout; the trial asks for "
                                f"{config.layout}")
        counts = {"victim": int(victims), "hazard": int(hazards)}
        if config.situation == "learned" and learned is None:
            raise SitrobotError("a learned situation needs its LearnedSituation (trial.make_environment)")
        selected = {f"{c}_{self.weight}": n for c, n in counts.items()}
        if self.layout == "platform":  # of each total, `raised` light props on the platform, the rest heavy
            up = dict(zip(CATEGORIES, raised or (0, 0), strict=True))
            selected = {**{f"{c}_{self.weight}": counts[c] - up[c] for c in CATEGORIES},
                        **{f"{c}_light": up[c] for c in CATEGORIES}}
        self.scene.select(selected)  # first: it may refuse
        self.config, self.counts = config, counts
        self.learned = learned
        self._make_behaviours = make_behaviours
        self._stdin, self._stdout = stdin, stdout
        self._chooser_given = chooser
        self._operator_seed = operator_seed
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
        self.episode = EpisodeState()
        self.episode.clearance_m = self._spawn(physics, random_state)
        # the console operator answers through the physics it shows (the live scene)
        ask = None if self._operator is None else functools.partial(self._operator.decide, physics)
        self.chooser = self._chooser_given or make_chooser(
            self.config.strategy, self.config.operator, self.config.convention, seed=self._operator_seed,
            stdin=self._stdin, stdout=self._stdout, ask=ask, learned=self.learned,
            prior=self.config.prior_dict(), mapping=self.config.mapping,
        )
        self._step_reward = 0.0
        self._begin_round(physics)

    def before_step(self, physics, action, random_state):
        del action, random_state
        self._step_reward = 0.0
        for behaviour in self.episode.unique_behaviours():
            behaviour.step(physics)  # a done behaviour holds its robot still

    def after_step(self, physics, random_state):
        """End the round when both robots are done (or time is up) and begin the next one if allowed."""
        del random_state
        current = self.episode.current
        if current is None or current.record is not None or current.chosen is None:
            return
        over, cut = current.done, physics.data.time >= self.config.trial_time_limit_s
        if not (over or cut):
            return
        self._end_round(physics)
        if not cut:
            self._begin_round(physics)
        elif over and len(self.episode.rounds) >= self.config.rounds:
            self.episode.ended = ENDED_ROUNDS  # the last round ended just in time: a true end
        else:
            self.episode.ended = ENDED_TIME  # a truncation: rounds remained, or a robot was still busy

    def should_terminate_episode(self, physics):
        del physics
        return bool(self.episode.ended) and self.episode.ended != ENDED_TIME

    def get_reward(self, physics):
        """The autonomous robot's outcome of the round that ended at this step; 0 at other steps."""
        del physics
        return self._step_reward

    def get_discount(self, physics):
        return 0.0 if self.should_terminate_episode(physics) else 1.0  # a time limit is a truncation

    # -- the rounds ----------------------------------------------------------------------------
    @property
    def awaiting(self) -> RoundView | None:
        """The decision point waiting for an outside chooser's actions (None when none is)."""
        current = self.episode.current
        if current is None or current.chosen is not None or self.episode.ended:
            return None
        return current.view

    def resume(self, physics) -> None:
        """Ask the chooser again at the waiting decision point (after an outside agent submitted)."""
        if self.awaiting is None:
            raise SitrobotError("no round is waiting for a decision")
        self._choose(physics)

    def _begin_round(self, physics) -> None:
        """Perceive the disaster area and let both robots choose (or end the rounds: limit, empty area)."""
        rounds = self.episode.rounds
        if len(rounds) >= self.config.rounds:
            self.episode.ended = ENDED_ROUNDS
            return
        perceived = perceive(physics, self.scene, self.config.perception)
        if rounds and area_empty(perceived):
            self.episode.ended = ENDED_EMPTY
            return
        number = len(rounds) + 1
        able = capabilities(physics, self.scene) if self.layout == "platform" else None
        view = round_view(number, self.config.condition, perceived["victim"], perceived["hazard"],
                          self.config.convention, history(rounds), able)
        rounds.append(RoundState(number, float(physics.data.time), perceived, self.delivered(physics), view))
        self._choose(physics)

    def _choose(self, physics) -> None:
        current = self.episode.current
        assert current is not None and current.view is not None and self.chooser is not None
        chosen = self.chooser.choose(current.view)
        if chosen is None:
            return  # an outside agent chooses: `awaiting` until `resume`
        current.chosen = chosen
        choice = chosen.choice
        actions = {ROBOT: choice.robot_action, OPERATOR: choice.operator_action}
        make = self._make_behaviours or getattr(self._operator, "make_behaviours", None)
        if make is None:
            named = dict(zip(self.roles, self.config.behaviours, strict=True))
            current.behaviours = start_behaviours(self.scene, physics, actions, named,
                                                  take_check=self.layout == "platform"
                                                  and self.config.reach_check)
        else:
            current.behaviours = make(self.scene, physics, actions)

    def _end_round(self, physics) -> None:
        """Freeze the current round's record (outcomes from where its objects lie now)."""
        from sitrobot.interaction.record import round_record

        current = self.episode.current
        assert current is not None
        record = current.record = round_record(self, physics, current)
        self._step_reward = float(record["outcome"][ROBOT])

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
            for c in CATEGORIES
        }

    def target(self, name: str, state: RoundState | None = None) -> Prop | None:
        """The prop robot `name`'s behaviour went for in round `state` (default the current one); None
        before it located one, or if none was left."""
        state = state or self.episode.current
        behaviour = state.behaviours.get(name) if state else None
        object_name = behaviour.object_name if behaviour is not None else None
        return next((p for p in self.scene.props if prop_name(p) == object_name), None)

    def arrived(self, physics, name: str, state: RoundState | None = None) -> bool:
        """Whether the object robot `name` went for (in round `state`) lies in its goal zone now."""
        target = self.target(name, state)
        return target is not None and zone_of(target.position(physics)) == GOAL_ZONE[target.category]

    def outcomes(self, physics, state: RoundState | None = None) -> dict[str, float]:
        """Each robot's outcome of round `state` (default the current one): the realised cell if its
        object arrived in the right zone, else 0."""
        state = state or self.episode.current
        choice = state.choice if state else None
        if choice is None:
            return {ROBOT: 0.0, OPERATOR: 0.0}
        robot_cell, operator_cell = choice.cell()
        return {
            ROBOT: robot_cell if self.arrived(physics, ROBOT, state) else 0.0,
            OPERATOR: operator_cell if self.arrived(physics, OPERATOR, state) else 0.0,
        }

    def failures(self, state: RoundState | None = None) -> dict[str, str]:
        """Each role's behaviour failure reason in round `state` (default the current one; "" when
        none); a behaviour still running when the episode ended was cut off by the time limit."""
        state = state or self.episode.current
        out = {}
        for name in ROLES:
            behaviour = state.behaviours.get(name) if state else None
            reason = "" if behaviour is None else behaviour.failure_reason
            if behaviour is not None and not reason and not behaviour.done:
                limit = self.config.trial_time_limit_s
                reason = f"time limit ({limit:g} s) reached in state {behaviour.state!r}"
            out[name] = reason
        return out


def _weight(config: TrialConfig) -> str:
    """"heavy" props in the dependent condition (two robots must carry one), "light" otherwise."""
    return "heavy" if config.condition == "dependent" else "light"


def prop_name(prop: Prop) -> str:
    """The prop's name in the scene ("victim_heavy_0"...), its attachment prefix."""
    return str(prop.mjcf_model.model)


def start_behaviours(scene: Scene, physics, actions: Mapping[str, str],
                     named: Mapping[str, str] | None = None,
                     take_check: bool = False) -> dict[str, Behaviour]:
    """Each robot's behaviour for its action, sharing one scene context ({robot name: behaviour}, in
    the order of `actions`; a joint carry is one behaviour under both names); `named`: {robot name:
    behaviour name} for the roles that run a registered behaviour (`TrialConfig.behaviours`);
    take_check: a lone robot skips what it cannot take (`BehaviourContext`; the platform layout).

    `sitrobot.behaviours.make_behaviours` decides who carries what: the robot's action comes first, so
    when both go for the same category of light objects it claims the nearest one and the operator's
    robot takes the next; when both chose the same heavy category they carry one object together.
    """
    from sitrobot.behaviours import BehaviourContext, make_behaviours

    context = BehaviourContext(scene, physics, errands=ACTION_CATEGORY, goal_zones=GOAL_ZONE,
                               take_check=take_check)
    by_robot = {name: behaviour for behaviour in make_behaviours(context, actions, named)
                for name in behaviour.robots}
    return {name: by_robot[name] for name in actions}


__all__ = ["CleanupRescue", "EpisodeState", "prop_name", "start_behaviours"]
