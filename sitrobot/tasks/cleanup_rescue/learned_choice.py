"""The autonomous robot's choice from a LEARNED outcome matrix: a delivery posterior and its uncertainty.

Instead of the Figure 1 matrix, the robot holds a `DeliveryPosterior` (sitrobot.situation.learned): Beta
posteriors of which action pairs deliver objects of which class, learned from physical trials. For the
perceived counts V and H it takes

* the point estimate: the posterior mean matrix (outcomes are linear in the delivery probabilities);
* `samples` posterior samples of the matrix, drawn from the trial's own seed, whose location
  distribution (credible intervals, P(area)) the result reports;
* the decision: with strategy "situation" (or a scripted action, whose analysis is still reported),
  `decide_uncertain` by the configured rule -- expected_outcome (the transformation whose action on the
  point estimate has the highest robot outcome averaged over the samples, the operator modelled as
  max_own on each sample) or most_probable_area (f of the most probable area); with a fixed control
  strategy, that transformation on the point estimate.

The Decision handed on (`decision`) is decide() on the point estimate with the chosen transformation, so
the result's location, effective matrix and overlay read as for a given matrix. All algebra is the
situation module's.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.tasks.cleanup_rescue.domain import ACTIONS, CONDITIONS
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

PARTNER_MODEL = "max_own"  # how the robot expects the operator to act on each sample (the paper's human)


@dataclass(frozen=True)
class LearnedDecision:
    """What the learned robot believed and chose.

    matrix: the posterior mean OutcomeMatrix; decision: decide() on it with the chosen transformation;
    uncertain: the UncertainDecision (None for a fixed control strategy); distribution: the location
    distribution of the samples; rule: the rule that chose ("fixed" for a control strategy).
    """

    matrix: Any
    decision: Any
    uncertain: Any
    distribution: Any
    rule: str
    samples: int

    def to_dict(self) -> dict[str, Any]:
        """The result's `learned` part: the point matrix, the rule and its reason, P(area), intervals."""
        out = {"rule": self.rule, "samples": self.samples, "matrix": self.matrix.to_dict(),
               "transformation": self.decision.transformation,
               "action_index": int(self.decision.action_index)}
        if self.uncertain is not None:
            decided = self.uncertain.to_dict()
            out.update(reason=decided["reason"], area=decided["area"], p_area=decided["p_area"],
                       actions=decided["actions"], expected_outcome=decided["expected_outcome"],
                       location=decided["location"])
        else:
            location = self.distribution.to_dict()
            out.update(reason=f"fixed control strategy {self.decision.transformation} on the posterior "
                              "mean matrix", area=location["most_probable_area"], p_area=location["p_area"],
                       location=location)
        return out


@dataclass(frozen=True)
class LearnedSituation:
    """A posterior, how to decide with it, and the seed of this trial's posterior samples."""

    posterior: Any  # sitrobot.situation.DeliveryPosterior
    rule: str = "expected_outcome"
    samples: int = 1000
    seed: np.random.SeedSequence | int = 0
    source: str | None = None  # the file it came from, reported in the result
    sha256: str | None = None  # of that file's bytes

    def decide(self, condition: str, victims: float, hazards: float, strategy: str,
               convention: str = "kelley") -> LearnedDecision:
        """The robot's choice for V victims and H hazards under `strategy` (situation, a fixed
        transformation, or a scripted action: then the situation's decision is reported)."""
        from sitrobot.situation import decide, decide_uncertain, location_distribution

        mean = self.posterior.mean_matrix(condition, victims, hazards)
        robot, human = self.posterior.sample_matrices(condition, victims, hazards, self.samples,
                                                      np.random.default_rng(self.seed))
        if strategy == "situation" or strategy in ACTIONS:
            uncertain = decide_uncertain(robot, human, rule=self.rule, partner=PARTNER_MODEL,
                                         point=(mean.robot, mean.human), convention=convention, tie="partner")
            decision = decide(mean, convention=convention, transformation=uncertain.transformation,
                              tie="partner")
            if int(decision.action_index) != uncertain.action_index:  # one definition of each pick
                raise AssertionError(f"decide() and decide_uncertain() pick different actions for "
                                     f"{uncertain.transformation}")
            return LearnedDecision(mean, decision, uncertain, uncertain.distribution, self.rule, self.samples)
        decision = decide(mean, convention=convention, transformation=strategy, tie="partner")
        distribution = location_distribution(robot, human, convention)
        return LearnedDecision(mean, decision, None, distribution, "fixed", self.samples)

    def describe(self) -> dict[str, Any]:
        """Where the posterior came from (the result's `learned.posterior`)."""
        return {"file": self.source, "sha256": self.sha256,
                "trials": {c: int(n) for c, n in zip(CONDITIONS, self.posterior.trials.sum(axis=(1, 2)),
                                                     strict=True)}}


def file_sha256(path: str | Path) -> str:
    """The SHA-256 of a file's bytes (a run's manifest names the posterior it used by it)."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as error:
        raise UsageError(f"cannot read the delivery posterior {path}: {error.strerror or error}") from None


def load_posterior(path: str | Path):
    """The DeliveryPosterior saved at `path`; UsageError naming the file and what is wrong otherwise."""
    from sitrobot.situation import DeliveryPosterior

    try:
        return DeliveryPosterior.load(path)
    except ValueError as error:
        raise UsageError(str(error)) from None


def learned_situation(config: TrialConfig, seed: np.random.SeedSequence) -> LearnedSituation | None:
    """The learned situation a trial's config asks for (None for a given Figure 1 matrix)."""
    if config.situation != "learned":
        return None
    path = str(config.posterior)
    return LearnedSituation(load_posterior(path), config.decision_rule, config.samples, seed,
                            source=path, sha256=file_sha256(path))
