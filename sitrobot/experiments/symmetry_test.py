"""f_delta against the paper's f on held-out random matrices, Figure 9's protocol, per partner type.

Each trial presents `matrices` random 2x2 matrices (trial k from SeedSequence(seed).spawn(trials)[k],
as sitrobot.experiments.space does); a trial's net outcome is the sum of the robot's outcomes. Against
a partner of each of the nine types the robot plays:

    paper_f          the paper's f (three areas, fitted against a max_own partner)
    f_delta          f_delta fitted against a max_own partner: the paper's assumption, delta read too
    f_area_partner   the paper's three areas with f refitted to this partner type (no delta)
    f_delta_partner  f_delta fitted to this partner type
    max_possible     the best response to the partner's actual action (the upper bound)

Compared per trial (paired): f_delta - paper_f (symmetry, partner-blind), f_delta_partner - paper_f
(symmetry and knowing the partner), f_delta_partner - f_area_partner (what delta adds once the partner
is known): mean, 95% interval and paired t-test p-value of the per-trial differences, and the share
of the gap between the second strategy and max_possible that the first closes.

`held_out_gains` measures the table's claim cell by cell on the same held-out matrices: in each
(area, delta bin) cell, per partner type, the mean gain per matrix of the cell's best transformation
over the area's best, where the table's in-sample gain is biased upward by picking the best of nine.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sitrobot.experiments.numerical import best_response, outcome
from sitrobot.experiments.space import trial_matrices
from sitrobot.experiments.stats import mean_ci95, paired_p
from sitrobot.experiments.symmetry_table import PARTNER_TYPES, outcomes_against, robot_actions
from sitrobot.situation import (
    DEFAULT_MAPPING,
    DeltaMapping,
    Mapping,
    analyze_batch,
    decide_batch,
    partner_actions,
)

STRATEGIES: tuple[str, ...] = ("max_possible", "paper_f", "f_delta", "f_area_partner", "f_delta_partner")
COMPARISONS: tuple[tuple[str, str], ...] = (("f_delta", "paper_f"), ("f_delta_partner", "paper_f"),
                                            ("f_delta_partner", "f_area_partner"))


def comparison_name(a: str, b: str) -> str:
    return f"{a} - {b}"


def held_out_matrices(seed: int, trials: int, matrices: int) -> tuple[np.ndarray, np.ndarray]:
    """The test's matrices, (trials * matrices, 2, 2) each, trial k from its own child seed."""
    return trial_matrices(seed, trials, matrices)


def held_out_gains(robot: np.ndarray, human: np.ndarray, cells: DeltaMapping, best: np.ndarray,
                   area_best: np.ndarray, convention: str) -> np.ndarray:
    """(partners, cells, 4): mean, 95% CI half-width, p-value and count of the per-matrix gain of the
    cell's best over the area's best (transformation indices (partners, cells)) on held-out matrices.
    A cell holding fewer than 2 of them gets NaN; where best and area_best agree the gain is 0."""
    mine = robot_actions(robot, human, convention)
    codes = analyze_batch(robot, human, convention, mapping=cells).areas
    in_cell = [np.flatnonzero(codes == c) for c in range(len(cells.area_names))]
    gains = np.full((len(PARTNER_TYPES), len(cells.area_names), 4), np.nan)
    for p, partner in enumerate(PARTNER_TYPES):  # one partner type at a time: 9 outcomes per matrix
        values = outcomes_against(robot, mine, partner_actions(robot, human, partner, convention=convention))
        for c, here in enumerate(in_cell):
            if best[p, c] == area_best[p, c]:
                gains[p, c] = (0.0, 0.0, 1.0, len(here))
            elif len(here) >= 2:
                a, b = values[best[p, c], here], values[area_best[p, c], here]
                mean, ci, n = mean_ci95(a - b)
                gains[p, c] = (mean, ci, paired_p(a, b), n)
    return gains


def held_out_test(f_delta: dict[str, DeltaMapping], f_area: dict[str, Mapping], robot: np.ndarray,
                  human: np.ndarray, trials: int, matrices: int, convention: str) -> dict[str, Any]:
    """Per partner type: each strategy's net outcome per trial and the paired comparisons; robot and
    human are the held_out_matrices of `trials` x `matrices`."""
    actions: dict[int, np.ndarray] = {}  # id(mapping) -> robot actions, so each mapping decides once

    def act(mapping: Any) -> np.ndarray:
        if id(mapping) not in actions:
            actions[id(mapping)] = decide_batch(robot, human, convention, mapping=mapping).actions
        return actions[id(mapping)]

    def per_trial(values: np.ndarray) -> np.ndarray:
        return values.reshape(trials, matrices).sum(axis=1)

    report = {}
    for partner in PARTNER_TYPES:
        theirs = partner_actions(robot, human, partner, convention=convention)
        nets = {"max_possible": per_trial(best_response(robot, theirs))}
        for name, mapping in (("paper_f", DEFAULT_MAPPING), ("f_delta", f_delta["max_own"]),
                              ("f_area_partner", f_area[partner]), ("f_delta_partner", f_delta[partner])):
            nets[name] = per_trial(outcome(robot, act(mapping), theirs))
        strategies = {}
        for name in STRATEGIES:
            mean, ci, n = mean_ci95(nets[name])
            strategies[name] = {"mean": mean, "ci95": ci, "n": n}
        comparisons = {}
        for a, b in COMPARISONS:
            mean, ci, n = mean_ci95(nets[a] - nets[b])
            gap = nets["max_possible"].mean() - nets[b].mean()  # what b leaves to the best response
            comparisons[comparison_name(a, b)] = {
                "mean": mean, "ci95": ci, "p": paired_p(nets[a], nets[b]),
                "gap_closed": float(mean / gap) if gap > 0 else None,
                "trials_better": int((nets[a] > nets[b]).sum()),
                "trials_worse": int((nets[a] < nets[b]).sum())}
        report[partner] = {"strategies": strategies, "comparisons": comparisons,
                           "per_trial": {name: nets[name].tolist() for name in STRATEGIES}}
    return {"partners": report, "trials": trials, "matrices": matrices}
