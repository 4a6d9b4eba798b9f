"""Bayesian inference of the partner's type: which of the nine transformations the partner acts by.

A partner of type t takes, in every situation, the action that transformation t gives it on its own view
of the matrix (`partner_actions`). The robot keeps a posterior over the types (prior uniform), predicts
the partner's action distribution

    P(j) = sum_t posterior(t) [a partner of type t takes column j],

and after the interaction observes the partner's action and updates the posterior: likelihood
1 - epsilon for the types that predicted it, epsilon / (m - 1) for the others (epsilon keeps a partner
who sometimes deviates, or changes its type, from being ruled out for good). Its response is the row of
greatest expected outcome sum_j P(j) E[i, j] of whatever effective matrix E it acts on (ties to the
lowest index).

The batched functions work on B robot-partner pairs at once, arrays (B, ...); `PartnerBelief` is one
robot's belief carried across the interactions of a repeated interaction.

    >>> from sitrobot.situation import figure1
    >>> belief = PartnerBelief()
    >>> m = figure1("dependent", victims=4, hazards=2)
    >>> round(float(belief.action_distribution(m)[1]), 3)  # P(partner rescues): 3 of 9 types would
    0.333
    >>> belief.observe(m, 1)  # it rescued: max_own, max_joint and max_diff share the posterior
    >>> round(belief.posterior()["max_own"], 3)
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


def check_prior(prior: Mapping[str, float], types: tuple[str, ...] = PARTNER_TYPES) -> dict[str, float]:
    """`prior` normalised, in `types` order, if it gives every type a finite probability >= 0 (and some
    type more than 0); else ValueError naming what is wrong."""
    if not isinstance(prior, Mapping):
        raise ValueError(f"a prior must map partner types to probabilities, got {prior!r}")
    unknown, missing = sorted(set(prior) - set(types)), [t for t in types if t not in prior]
    if unknown or missing:
        raise ValueError(f"a prior needs exactly the partner types {', '.join(types)}"
                         + (f"; unknown: {', '.join(map(str, unknown))}" if unknown else "")
                         + (f"; missing: {', '.join(missing)}" if missing else ""))
    values = []
    for t in types:
        v = prior[t]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or v < 0:
            raise ValueError(f"the prior of type {t} must be a finite probability >= 0, got {v!r}")
        values.append(float(v))
    total = sum(values)
    if total <= 0:
        raise ValueError("a prior must give some partner type a probability above 0")
    return {t: v / total for t, v in zip(types, values, strict=True)}


class PartnerBelief:
    """One robot's posterior over its partner's type, carried from one interaction to the next.

    epsilon: the probability that the partner acts against its type in one interaction.
    convention: the situation module's convention (how max_diff is read for a max_diff partner).
    prior: {type: probability} to start from (a posterior carried over from earlier interactions with the
        same partner; see `check_prior`); None: uniform.
    """

    def __init__(self, epsilon: float = DEFAULT_EPSILON, convention: str = "kelley",
                 types: tuple[str, ...] = PARTNER_TYPES, prior: Mapping[str, float] | None = None):
        if not 0.0 < epsilon < 1.0:
            raise ValueError(f"epsilon must lie strictly between 0 and 1, got {epsilon!r}")
        self.epsilon = float(epsilon)
        self.convention = convention
        self.types = tuple(types)
        if prior is None:
            self.log_post = uniform_log_prior(1, len(self.types))
        else:
            p = np.array(list(check_prior(prior, self.types).values()))  # in self.types order
            # a type whose probability underflowed to 0 over many interactions keeps the smallest weight
            # a float holds, so that a partner who changes can still be recognised
            self.log_post = np.log(np.maximum(p, np.finfo(np.float64).tiny))[None]

    def predictions(self, matrix: OutcomeMatrix) -> np.ndarray:
        """(T,) the partner's action under each type in this situation."""
        return type_predictions(matrix.robot[None], matrix.human[None], self.convention, self.types)[0]

    def action_distribution(self, matrix: OutcomeMatrix) -> np.ndarray:
        """(m,) the predicted probability of each of the partner's actions."""
        m = matrix.shape[1]
        return action_distribution(normalise(self.log_post), self.predictions(matrix)[None], m)[0]

    def best_response(self, matrix: OutcomeMatrix, effective: np.ndarray) -> int:
        """The row of `effective` (n, m) of greatest expected value under the predicted partner actions."""
        p_col = self.action_distribution(matrix)
        return int(best_rows(np.asarray(effective, dtype=np.float64)[None], p_col[None])[0])

    def observe(self, matrix: OutcomeMatrix, partner_action: int) -> None:
        """Update the posterior with the partner's action (column index) in this situation."""
        m = matrix.shape[1]
        if not 0 <= int(partner_action) < m:
            raise ValueError(f"partner action {partner_action!r} is not a column index 0..{m - 1}")
        self.log_post = update(self.log_post, self.predictions(matrix)[None], np.array([int(partner_action)]),
                               m, self.epsilon)

    def posterior(self) -> dict[str, float]:
        """{type: probability}, in PARTNER_TYPES order."""
        return dict(zip(self.types, normalise(self.log_post)[0].tolist(), strict=True))
