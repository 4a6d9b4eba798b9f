"""Outcome matrices learned from experience: a Beta posterior over which action pairs deliver what.

The paper hands the robot its outcome matrix. Here the robot learns it. What is given is what the actions
and objects ARE: an action sends a robot for objects of one class (cleanup: hazards, rescue: victims)
and each person values a delivered object of each class as Figure 1 values it
(sitrobot.situation.figure1: VALUES, TARGET_CLASS). What is NOT given is Figure 1's dependence
structure, i.e. which action pairs actually deliver: for every (condition, robot action, partner action,
object class) the model holds

    theta ~ Beta(a, b),  theta = P(an object of this class that a robot was sent for under this action
                                   pair, in this condition, is delivered),

starting from the same prior in every cell (DEFAULT_PRIOR, Jeffreys' Beta(1/2, 1/2); see below), and
updated by every observed object: a += delivered, b += not delivered. The cells' outcomes follow from
figure1.outcomes (value x count x theta), so a posterior concentrated on Figure 1's own delivery pattern
gives exactly the Figure 1 matrices, and a posterior mean gives the expected matrix. Delivery
probabilities are taken not to depend on how many victims and hazards there are (the counts scale the
outcomes, as in Figure 1).

An object both robots went for (a joint carry) is one object: it counts once. A cell whose class neither
action of the pair targets (victims under cleanup/cleanup) is never observed and never used.

The prior. The robot starts from Jeffreys' prior Beta(1/2, 1/2), the reference prior of a Bernoulli
rate: its density is the square root of the Fisher information, so it says the same thing whatever the
rate is written as (theta, odds, log-odds), while the uniform Beta(1, 1) is flat in theta only and so
already an opinion about the log-odds. It also weighs as one pseudo-observation instead of two: after n
failures and no success the mean is 1/(2n + 2), not 1/(n + 2). That matters here because the physics
makes some rates certain (a lone robot never lifts a heavy object: 0) and the areas of interdependence
space are thresholds on non-linear functions of the rates (alpha_R >= 0.75): a pull toward 1/2 of a
rate that is 0 lowers alpha_R, and the dependent Figure 1 cells with alpha_R just above 0.75 ((1, 2):
0.791, (2, 5): 0.765) then read as l_l (docs/learning.md measures both priors on the same trials).
PRIORS names both; any Beta(a, b) can be given.

    >>> model = DeliveryPosterior()
    >>> model.update(Deliveries.from_trial("dependent", "rescue", "cleanup",
    ...     sent_for={"robot": [("victim_heavy_0", "victim")], "partner": [("hazard_heavy_1", "hazard")]},
    ...     delivered=[]))
    >>> model.mean_matrix("dependent", victims=2, hazards=2).robot.tolist()  # the failed victim: 0.5/2
    [[1.0, 1.0], [0.25, 0.5]]
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.situation.figure1 import ACTIONS, CONDITIONS, OBJECT_CLASSES, TARGET_CLASS, outcomes
from sitrobot.situation.matrix import OutcomeMatrix

Seed = np.random.Generator | np.random.SeedSequence | int  # every draw comes from an explicit seed
FORMAT = "sitrobot.delivery_posterior"
VERSION = 1
# Beta(a, b) priors by name; DEFAULT_PRIOR is the robot's (the module docstring says why)
PRIORS: dict[str, tuple[float, float]] = {"jeffreys": (0.5, 0.5), "uniform": (1.0, 1.0)}
DEFAULT_PRIOR = "jeffreys"


def _index(value: Any, names: tuple[str, ...], what: str) -> int:
    if not isinstance(value, str) or value not in names:
        raise ValueError(f"unknown {what} {value!r}; known: {', '.join(names)}")
    return names.index(value)


@dataclass(frozen=True)
class Deliveries:
    """What one trial tells the model: both actions, and for every object a robot was sent for (once,
    even when both went for it), its class and whether it was delivered.

    objects: ((object id, class, delivered), ...) with class one of OBJECT_CLASSES.
    """

    condition: str
    robot_action: str
    partner_action: str
    objects: tuple[tuple[str, str, bool], ...]

    @classmethod
    def from_trial(cls, condition: str, robot_action: str, partner_action: str,
                   sent_for: Mapping[str, Iterable[tuple[str, str]]], delivered: Iterable[str]) -> Deliveries:
        """From a trial's record: `sent_for` robot name -> [(object id, class), ...] it was sent for;
        `delivered`: the ids of the objects that ended where they belong. An object in both robots'
        lists (a joint carry) is one object."""
        classes: dict[str, str] = {}
        for robot, objects in sent_for.items():
            for object_id, object_class in objects:
                if classes.setdefault(object_id, object_class) != object_class:
                    raise ValueError(f"object {object_id!r} is a {classes[object_id]} for one robot and a "
                                     f"{object_class} for {robot!r}")
        done = set(delivered)
        unknown = sorted(done - set(classes))
        if unknown:
            raise ValueError(f"delivered object(s) {', '.join(map(repr, unknown))} no robot was sent for")
        return cls(condition, robot_action, partner_action,
                   tuple((i, c, i in done) for i, c in classes.items()))


class BetaCounts:
    """Independent Beta posteriors, one per cell of two float arrays of counts `a` and `b` (`shape`),
    each starting from `prior` (a, b): the part every learned model here shares."""

    def __init__(self, shape: tuple[int, ...], prior: tuple[float, float]) -> None:
        a, b = (float(x) for x in prior)
        if not (a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)):
            raise ValueError(f"a Beta prior needs two finite numbers > 0, got {prior!r}")
        self.prior = (a, b)
        self.a = np.full(shape, a)
        self.b = np.full(shape, b)

    def mean(self) -> np.ndarray:
        """Posterior mean of every probability, shaped like `a`."""
        return self.a / (self.a + self.b)

    def sample(self, n: int, rng: Seed) -> np.ndarray:
        """n posterior draws of every probability: (n, *a.shape); rng: a Generator or a seed."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"the number of samples must be an integer >= 1, got {n!r}")
        return np.random.default_rng(rng).beta(self.a, self.b, size=(int(n), *self.a.shape))


class DeliveryPosterior(BetaCounts):
    """Beta posteriors of P(delivered | condition, robot action, partner action, object class).

    `a` and `b` are float arrays (conditions, robot actions, partner actions, classes) in the orders of
    CONDITIONS, ACTIONS, ACTIONS and OBJECT_CLASSES; `trials` counts the updates per (condition, pair).
    `prior` (a, b) of every cell: by default PRIORS[DEFAULT_PRIOR], Jeffreys' Beta(1/2, 1/2).
    """

    def __init__(self, prior: tuple[float, float] = PRIORS[DEFAULT_PRIOR]) -> None:
        shape = (len(CONDITIONS), len(ACTIONS), len(ACTIONS), len(OBJECT_CLASSES))
        super().__init__(shape, prior)
        self.trials = np.zeros(shape[:3], dtype=np.int64)

    # -- learning ----------------------------------------------------------------------------------
    def update(self, deliveries: Deliveries) -> None:
        """Count every object of one trial: a success or a failure of its (condition, pair, class)."""
        c = _index(deliveries.condition, CONDITIONS, "condition")
        i = _index(deliveries.robot_action, ACTIONS, "robot action")
        j = _index(deliveries.partner_action, ACTIONS, "partner action")
        targets = {TARGET_CLASS[ACTIONS[i]], TARGET_CLASS[ACTIONS[j]]}
        counts = np.zeros((len(OBJECT_CLASSES), 2))
        for object_id, object_class, delivered in deliveries.objects:
            k = _index(object_class, OBJECT_CLASSES, "object class")
            if object_class not in targets:
                raise ValueError(f"object {object_id!r} is a {object_class}, but neither {ACTIONS[i]} nor "
                                 f"{ACTIONS[j]} sends a robot for a {object_class}")
            counts[k, 0 if delivered else 1] += 1
        self.a[c, i, j] += counts[:, 0]
        self.b[c, i, j] += counts[:, 1]
        self.trials[c, i, j] += 1

    # -- what it believes (`mean`, `sample`: BetaCounts') ---------------------------------------------
    def mean_matrix(self, condition: str, victims: float, hazards: float) -> OutcomeMatrix:
        """The expected outcome matrix (outcomes are linear in the probabilities: value x count x mean)."""
        c = _index(condition, CONDITIONS, "condition")
        robot, human = outcomes(self.mean()[c], victims, hazards)
        return OutcomeMatrix(robot, human, ACTIONS, ACTIONS)

    def sample_matrices(self, condition: str, victims: float, hazards: float, n: int,
                        rng: Seed) -> tuple[np.ndarray, np.ndarray]:
        """n posterior samples of the robot's and the partner's outcome matrices: two (n, 2, 2) arrays,
        the layout sitrobot.situation.uncertainty takes."""
        c = _index(condition, CONDITIONS, "condition")
        draws = self.sample(n, rng)[:, c]
        return outcomes(draws, victims, hazards)

    # -- files -------------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        cells = []
        for c, condition in enumerate(CONDITIONS):
            for i, robot_action in enumerate(ACTIONS):
                for j, partner_action in enumerate(ACTIONS):
                    for k, object_class in enumerate(OBJECT_CLASSES):
                        cells.append({"condition": condition, "robot_action": robot_action,
                                      "partner_action": partner_action, "class": object_class,
                                      "a": float(self.a[c, i, j, k]), "b": float(self.b[c, i, j, k]),
                                      "trials": int(self.trials[c, i, j])})
        return {"format": FORMAT, "version": VERSION, "prior": list(self.prior), "cells": cells}

    @classmethod
    def from_dict(cls, data: Any) -> DeliveryPosterior:
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise ValueError(f"not a delivery posterior (expected \"format\": \"{FORMAT}\")")
        if data.get("version") != VERSION:
            raise ValueError(f"delivery posterior version {data.get('version')!r} is not {VERSION}")
        prior = data.get("prior")
        if not isinstance(prior, list) or len(prior) != 2:
            raise ValueError("delivery posterior: \"prior\" must be [a, b]")
        model = cls(tuple(prior))  # type: ignore[arg-type]
        cells = data.get("cells")
        if not isinstance(cells, list):
            raise ValueError("delivery posterior: \"cells\" must be a list")
        seen = set()
        for n, cell in enumerate(cells):
            if not isinstance(cell, dict):
                raise ValueError(f"delivery posterior: cell {n} is not an object")
            try:
                key = (_index(cell.get("condition"), CONDITIONS, "condition"),
                       _index(cell.get("robot_action"), ACTIONS, "robot action"),
                       _index(cell.get("partner_action"), ACTIONS, "partner action"),
                       _index(cell.get("class"), OBJECT_CLASSES, "object class"))
            except ValueError as error:
                raise ValueError(f"delivery posterior: cell {n}: {error}") from None
            a, b, trials = cell.get("a"), cell.get("b"), cell.get("trials")
            if not (_positive_number(a) and _positive_number(b)):
                raise ValueError(f"delivery posterior: cell {n}: a and b must be finite numbers > 0, "
                                 f"got {a!r} and {b!r}")
            if isinstance(trials, bool) or not isinstance(trials, int) or trials < 0:
                raise ValueError(f"delivery posterior: cell {n}: trials must be an integer >= 0, "
                                 f"got {trials!r}")
            seen.add(key)
            model.a[key], model.b[key], model.trials[key[:3]] = a, b, trials
        if len(seen) != model.a.size or len(cells) != model.a.size:
            raise ValueError(f"delivery posterior: needs each of the {model.a.size} cells once, "
                             f"got {len(cells)} cells for {len(seen)} distinct ones")
        return model

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=1) + "\n"

    @classmethod
    def from_json(cls, text: str) -> DeliveryPosterior:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise ValueError(f"delivery posterior is not valid JSON: {error}") from None
        return cls.from_dict(data)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the posterior to `path` as JSON, atomically (a crash leaves the old file or the new)."""
        path = Path(path)
        handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent or ".")
        try:
            with os.fdopen(handle, "w") as file:
                file.write(self.to_json())
            os.replace(temporary, path)
        except BaseException:
            Path(temporary).unlink(missing_ok=True)
            raise
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> DeliveryPosterior:
        """Read a posterior `save` wrote; ValueError naming the file and what is wrong otherwise."""
        try:
            text = Path(path).read_text()
        except OSError as error:
            reason = error.strerror or str(error)
            raise ValueError(f"cannot read the delivery posterior {path}: {reason}") from None
        try:
            return cls.from_json(text)
        except ValueError as error:
            raise ValueError(f"{path}: {error}") from None


def _positive_number(value: object) -> bool:
    """A finite int or float (not a bool) above 0."""
    return (isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
            and value > 0)
