"""The configuration of one cleanup-and-rescue trial (no MuJoCo import: the runner pickles it freely)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

from sitrobot.errors import UsageError
from sitrobot.experiments.trials import check_seed as check_seed  # its old home: still importable here
from sitrobot.experiments.trials import check_time_limit
from sitrobot.tasks.cleanup_rescue.domain import CONDITIONS, ROLES

PERCEPTIONS = ("state", "camera")
# the arena: "open" (the paper's) or "platform" (a raised shelf holds light props that only a robot whose
# arm reaches high enough can take, the heavy ones lie on the floor: robots that differ, docs/symmetry.md)
LAYOUTS = ("open", "platform")
SITUATIONS = ("figure1", "learned")  # the robot's outcome matrix: given (Figure 1) or learned (a posterior)
DECISION_RULES = ("expected_outcome", "most_probable_area")  # sitrobot.situation.uncertainty's rules
MAX_PER_KIND = 6  # the paper's range of victims and of hazards: 1..6 each
MAX_SAMPLES = 100_000  # posterior samples of a learned decision: more only costs memory
# fields written into to_dict() only when they differ from these defaults, so that the manifest of a run
# made before they existed still matches (and the run resumes)
DEFAULT_ROBOT = "wheeled_manipulator"  # sitrobot.world.robots' name of the paper's robot (models/)
DEFAULT_ROBOTS = (DEFAULT_ROBOT,) * len(ROLES)
AUTO_BEHAVIOUR = "auto"  # sitrobot.behaviours.registry.AUTO: the paper's rule (pick-carry or joint carry)
DEFAULT_BEHAVIOURS = (AUTO_BEHAVIOUR,) * len(ROLES)
_OPTIONAL = {"situation": "figure1", "posterior": None, "decision_rule": "expected_outcome", "samples": 1000,
             "rounds": 1, "partner_prior": None, "robots": DEFAULT_ROBOTS,
             "behaviours": DEFAULT_BEHAVIOURS, "layout": "open", "mapping": None,
             "reach_check": True}


def count_range(value: int | tuple[int, int] | list[int], what: str) -> tuple[int, int]:
    """An inclusive (low, high) range of object counts from a count or a pair; refuses bad ranges."""
    if isinstance(value, int) and not isinstance(value, bool):
        low, high = value, value
    elif isinstance(value, (list, tuple)) and len(value) == 2:
        low, high = value
    else:
        raise UsageError(f"{what} must be a count or a [low, high] range, got {value!r}")
    if not all(isinstance(n, int) and not isinstance(n, bool) for n in (low, high)):
        raise UsageError(f"{what} must be whole numbers, got {value!r}")
    if not 1 <= low <= high <= MAX_PER_KIND:
        raise UsageError(f"{what} must lie within 1..{MAX_PER_KIND} with low <= high, got {low}..{high}")
    return (low, high)


MAX_ROUNDS = 100  # a trial's rounds at most: a round is ~1 min of simulated time, 100 of them hours of CPU


def check_rounds(value: Any, what: str) -> int:
    """A number of rounds: a whole number in 1..MAX_ROUNDS; refuses the rest naming `what`."""
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= MAX_ROUNDS:
        raise UsageError(f"{what} must be a whole number of rounds within 1..{MAX_ROUNDS}, got {value!r}")
    return value


def parse_count_range(text: str, what: str) -> tuple[int, int]:
    """'3' -> (3, 3); '1..6' -> (1, 6), as typed on a command line."""
    parts = text.replace("-", "..").split("..")
    try:
        numbers = [int(part) for part in parts]
    except ValueError:
        raise UsageError(f"{what} must be a count like 3 or a range like 1..6, got {text!r}") from None
    if len(numbers) not in (1, 2):
        raise UsageError(f"{what} must be a count like 3 or a range like 1..6, got {text!r}")
    return count_range((numbers[0], numbers[1]) if len(numbers) == 2 else numbers[0], what)


@dataclass(frozen=True)
class TrialConfig:
    """One interaction of the paper's section 4.1.

    condition: "independent" (light objects, one robot carries one) or "dependent" (heavy objects, two
        robots needed).
    strategy: "situation" (the Figure 5 process chooses the transformation) or the name of a
        transformation applied as a fixed control (e.g. "max_own").
    strategy: also "partner_model" (situation analysis responding to a learned model of the operator;
        see `sitrobot.interaction.strategies`), "partner_model:carry" (the same; an experiment carries
        its belief across trials) or "partner_model:told" (told the operator's true type: the ceiling).
    operator: the operator type (`sitrobot.interaction.operators`): "max_own" (the paper's static human
        strategy) or any other of the nine transformations, "random", "switch:A,B,K", "prompt" (a
        person types the teleoperated robot's action on standard input), "web" (a person chooses it at
        the operator's console, sitrobot.console) or "web-drive" (a person chooses it and drives the
        robot there).
    strategy, operator: also an action ("cleanup", "rescue"): scripted, it takes that action in every
        round whatever the situation (the robot's analysis is still made and reported); the learning
        trials of `sitrobot experiment learn` explore every action pair so.
    victims, hazards: inclusive ranges of how many are spawned (the count is drawn from the seed).
    perception: "state" (counts from the simulator's state) or "camera" (counts from a segmentation
        render of the overhead camera).
    time_limit_s: simulated time allowed per round, in [s]: a trial ends at rounds x time_limit_s at the
        latest (`trial_time_limit_s`), wherever its robots are.
    convention: the situation module's convention for the robot's control components.
    situation: the robot's outcome matrix: "figure1" (given) or "learned": the posterior mean of the
        delivery posterior saved in the file `posterior` (sitrobot.situation.learned), with `samples`
        posterior samples deciding by `decision_rule` (sitrobot.situation.uncertainty). The outcomes a
        trial scores stay Figure 1's: they are what a delivered object is worth, which the robot is given;
        what it learns is which action pairs deliver.
    rounds: the most rounds of the repeated interaction (1: the paper's single interaction); fewer are
        played when the disaster area is empty earlier or the time limit comes first.
    partner_prior: strategy partner_model's belief about the operator's type to start from, as
        ((type, probability), ...) over the nine types and optionally "random" (a mapping is accepted
        and normalised; None: the belief's base prior), e.g. the posterior an earlier trial with the same
        operator ended with.
    robots: each role's robot (`sitrobot.world.robots`), in role order (robot, operator): a pair of
        names, one name for both, or {role: name} (the others the wheeled manipulator). In the dependent
        condition both must park alike beside a heavy prop (the same `joint_reach_m`).
    behaviours: how each role carries out its action, by behaviour name (`sitrobot.behaviours.registry`,
        e.g. "push"), in role order; accepted as for `robots`. "auto" (the default): the paper's rule, a
        pick-carry each or one joint carry of a heavy prop by both.
    layout: "open" (the paper's arena) or "platform": heavy props on the floor and light ones on a raised
        shelf (`sitrobot.world.platform`), which only a robot whose arm reaches high enough takes; both
        robots' matrices are built from what each can take (`sitrobot.situation.unequal`). Dependent
        condition only.
    reach_check: in the platform layout, a lone robot skips the props it cannot take (heavy, or beyond
        its arm's reach, measured on its compiled model) instead of trying and failing (False: it tries:
        learning trials, where the failures are what is learned).
    mapping: strategy "f_delta"'s mapping, a `sitrobot.situation.DeltaMapping` as its to_dict() (the
        robot decides by it instead of the paper's f); only with that strategy.
    """

    condition: str = "independent"
    strategy: str = "situation"
    operator: str = "max_own"
    victims: tuple[int, int] = (1, MAX_PER_KIND)
    hazards: tuple[int, int] = (1, MAX_PER_KIND)
    perception: str = "state"
    time_limit_s: float = 180.0  # a trial takes ~55 s; the limit only stops robots that are stuck
    convention: str = "kelley"
    situation: str = "figure1"
    posterior: str | None = None
    decision_rule: str = "expected_outcome"
    samples: int = 1000
    rounds: int = 1
    partner_prior: tuple[tuple[str, float], ...] | None = None
    robots: tuple[str, ...] = DEFAULT_ROBOTS
    behaviours: tuple[str, ...] = DEFAULT_BEHAVIOURS
    layout: str = "open"
    mapping: dict[str, Any] | None = None
    reach_check: bool = True

    def __post_init__(self) -> None:
        from sitrobot.interaction.operators import check_operator
        from sitrobot.interaction.strategies import check_strategy

        _one_of("condition", self.condition, CONDITIONS)
        check_operator(self.operator)
        _one_of("perception", self.perception, PERCEPTIONS)
        check_strategy(self.strategy)
        object.__setattr__(self, "victims", count_range(self.victims, "victims"))
        object.__setattr__(self, "hazards", count_range(self.hazards, "hazards"))
        check_time_limit(self.time_limit_s, "time_limit_s")
        check_rounds(self.rounds, "rounds")
        _one_of("situation", self.situation, SITUATIONS)
        _one_of("decision rule", self.decision_rule, DECISION_RULES)
        if self.situation == "learned" and not (isinstance(self.posterior, str) and self.posterior):
            raise UsageError("situation 'learned' needs a posterior file (--posterior FILE)")
        if self.situation != "learned" and self.posterior is not None:
            raise UsageError(f"a posterior file is used only with situation 'learned', "
                             f"not {self.situation!r}")
        if self.situation == "learned" and self.rounds != 1:
            # the learned belief and the experience a trial reports describe one interaction
            raise UsageError(f"situation 'learned' plays a single round, got rounds {self.rounds}")
        samples = self.samples
        if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= MAX_SAMPLES:
            raise UsageError(f"samples must be a whole number within 1..{MAX_SAMPLES}, got {samples!r}")
        if self.partner_prior is not None:
            object.__setattr__(self, "partner_prior", _check_partner_prior(self.partner_prior, self.strategy))
        object.__setattr__(self, "robots", _check_robots(self.robots, self.condition))
        object.__setattr__(self, "behaviours", _check_behaviours(self.behaviours))
        _one_of("layout", self.layout, LAYOUTS)
        if self.layout == "platform" and self.condition != "dependent":
            raise UsageError("layout 'platform' is a variant of the dependent condition (heavy props on the "
                             f"floor, light ones on the platform), not of {self.condition!r}")
        object.__setattr__(self, "mapping", _check_mapping(self.mapping, self.strategy))
        if not isinstance(self.reach_check, bool):
            raise UsageError(f"reach_check must be true or false, got {self.reach_check!r}")

    @property
    def trial_time_limit_s(self) -> float:
        """[s] simulated time after which the trial ends: time_limit_s per round."""
        return self.time_limit_s * self.rounds

    def prior_dict(self) -> dict[str, float] | None:
        """partner_prior as {type: probability} (None: uniform)."""
        return None if self.partner_prior is None else dict(self.partner_prior)

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        data["victims"], data["hazards"] = list(self.victims), list(self.hazards)
        data["partner_prior"] = self.prior_dict()
        for key, paper in (("robots", DEFAULT_ROBOTS), ("behaviours", DEFAULT_BEHAVIOURS)):
            data[key] = paper if data[key] == paper else list(data[key])  # the paper's is left out
        for key, default in _OPTIONAL.items():
            if data[key] == default:
                del data[key]
        return data


def _check_mapping(mapping: Any, strategy: str) -> dict[str, Any] | None:
    """Strategy f_delta's DeltaMapping as a dict (checked by reading it), None for the others."""
    from sitrobot.interaction.strategies import MAPPING_STRATEGY

    if strategy != MAPPING_STRATEGY:
        if mapping is not None:
            raise UsageError(f"a mapping is used only by strategy {MAPPING_STRATEGY!r}, not {strategy!r}")
        return None
    if not isinstance(mapping, Mapping):
        raise UsageError(f"strategy {MAPPING_STRATEGY!r} needs its mapping (a DeltaMapping's to_dict()), "
                         f"got {mapping!r}")
    from sitrobot.situation import DeltaMapping

    try:
        return DeltaMapping.from_dict(mapping).to_dict()
    except ValueError as error:
        raise UsageError(f"mapping: {error}") from None


def _check_partner_prior(prior: Any, strategy: str) -> tuple[tuple[str, float], ...]:
    from sitrobot.interaction.strategies import learns_operator
    from sitrobot.situation.partner import check_prior

    if not learns_operator(strategy):
        raise UsageError(f"partner_prior is a belief of strategy 'partner_model', not of {strategy!r}")
    if not isinstance(prior, Mapping):
        try:
            prior = dict(prior)
        except (TypeError, ValueError):
            raise UsageError(f"partner_prior must map operator types to probabilities, "
                             f"got {prior!r}") from None
    try:
        return tuple(check_prior(prior).items())
    except ValueError as error:
        raise UsageError(f"partner_prior: {error}") from None


def parse_robots(texts: list[str] | None, option: str = "--robot",
                 default: str = DEFAULT_ROBOT) -> tuple[str, ...] | None:
    """`--robot` (or `--behaviour`) values as typed: NAME (every role) or ROLE=NAME, later ones win;
    None when none given."""
    if not texts:
        return None
    chosen = dict.fromkeys(ROLES, default)
    for text in texts:
        role, _, name = text.rpartition("=")
        if role and role not in ROLES:
            raise UsageError(f"{option} {text!r}: unknown role {role!r}; roles: {', '.join(ROLES)}")
        for r in (role,) if role else ROLES:
            chosen[r] = name
    return tuple(chosen[r] for r in ROLES)


def _per_role(value: Any, what: str, default: str) -> tuple[str, ...]:
    """One name per role, in role order, from a pair, one name or {role: name}; UsageError if not."""
    if isinstance(value, str):
        value = (value,) * len(ROLES)
    elif isinstance(value, Mapping):
        unknown = set(value) - set(ROLES)
        if unknown:
            raise UsageError(f"{what}: unknown role(s) {sorted(unknown)}; roles: {', '.join(ROLES)}")
        value = tuple(value.get(r, default) for r in ROLES)
    if not isinstance(value, (list, tuple)) or len(value) != len(ROLES) or not all(
            isinstance(v, str) for v in value):
        raise UsageError(f"{what} must name one per role {ROLES}, got {value!r}")
    return tuple(value)


def _check_behaviours(behaviours: Any) -> tuple[str, ...]:
    """The behaviours in role order; UsageError naming an unknown one."""
    behaviours = _per_role(behaviours, "behaviours", AUTO_BEHAVIOUR)
    if behaviours == DEFAULT_BEHAVIOURS:
        return behaviours
    from sitrobot.behaviours.registry import behaviour_factory
    from sitrobot.errors import SitrobotError

    for name in behaviours:
        if name != AUTO_BEHAVIOUR:
            try:
                behaviour_factory(name)
            except SitrobotError as error:
                raise UsageError(f"behaviours: {error}") from None
    return behaviours


def _check_robots(robots: Any, condition: str) -> tuple[str, ...]:
    """The robots in role order from a pair, one name or {role: name}; UsageError naming a bad one."""
    robots = _per_role(robots, "robots", DEFAULT_ROBOT)
    if robots == DEFAULT_ROBOTS:
        return robots  # the paper's robots: nothing to look up (and no MuJoCo import)
    from sitrobot.errors import SitrobotError
    from sitrobot.world.robots import robot_spec

    try:
        specs = [robot_spec(name) for name in robots]
    except SitrobotError as error:
        raise UsageError(f"robots: {error}") from None
    if condition == "dependent" and len({s.joint_reach_m for s in specs}) > 1:
        told = ", ".join(f"{role} {spec.name} {spec.joint_reach_m:.2f} m"
                         for role, spec in zip(ROLES, specs, strict=True))
        raise UsageError(f"robots: a dependent trial's joint carry needs two robots that park alike beside a "
                         f"heavy prop, but their joint reach differs ({told})")
    return robots


def _one_of(what: str, value: str, known: tuple[str, ...]) -> None:
    if value not in known:
        raise UsageError(f"unknown {what} {value!r}; known: {', '.join(known)}")
