"""A situation known only up to uncertainty: from samples of its outcome matrix to its location's
distribution, and a decision that takes that uncertainty into account.

The paper leaves this open ("The uncertainty present in the outcome matrix will result in similar
uncertainty in the situation's location in interdependence space"). Given S samples of the matrix (e.g.
drawn from a posterior, sitrobot.situation.learned), each sample is located by the batched analysis
(the batch kernel, i.e. the formulas of sitrobot.situation.formulas), which gives

* per-dimension samples of alpha_R, alpha_H, beta, gamma_star, delta (and eq. 3's gamma), NaN where a
  sample's value is 0/0;
* central credible intervals at a chosen level (default 90 %: the 5 % and 95 % quantiles, linear
  interpolation) over the samples where the value is defined, with the share of such samples; an
  interval is NaN where no sample defines the value;
* P(area): the share of samples in each area of the mapping. Every sample has an area, undefined values
  included (the mapping's rule: undefined alpha_R is l_l, undefined beta l_hl), so P sums to 1.

`decide_uncertain` then chooses under that uncertainty, by one of two documented rules:

    expected_outcome     for each candidate transformation (default: those the mapping uses), the action
                         it picks on the point estimate (the samples' mean unless one is given); the
                         candidate whose action has the highest robot outcome averaged over the samples,
                         the partner acting in each sample by its model (default max_own on that
                         sample's matrix: it knows its own outcomes), wins; ties go to the transformation
                         of the most probable area, then to the candidate order
    most_probable_area   the most probable area (ties: the mapping's order), its transformation f(area),
                         and that transformation's action on the point estimate

and returns the choice together with the figures that made it (`reason`, `expected_outcome`,
`p_area`). With samples that do not spread, the distribution is exactly the point's location and
`most_probable_area` decides exactly as decide() does on the point.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from sitrobot.situation.batch import analyze_batch
from sitrobot.situation.conventions import Convention, get_convention
from sitrobot.situation.location import LocationArrays
from sitrobot.situation.mapping import DEFAULT_MAPPING, Mapping
from sitrobot.situation.ties import check_tie, partner_actions, select_actions_tied
from sitrobot.situation.transformations import apply, get_transformation

# the dimensions of interdependence space a distribution reports (eq. 3's gamma is unbounded: its samples
# are kept, but intervals are given for gamma_star, see sitrobot.situation.location)
DIMENSIONS: tuple[str, ...] = ("alpha_robot", "alpha_human", "beta", "gamma_star", "delta")
UNCERTAIN_RULES: tuple[str, ...] = ("expected_outcome", "most_probable_area")


def _samples(robot: Any, human: Any) -> tuple[np.ndarray, np.ndarray]:
    robot = np.asarray(robot, dtype=np.float64)
    human = np.asarray(human, dtype=np.float64)
    if robot.ndim < 3 or robot.shape != human.shape:
        raise ValueError(f"matrix samples must be arrays (..., S, n, m) of one shape, got robot "
                         f"{robot.shape} and human {human.shape}")
    if 0 in robot.shape:
        raise ValueError(f"there are no matrix samples (shape {robot.shape})")
    return robot, human


@dataclass(frozen=True)
class LocationDistribution:
    """Where S samples of a situation lie: arrays over any leading axes (...) of the input.

    samples: LocationArrays of (..., S) (NaN where a sample's value is 0/0); areas: (..., S) int8 codes
    into area_names; level: the intervals' credibility (0.9: 5 % and 95 % quantiles); intervals:
    dimension -> (..., 2) [low, high] (NaN where no sample defines it); defined: dimension -> (...,)
    share of samples where it is defined; p_area: (..., len(area_names)), summing to 1.
    """

    samples: LocationArrays
    areas: np.ndarray
    area_names: tuple[str, ...]
    level: float
    intervals: dict[str, np.ndarray]
    defined: dict[str, np.ndarray]
    p_area: np.ndarray

    @property
    def most_probable_area(self) -> np.ndarray:
        """(...,) area codes of the greatest P(area); ties go to the mapping's first area."""
        return np.argmax(self.p_area, axis=-1)

    def to_dict(self, index: tuple[int, ...] = ()) -> dict[str, Any]:
        """JSON-ready summary of one situation (`index` into the leading axes; () when there are none)."""
        p = self.p_area[index]
        if p.ndim != 1:
            raise ValueError(f"index {index} leaves axes {p.shape[:-1]}: give one index per leading axis")

        def interval(name: str) -> list[float] | None:
            low, high = (float(x) for x in self.intervals[name][index])
            return None if np.isnan(low) else [low, high]

        return {
            "samples": int(self.areas.shape[-1]), "level": self.level,
            "intervals": {name: interval(name) for name in DIMENSIONS},
            "defined": {name: float(self.defined[name][index]) for name in DIMENSIONS},
            "p_area": {name: float(p[k]) for k, name in enumerate(self.area_names)},
            "most_probable_area": self.area_names[int(np.argmax(p))],
        }


def location_distribution(
    robot: Any,
    human: Any,
    convention: str | Convention = "kelley",
    mapping: Mapping = DEFAULT_MAPPING,
    level: float = 0.9,
    backend: str = "auto",
) -> LocationDistribution:
    """The location distribution of matrix samples: robot and human outcomes (..., S, n, m), robot = rows.

    Every sample goes through analyze_batch (one definition of each formula, the compiled kernel for
    2x2), so sample k's values are exactly what analyze() gives for that matrix.
    """
    if not (isinstance(level, (int, float)) and not isinstance(level, bool) and 0.0 < level < 1.0):
        raise ValueError(f"the credible level must lie strictly between 0 and 1, got {level!r}")
    robot, human = _samples(robot, human)
    lead = robot.shape[:-2]  # (..., S)
    batch = analyze_batch(robot.reshape(-1, *robot.shape[-2:]), human.reshape(-1, *human.shape[-2:]),
                          convention, mapping, backend=backend)
    samples = LocationArrays(*(np.asarray(v).reshape(lead) for v in batch.location))
    areas = batch.areas.reshape(lead)
    names = tuple(mapping.area_names)
    p_area = np.stack([(areas == code).mean(axis=-1) for code in range(len(names))], axis=-1)
    tail = (1.0 - level) / 2.0
    intervals, defined = {}, {}
    for name in DIMENSIONS:
        values = getattr(samples, name)
        defined[name] = np.isfinite(values).mean(axis=-1)
        with warnings.catch_warnings():  # a situation whose samples never define the value: NaN, quietly
            warnings.simplefilter("ignore", RuntimeWarning)
            bounds = np.nanquantile(values, [tail, 1.0 - tail], axis=-1)
        intervals[name] = np.moveaxis(bounds, 0, -1)
    return LocationDistribution(samples, areas, names, float(level), intervals, defined, p_area)


@dataclass(frozen=True)
class UncertainDecision:
    """What decide_uncertain chose and why.

    transformation, action_index: the choice; rule: the rule that made it; area: the most probable area;
    p_area: area -> P; actions: candidate transformation -> its action on the point estimate;
    expected_outcome: candidate -> the robot's outcome of that action averaged over the samples against
    the partner model; reason: the same in one sentence; distribution: the LocationDistribution.
    """

    rule: str
    transformation: str
    action_index: int
    area: str
    p_area: dict[str, float]
    actions: dict[str, int]
    expected_outcome: dict[str, float]
    reason: str
    distribution: LocationDistribution

    def to_dict(self) -> dict[str, Any]:
        return {"rule": self.rule, "transformation": self.transformation, "action_index": self.action_index,
                "area": self.area, "p_area": dict(self.p_area), "actions": dict(self.actions),
                "expected_outcome": dict(self.expected_outcome), "reason": self.reason,
                "location": self.distribution.to_dict()}


def _partner_columns(robot: np.ndarray, human: np.ndarray, partner: str | int,
                     conv: Convention) -> np.ndarray:
    """(S,) the partner's column in each sample: by a transformation of its own, or a known column."""
    if isinstance(partner, (int, np.integer)) and not isinstance(partner, bool):
        if not 0 <= int(partner) < robot.shape[-1]:
            raise ValueError(f"partner action {partner} is not a column 0..{robot.shape[-1] - 1}")
        return np.full(robot.shape[0], int(partner))
    if not isinstance(partner, str):
        raise ValueError(f"partner must be a transformation name or a column index, got {partner!r}")
    get_transformation(partner)  # unknown names fail naming the known ones
    return partner_actions(robot, human, partner, None, conv.absolute_max_diff)


def decide_uncertain(
    robot: Any,
    human: Any,
    rule: str = "expected_outcome",
    partner: str | int = "max_own",
    point: tuple[Any, Any] | None = None,
    candidates: Sequence[str] | None = None,
    convention: str | Convention = "kelley",
    mapping: Mapping = DEFAULT_MAPPING,
    tie: str = "partner",
    level: float = 0.9,
) -> UncertainDecision:
    """Decide on one situation known by samples robot, human (S, n, m) (robot = rows), by `rule`.

    partner: how the partner acts in each sample (a transformation name, applied to that sample from
    the partner's side) or a known column index. point: (robot, human) (n, m) the robot's estimate of
    the matrix, on which each transformation picks its action (default: the samples' mean, which for a
    posterior is the posterior mean). candidates: the transformations `expected_outcome` compares
    (default: the mapping's, in area order). tie: the tie rule of those picks (sitrobot.situation.ties).
    """
    if rule not in UNCERTAIN_RULES:
        raise ValueError(f"unknown rule {rule!r}; known: {', '.join(UNCERTAIN_RULES)}")
    check_tie(tie)
    conv = get_convention(convention)
    robot, human = _samples(robot, human)
    if robot.ndim != 3:
        raise ValueError(f"decide_uncertain takes the samples of one situation (S, n, m), got {robot.shape}")
    if point is None:
        point_r, point_h = robot.mean(axis=0), human.mean(axis=0)
    else:
        point_r, point_h = (np.asarray(x, dtype=np.float64) for x in point)
        if point_r.shape != robot.shape[1:] or point_h.shape != robot.shape[1:]:
            raise ValueError(f"the point estimate must be two {robot.shape[1:]} matrices, got "
                             f"{point_r.shape} and {point_h.shape}")
    distribution = location_distribution(robot, human, conv, mapping, level)
    names = distribution.area_names
    p_area = {name: float(distribution.p_area[k]) for k, name in enumerate(names)}
    area = names[int(distribution.most_probable_area)]
    by_area = mapping.transformation(area)
    order = tuple(dict.fromkeys(candidates if candidates is not None
                                else (mapping.transformation(a) for a in names)))
    if not order:
        raise ValueError("no candidate transformations given")
    for name in order:
        get_transformation(name)  # unknown names fail naming the known ones
    columns = _partner_columns(robot, human, partner, conv)
    actions, expected = {}, {}
    for name in dict.fromkeys((*order, by_area)):  # f(area) is reported even when not a candidate
        effective = apply(name, point_r, point_h, conv.absolute_max_diff)
        actions[name] = int(select_actions_tied(effective, point_r, point_h, tie))
        expected[name] = float(robot[np.arange(len(robot)), actions[name], columns].mean())
    against = partner if isinstance(partner, str) else f"column {partner}"
    if rule == "most_probable_area":
        chosen = by_area
        reason = (f"{area} is the most probable area (P = {p_area[area]:.3f}); f({area}) = {chosen}, "
                  f"whose action on the point estimate is row {actions[chosen]}")
    else:
        best = max(expected[name] for name in order)
        tied = [name for name in order if expected[name] == best]
        chosen = by_area if by_area in tied else tied[0]
        others = ", ".join(f"{name} {expected[name]:.3g}" for name in order if name != chosen)
        reason = (f"{chosen} (row {actions[chosen]}) has the highest expected robot outcome, "
                  f"{best:.3g} over {len(robot)} samples against a {against} partner"
                  + (f" ({others})" if others else "")
                  + f"; the most probable area is {area} (P = {p_area[area]:.3f})")
    return UncertainDecision(rule, chosen, actions[chosen], area, p_area, actions, expected, reason,
                             distribution)
