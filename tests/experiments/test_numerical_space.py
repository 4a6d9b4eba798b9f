"""Figure 9 experiment: bounds, statistics, the paper's claim on a small run."""

import numpy as np
import pytest

from sitrobot.experiments.space import STRATEGIES, space, strategy_outcomes, trial_matrices


def test_max_possible_bounds_every_strategy_on_every_matrix_and_trial():
    robot, human = trial_matrices(seed=4, trials=3, matrices=500)
    outcomes = strategy_outcomes(robot, human, "kelley")
    for name in STRATEGIES:
        assert np.all(outcomes["max_possible"] >= outcomes[name]), name
    results = space(trials=12, matrices=300, seed=4)
    per_trial = results["per_trial"]
    for name in STRATEGIES:
        assert np.all(np.array(per_trial["max_possible"]) >= np.array(per_trial[name])), name


def test_trials_have_their_own_seeds_and_results_repeat():
    a = space(trials=4, matrices=50, seed=9)
    b = space(trials=6, matrices=50, seed=9)
    assert a == space(trials=4, matrices=50, seed=9)
    # trial k depends on its child seed only: the first trials agree whatever the number of trials
    assert a["per_trial"]["situation"] == b["per_trial"]["situation"][:4]
    robot4, _ = trial_matrices(9, 4, 50)
    robot6, _ = trial_matrices(9, 6, 50)
    assert np.array_equal(robot4, robot6[:200]) and not np.array_equal(robot6[:50], robot6[50:100])


def test_situation_beats_the_controls_on_a_small_run():
    results = space(trials=30, matrices=400, seed=2008)
    s = results["strategies"]
    for control in ("max_own", "min_diff", "max_joint", "min_risk"):
        assert s["situation"]["mean"] > s[control]["mean"]
        assert 0 <= s[control]["p_vs_situation"] < 0.01
    assert results["claims"]["max_possible_at_least_situation_in_every_trial"]


def test_bad_parameters():
    with pytest.raises(ValueError, match="trials must be an integer >= 2"):
        space(trials=1)
