"""A partner-aware robot: it learns its partner's transformation from earlier interactions.

The paper assumes nothing about the partner and expects performance to "increase drastically as
additional, partner specific, information is provided". This robot keeps a Bayesian posterior over the
nine transformations the partner might act by (`sitrobot.situation.partner`: prior uniform, likelihood
1 - epsilon for the types that predicted the partner's action, epsilon / (m - 1) for the others). In each
interaction it takes the row of greatest expected own outcome sum_j P(j) R[i, j] under the predicted
partner action distribution P (ties to the lowest index), then observes the partner's action and updates.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sitrobot.experiments.numerical import best_response, outcome
from sitrobot.situation import TRANSFORMATION_NAMES, decide_batch
from sitrobot.situation.partner import (
    action_distribution,
    best_rows,
    normalise,
    type_predictions,
    uniform_log_prior,
    update,
)


def interact(robots: list[np.ndarray], humans: list[np.ndarray], partner_types: np.ndarray,
             convention: str = "kelley", epsilon: float = 0.02) -> dict[str, np.ndarray]:
    """Run K interactions for B robot-partner pairs at once.

    robots[k], humans[k]: (B, 2, 2) matrices of interaction k; partner_types: (B,) indices into
    TRANSFORMATION_NAMES. Returns arrays (K, B): the aware robot's, the situation robot's and the best
    response's outcomes, and the posterior probability of the true type after each interaction.
    """
    b = len(partner_types)
    log_post = uniform_log_prior(b, len(TRANSFORMATION_NAMES))
    rows = np.arange(b)
    names = ("aware", "situation", "max_possible", "posterior_true")
    out: dict[str, list[Any]] = {name: [] for name in names}
    for robot, human in zip(robots, humans, strict=True):
        m = robot.shape[2]
        predicted = type_predictions(robot, human, convention, TRANSFORMATION_NAMES)  # (B, types)
        actual = predicted[rows, partner_types]
        aware = best_rows(robot, action_distribution(normalise(log_post), predicted, m))
        out["aware"].append(outcome(robot, aware, actual))
        out["situation"].append(outcome(robot, decide_batch(robot, human, convention).actions, actual))
        out["max_possible"].append(best_response(robot, actual))
        log_post = update(log_post, predicted, actual, m, epsilon)
        out["posterior_true"].append(normalise(log_post)[rows, partner_types])
    return {name: np.stack(values) for name, values in out.items()}
