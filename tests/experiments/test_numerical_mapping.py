"""The finer learned f (decision tree) and the partner-aware robot."""

import json

import numpy as np
import pytest

from sitrobot.experiments.mapping import mapping_experiment, run_job
from sitrobot.experiments.numerical import random_matrices
from sitrobot.experiments.partner_model import interact
from sitrobot.experiments.tree_mapping import feature_matrix, fit_tree
from sitrobot.situation import TRANSFORMATION_NAMES, OutcomeMatrix, analyze_batch, decide, decide_batch
from sitrobot.specs import RunOptions


def test_tree_finds_a_planted_split_and_acts_as_a_mapping():
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, size=(4000, 5))
    y = np.zeros((4000, len(TRANSFORMATION_NAMES)))
    y[:, 4] = x[:, 2] >= 0.3  # max_joint pays where beta >= 0.3
    y[:, 8] = x[:, 2] < 0.3  # min_risk elsewhere
    tree = fit_tree(x, y, depth=3, min_leaf=50)
    assert set(tree.leaves) == {"max_joint", "min_risk"}
    assert "beta <" in tree.describe()
    codes = tree.leaf_of(x)
    chosen = np.array([TRANSFORMATION_NAMES.index(tree.leaves[c]) for c in codes])
    assert np.mean(chosen == np.where(x[:, 2] >= 0.3, 4, 8)) > 0.97
    # the truncation to depth 0 is the one best transformation everywhere
    assert len(tree.truncated(0).leaves) == 1
    # usable wherever a Mapping is: decide() and decide_batch() agree
    robot, human = random_matrices(np.random.default_rng(1), 200)
    batch = decide_batch(robot, human, mapping=tree).actions
    assert all(batch[k] == decide(OutcomeMatrix(robot[k], human[k]), mapping=tree).action_index
               for k in range(200))
    assert feature_matrix(analyze_batch(robot, human).location).shape == (200, 5)


def test_partner_aware_robot_learns_and_is_bounded_by_the_best_response():
    types = np.repeat(np.arange(len(TRANSFORMATION_NAMES)), 20)
    rng = np.random.default_rng(2)
    robots, humans = zip(*(random_matrices(rng, len(types)) for _ in range(30)), strict=True)
    run = interact(list(robots), list(humans), types)
    assert np.all(run["max_possible"] >= run["aware"]) and np.all(run["max_possible"] >= run["situation"])
    # by the end the posterior is sure of the true type and the robot plays the best response
    assert np.median(run["posterior_true"][-1]) > 0.99
    assert np.mean(run["aware"][-10:] == run["max_possible"][-10:]) > 0.95
    assert run["aware"][-10:].mean() > run["situation"][-10:].mean()


def test_small_experiment_finer_f_beats_paper_f_and_job_refuses_bad_params(tmp_path):
    results, shown = mapping_experiment(train=20_000, trials=10, matrices=300, depths=[2, 4], min_leaf=100,
                                        partner_trials=10, interactions=15, show_depth=2, seed=1)
    sizes = results["finer_f"]["sizes"]
    assert [s["depth"] for s in sizes] == [2, 4] and sizes[1]["leaves"] > sizes[0]["leaves"]
    assert sizes[1]["mean"] <= results["finer_f"]["max_possible"]["mean"]
    assert sizes[1]["gap_closed"] > 0 and shown
    assert set(results["partner_aware"]["types"]) == set(TRANSFORMATION_NAMES)
    with pytest.raises(ValueError, match="unknown parameter"):
        run_job({"tree": 3}, tmp_path, RunOptions())
    with pytest.raises(ValueError, match="depths must be a non-empty list"):
        mapping_experiment(depths=[])


def test_no_gap_to_close_is_reported_as_none_not_infinity():
    # seed 2008, 2 held-out trials of 1 matrix: the paper's f already plays the best response in both
    results, _ = mapping_experiment(train=100, trials=2, matrices=1, depths=[0], partner_trials=2,
                                    interactions=1, seed=2008)
    finer = results["finer_f"]
    assert finer["paper_f"]["mean"] == finer["max_possible"]["mean"]
    assert finer["sizes"][0]["gap_closed"] is None
    json.dumps(results, allow_nan=False)  # strict JSON: no Infinity / NaN
