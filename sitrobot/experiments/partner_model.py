"""A partner-aware robot: it learns its partner's transformation from earlier interactions.

The paper assumes nothing about the partner and expects performance to "increase drastically as
additional, partner specific, information is provided". This robot keeps a Bayesian posterior over the
nine transformations the partner might act by (prior uniform). In each interaction it predicts the
partner's action distribution P(j) = sum_t posterior(t) [partner of type t takes column j], takes the
row of greatest expected outcome sum_j P(j) R[i, j] (ties to the lowest index), then observes the
partner's action and updates: likelihood 1 - epsilon for types that predicted it, epsilon / (m - 1)
for the others (epsilon keeps a partner who sometimes deviates from being ruled out for good).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sitrobot.experiments.numerical import best_response, outcome
from sitrobot.situation import TRANSFORMATION_NAMES, decide_batch
from sitrobot.situation.batch import partner_actions


def interact(robots: list[np.ndarray], humans: list[np.ndarray], partner_types: np.ndarray,
             convention: str = "kelley", epsilon: float = 0.02) -> dict[str, np.ndarray]:
    """Run K interactions for B robot-partner pairs at once.

    robots[k], humans[k]: (B, 2, 2) matrices of interaction k; partner_types: (B,) indices into
    TRANSFORMATION_NAMES. Returns arrays (K, B): the aware robot's, the situation robot's and the best
    response's outcomes, and the posterior probability of the true type after each interaction.
    """
    b = len(partner_types)
    types = len(TRANSFORMATION_NAMES)
    log_post = np.full((b, types), -np.log(types))
    rows = np.arange(b)
    names = ("aware", "situation", "max_possible", "posterior_true")
    out: dict[str, list[Any]] = {name: [] for name in names}
    for robot, human in zip(robots, humans, strict=True):
        m = robot.shape[2]
        predicted = np.stack([partner_actions(robot, human, t, convention=convention)
                              for t in TRANSFORMATION_NAMES], axis=1)  # (B, types)
        actual = predicted[rows, partner_types]
        post = np.exp(log_post - log_post.max(axis=1, keepdims=True))
        post /= post.sum(axis=1, keepdims=True)
        p_col = np.stack([(post * (predicted == j)).sum(axis=1) for j in range(m)], axis=1)  # (B, m)
        expected = np.einsum("bij,bj->bi", robot, p_col)
        aware = np.argmax(expected, axis=1)
        out["aware"].append(outcome(robot, aware, actual))
        out["situation"].append(outcome(robot, decide_batch(robot, human, convention).actions, actual))
        out["max_possible"].append(best_response(robot, actual))
        hit = predicted == actual[:, None]
        log_post += np.where(hit, np.log1p(-epsilon), np.log(epsilon / max(m - 1, 1)))
        post = np.exp(log_post - log_post.max(axis=1, keepdims=True))
        post /= post.sum(axis=1, keepdims=True)
        out["posterior_true"].append(post[rows, partner_types])
    return {name: np.stack(values) for name, values in out.items()}
