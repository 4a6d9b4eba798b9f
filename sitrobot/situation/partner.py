"""Bayesian inference of the partner's type: which of the nine transformations the partner acts by.

A partner of type t takes, in every situation, the action that transformation t gives it on its own view
of the matrix (`partner_actions`). The robot keeps a belief over the types, predicts the partner's
action distribution

    P(j) = sum_t belief(t) [a partner of type t takes column j],

and after the interaction observes the partner's action and updates the belief: likelihood
1 - epsilon for the types that predicted it, epsilon / (m - 1) for the others (epsilon keeps a partner
who sometimes deviates from being ruled out for good). Its response is the row of greatest expected
outcome sum_j P(j) E[i, j] of whatever effective matrix E it acts on (ties to the lowest index).

The batched functions (`update` ...) are the fixed-type posterior from a uniform prior, on B
robot-partner pairs at once, arrays (B, ...), as the numerical partner-aware robot uses them.
`PartnerBelief` is one robot's belief carried across the interactions with one partner, and it allows
more: a partner who changes its type (a change-point model with hazard rate `hazard`), a partner no type
explains (the hypothesis "random", each action with probability 1/m), and a base prior that puts the
paper's assumption, a max_own partner, first. With hazard = 0, random_weight = 0 and a uniform base it
is the fixed-type posterior.

    >>> from sitrobot.situation import figure1
    >>> belief = PartnerBelief()
    >>> m = figure1("dependent", victims=4, hazards=2)
    >>> round(float(belief.action_distribution(m)[1]), 3)  # P(partner rescues): max_own and 2 others
    0.613
    >>> belief.observe(m, 1)  # it rescued: max_own, max_joint and max_diff share the types' posterior
    >>> round(belief.posterior()["max_own"], 3), round(belief.posterior()["random"], 3)
    (0.725, 0.082)
    >>> fixed = PartnerBelief(hazard=0.0, random_weight=0.0, base=dict.fromkeys(PARTNER_TYPES, 1.0))
    >>> fixed.observe(m, 1)  # the fixed-type posterior from a uniform prior
    >>> round(fixed.posterior()["max_own"], 3)
    0.32
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sitrobot.situation.batch import partner_actions
from sitrobot.situation.matrix import OutcomeMatrix
from sitrobot.situation.transformations import TRANSFORMATION_NAMES

PARTNER_TYPES: tuple[str, ...] = TRANSFORMATION_NAMES
DEFAULT_EPSILON = 0.02  # probability that a partner acts against its type in one interaction
# Probability that the partner changes its type between two interactions: a switch is followed within
# one or two interactions, and a partner of one type is still predicted with probability about 0.95.
DEFAULT_HAZARD = 0.1
RANDOM = "random"  # the hypothesis that no type explains the partner (each action with probability 1/m)
DEFAULT_RANDOM_WEIGHT = 0.1  # its weight in the base prior
# The base prior puts the paper's assumption first: "the human consistently selects the max_own
# transformation". max_own has this share of the types' weight, the other eight share the rest equally.
DEFAULT_MAX_OWN_WEIGHT = 0.5


def default_base(types: tuple[str, ...] = PARTNER_TYPES) -> dict[str, float]:
    """The base prior over `types` (before "random" takes its weight): max_own first (see
    DEFAULT_MAX_OWN_WEIGHT), uniform when max_own is not among them."""
    if "max_own" not in types or len(types) == 1:
        return dict.fromkeys(types, 1.0 / len(types))
    rest = (1.0 - DEFAULT_MAX_OWN_WEIGHT) / (len(types) - 1)
    return {t: DEFAULT_MAX_OWN_WEIGHT if t == "max_own" else rest for t in types}


def type_predictions(robot: np.ndarray, human: np.ndarray, convention: str = "kelley",
                     types: tuple[str, ...] = PARTNER_TYPES) -> np.ndarray:
    """(B, T) int: the column a partner of each type takes in each of B situations (B, n, m)."""
    return np.stack([partner_actions(robot, human, t, convention=convention) for t in types], axis=1)


def uniform_log_prior(batch: int, types: int = len(PARTNER_TYPES)) -> np.ndarray:
    """(B, T) log-probabilities of the uniform prior."""
    return np.full((batch, types), -np.log(types))


def normalise(log_post: np.ndarray) -> np.ndarray:
    """(B, T) probabilities from (B, T) unnormalised log-probabilities."""
    post = np.exp(log_post - log_post.max(axis=1, keepdims=True))
    return post / post.sum(axis=1, keepdims=True)


def action_distribution(post: np.ndarray, predicted: np.ndarray, m: int) -> np.ndarray:
    """(B, m) predicted probability of each partner action from the posterior (B, T) and the types'
    predictions (B, T)."""
    return np.stack([(post * (predicted == j)).sum(axis=1) for j in range(m)], axis=1)


def update(log_post: np.ndarray, predicted: np.ndarray, actual: np.ndarray, m: int,
           epsilon: float = DEFAULT_EPSILON) -> np.ndarray:
    """(B, T) log-posterior after observing the partner's actual actions (B,) of one interaction."""
    if not 0.0 < epsilon < 1.0:
        raise ValueError(f"epsilon must lie strictly between 0 and 1, got {epsilon!r}")
    hit = predicted == np.asarray(actual)[:, None]
    return log_post + np.where(hit, np.log1p(-epsilon), np.log(epsilon / max(m - 1, 1)))


def best_rows(values: np.ndarray, p_col: np.ndarray) -> np.ndarray:
    """(B,) the row of greatest expected value sum_j p_col[j] values[i, j] of each (n, m) matrix."""
    return np.argmax(np.einsum("bij,bj->bi", values, p_col), axis=1)


def check_prior(prior: Mapping[str, float], types: tuple[str, ...] = PARTNER_TYPES,
                optional: tuple[str, ...] = (RANDOM,)) -> dict[str, float]:
    """`prior` normalised, in the order of `types` then `optional` (hypotheses a prior may leave out:
    probability 0), if it gives every one a finite probability >= 0 (and some more than 0); else
    ValueError naming what is wrong."""
    if not isinstance(prior, Mapping):
        raise ValueError(f"a prior must map partner types to probabilities, got {prior!r}")
    names = (*types, *optional)
    unknown, missing = sorted(set(prior) - set(names)), [t for t in types if t not in prior]
    if unknown or missing:
        raise ValueError(f"a prior needs exactly the partner types {', '.join(types)}"
                         + (f" (and may give {', '.join(optional)})" if optional else "")
                         + (f"; unknown: {', '.join(map(str, unknown))}" if unknown else "")
                         + (f"; missing: {', '.join(missing)}" if missing else ""))
    values = []
    for t in names:
        v = prior.get(t, 0.0)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or v < 0:
            raise ValueError(f"the prior of type {t} must be a finite probability >= 0, got {v!r}")
        values.append(float(v))
    total = sum(values)
    if total <= 0:
        raise ValueError("a prior must give some partner type a probability above 0")
    return {t: v / total for t, v in zip(names, values, strict=True)}


class PartnerBelief:
    """One robot's belief about its partner, carried from one interaction to the next.

    The hypotheses are the nine types and, with random_weight > 0, "random": a partner no type explains,
    who takes each of its m actions with probability 1/m. The belief is a forward filter of a
    change-point (hazard-rate) model: before each interaction the partner keeps its hypothesis with
    probability 1 - hazard and redraws it from the base prior with probability hazard (predict step:
    belief <- (1 - hazard) belief + hazard base); after it, the partner's action updates the belief with
    the lapse likelihood (1 - epsilon for the types that predicted it, epsilon / (m - 1) for the others,
    1 / m for "random"). hazard = 0, random_weight = 0 and a uniform base is the fixed-type posterior of
    `update`.

    epsilon: the probability that the partner acts against its type in one interaction.
    hazard: the probability that the partner changes its hypothesis between two interactions (default
        DEFAULT_HAZARD).
    random_weight: the base prior's weight of "random" (default DEFAULT_RANDOM_WEIGHT); the types share
        the rest as `base` says.
    base: {type: weight} of the base prior over the types (None: `default_base`, max_own first); the
        belief starts from it and the predict step mixes it in.
    convention: the situation module's convention (how max_diff is read for a max_diff partner).
    prior: {hypothesis: probability} to start from (a posterior carried over from earlier interactions
        with the same partner; see `check_prior`; "random" may be left out); None: the base prior.
    """

    def __init__(self, epsilon: float = DEFAULT_EPSILON, convention: str = "kelley",
                 types: tuple[str, ...] = PARTNER_TYPES, prior: Mapping[str, float] | None = None,
                 hazard: float = DEFAULT_HAZARD, random_weight: float = DEFAULT_RANDOM_WEIGHT,
                 base: Mapping[str, float] | None = None):
        if not 0.0 < epsilon < 1.0:
            raise ValueError(f"epsilon must lie strictly between 0 and 1, got {epsilon!r}")
        for what, value in (("hazard", hazard), ("random_weight", random_weight)):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value < 1.0:
                raise ValueError(f"{what} must lie in [0, 1), got {value!r}")
        self.epsilon, self.hazard, self.random_weight = float(epsilon), float(hazard), float(random_weight)
        self.convention = convention
        self.types = tuple(types)
        self.hypotheses = (*self.types, RANDOM) if self.random_weight > 0 else self.types
        if base is None:
            base = default_base(self.types)
        weights = np.array(list(check_prior(base, self.types, ()).values())) * (1.0 - self.random_weight)
        self.base = np.append(weights, self.random_weight) if self.random_weight > 0 else weights
        if prior is None:
            p = self.base
        else:
            optional = (RANDOM,) if self.random_weight > 0 else ()
            p = np.array(list(check_prior(prior, self.types, optional).values()))  # hypotheses order
        # a type whose probability underflowed to 0 over many interactions keeps the smallest weight a
        # float holds, so that a partner who changes can still be recognised
        self.log_post = np.log(np.maximum(p, np.finfo(np.float64).tiny))[None]

    def predictions(self, matrix: OutcomeMatrix) -> np.ndarray:
        """(T,) the partner's action under each type in this situation."""
        return type_predictions(matrix.robot[None], matrix.human[None], self.convention, self.types)[0]

    def predicted(self) -> np.ndarray:
        """(H,) the belief before the next interaction: the predict step of the change-point model."""
        post = normalise(self.log_post)[0]
        return (1.0 - self.hazard) * post + self.hazard * self.base

    def action_distribution(self, matrix: OutcomeMatrix) -> np.ndarray:
        """(m,) the predicted probability of each of the partner's actions in the next interaction."""
        m = matrix.shape[1]
        belief = self.predicted()
        t = len(self.types)
        p = action_distribution(belief[None, :t], self.predictions(matrix)[None], m)[0]
        return p + (belief[t] / m if len(belief) > t else 0.0)

    def best_response(self, matrix: OutcomeMatrix, effective: np.ndarray) -> int:
        """The row of `effective` (n, m) of greatest expected value under the predicted partner actions."""
        p_col = self.action_distribution(matrix)
        return int(best_rows(np.asarray(effective, dtype=np.float64)[None], p_col[None])[0])

    def observe(self, matrix: OutcomeMatrix, partner_action: int) -> None:
        """Predict step, then update the belief with the partner's action (column index) in this situation."""
        m = matrix.shape[1]
        if not 0 <= int(partner_action) < m:
            raise ValueError(f"partner action {partner_action!r} is not a column index 0..{m - 1}")
        t = len(self.types)
        prior = np.log(np.maximum(self.predicted(), np.finfo(np.float64).tiny))[None]
        typed = update(prior[:, :t], self.predictions(matrix)[None], np.array([int(partner_action)]), m,
                       self.epsilon)
        log_post = np.concatenate([typed, prior[:, t:] - np.log(m)], axis=1)
        self.log_post = np.log(normalise(log_post))

    @property
    def informed(self) -> bool:
        """Whether the belief has learned anything: it differs from its base prior (it has observed the
        partner, or it started from a prior of its own)."""
        return bool(np.abs(normalise(self.log_post)[0] - self.base).max() > 1e-9)

    def posterior(self) -> dict[str, float]:
        """{hypothesis: probability} after the last interaction (before the next predict step), in
        `hypotheses` order (PARTNER_TYPES, then "random")."""
        return dict(zip(self.hypotheses, normalise(self.log_post)[0].tolist(), strict=True))
