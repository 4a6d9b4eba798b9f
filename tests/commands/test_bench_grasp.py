"""`sitrobot bench grasp`: refused input, and (slow) one trial of each kind with the documented keys."""

import json

import pytest

from sitrobot.cli import main


def test_bad_counts_are_one_line_errors(capsys):
    assert main(["bench", "grasp", "--trials", "0"]) == 2
    assert capsys.readouterr().err.strip() == "sitrobot bench: error: --trials must be >= 1, got 0"
    assert main(["bench", "grasp", "--jobs", "0"]) == 2
    assert "--jobs must be at least 1" in capsys.readouterr().err
    assert main(["bench", "grasp", "--seeds", "0,x"]) == 2
    assert capsys.readouterr().err.strip() == (
        "sitrobot bench: error: --seeds must be whole numbers separated by commas, got 'x'")
    assert main(["bench", "grasp", "--seeds", "1,1"]) == 2
    assert "--seeds must be distinct" in capsys.readouterr().err


@pytest.mark.slow
def test_one_trial_of_each_kind_reports_the_documented_keys(capsys):
    assert main(["bench", "grasp", "--trials", "1", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["grasp_mode"] == "friction"
    assert result["pickup_success_rate"] == 1.0 and result["pickups"] == 2
    assert result["joint_carry_success_rate"] == 1.0
    assert result["solo_heavy_lift_success_rate"] == 0.0
    assert 0 < result["max_carry_slip_m"] < 0.01
    assert set(result["mean_sim_time_s"]) == {"pickup", "joint_carry", "solo_heavy"}
    assert result["warnings"] == 0
    assert 0 < result["peak_grasp_force_n"] < result["grasp_force_bound_n"] == 140.3


@pytest.mark.slow
def test_several_seeds_give_figures_per_seed_and_pooled(capsys):
    assert main(["bench", "grasp", "--trials", "1", "--seeds", "3,4", "--jobs", "2", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["seeds"] == [3, 4] and set(result["per_seed"]) == {"3", "4"}
    assert result["pooled"]["pickups"] == 4 and result["pooled"]["joint_carries"] == 2
    per_seed = result["per_seed"].values()
    assert result["pooled"]["max_carry_slip_m"] == max(s["max_carry_slip_m"] for s in per_seed)
