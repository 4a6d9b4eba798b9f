"""Repeated interaction in physics: rounds on what is left in the disaster area, their records, their end."""

from __future__ import annotations

import json

import numpy as np
import pytest

from sitrobot.cli import main
from sitrobot.interaction.record import FIRST_ROUND_KEYS, trial_rounds
from sitrobot.tasks.cleanup_rescue.trial import run_trial
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig


def _trial(rounds, **extra):
    keywords = dict(condition="independent", strategy="max_own", victims=(1, 1), hazards=(2, 2))
    keywords.update(extra)
    return run_trial(TrialConfig(rounds=rounds, **keywords), np.random.SeedSequence(2))


@pytest.fixture(scope="module")
def three_rounds():
    return _trial(3)


def test_rounds_go_on_with_what_is_left_until_the_area_is_empty(three_rounds):
    # V=1, H=2 under max_own: both clean up a light hazard each (operator: H/2 >= V); then only the
    # victim is left, both go to rescue it, one carries it; the area is empty after two rounds
    result = three_rounds
    rounds = result["rounds"]
    assert [r["round"] for r in rounds] == [1, 2] and result["ended"] == "area empty"
    assert [(r["robot_action"], r["operator_action"]) for r in rounds] == [("cleanup", "cleanup"),
                                                                              ("rescue", "rescue")]
    assert rounds[0]["delivered"] == {"victims": 0, "hazards": 2}, rounds[0]["failures"]
    # the delivered hazards left the area physically: the second round perceives only the victim
    assert rounds[1]["perceived"] == {"victims": 1, "hazards": 0}
    assert rounds[1]["matrices"]["figure1"]["robot"] == [[0.0, 0.0], [0.5, 0.5]]
    assert rounds[1]["delivered"] == {"victims": 1, "hazards": 0}, rounds[1]["failures"]
    assert rounds[0]["ended_s"] <= rounds[1]["started_s"] < rounds[1]["ended_s"] <= result["sim_time_s"]
    # both went for the one victim: the autonomous robot claims first, the operator finds none left
    assert rounds[1]["outcome"] == {"robot": 0.5, "operator": 0.0}
    assert "no victim left" in rounds[1]["failures"]["operator"]
    assert result["totals"] == {"rounds": 2, "delivered": {"victims": 1, "hazards": 2},
                                "outcome": {"robot": 2.0 + 0.5, "operator": 1.0}}
    assert all(r["operator_type"] == "max_own" for r in rounds)


def test_round_one_is_the_single_interaction(three_rounds):
    single = _trial(1)
    assert "rounds" not in single and "totals" not in single  # the paper's trial keeps its keys
    for key in FIRST_ROUND_KEYS:
        assert three_rounds["rounds"][0][key] == single[key] == three_rounds[key], key
    assert trial_rounds(single)[0]["outcome"] == single["outcome"]


def test_the_time_limit_cuts_the_rounds_and_the_partner_model_reports_its_belief():
    # 25 s per round, 75 s in all: the first round (~40 s) ends, the second is cut
    result = _trial(3, strategy="partner_model", operator="random", time_limit_s=25.0,
                    victims=(2, 2), hazards=(2, 2))
    assert result["ended"] == "time limit" and len(result["rounds"]) == 2
    last = result["rounds"][-1]
    assert "time limit (75 s)" in (last["failures"]["robot"] + last["failures"]["operator"])
    assert result["sim_time_s"] == pytest.approx(75.0, abs=0.06)
    for r in result["rounds"]:
        belief = r["belief"]
        assert np.isclose(sum(belief["posterior"].values()), 1.0)
        assert r["operator_type"] is None
    assert result["rounds"][1]["belief"]["prior"] == result["rounds"][0]["belief"]["posterior"]
    again = _trial(3, strategy="partner_model", operator="random", time_limit_s=25.0,
                   victims=(2, 2), hazards=(2, 2))
    for r in (result, again):
        r.pop("wall_time_s")
    assert again == result  # the random operator is seeded by the trial


def test_the_command_line_refuses_bad_rounds_and_operators(capsys):
    base = ["trial", "--condition", "dependent", "--strategy", "partner_model"]
    assert main([*base, "--rounds", "0"]) == 2
    assert "--rounds must be a whole number of rounds within 1..100, got 0" in capsys.readouterr().err
    assert main([*base, "--operator", "switch:max_own,7"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "operator switch needs three parts" in err


def test_the_command_line_prints_the_rounds(capsys):
    code = main(["trial", "--condition", "independent", "--strategy", "max_own", "--victims", "1",
                 "--hazards", "2", "--seed", "2", "--rounds", "2", "--json"])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    assert len(result["rounds"]) == 2 and result["ended"] == "rounds"  # the last round allowed was played
