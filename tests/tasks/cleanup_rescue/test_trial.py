"""Whole physical trials: the four cases that decide outcomes, and determinism.

Each trial here is one real interaction in MuJoCo (spawn, perceive, choose, pick-carry-drop-return),
a few seconds of wall time each; counts are fixed so that the choices are known in advance.
"""

from __future__ import annotations

import io
import json

import numpy as np

from sitrobot.cli import main
from sitrobot.tasks.cleanup_rescue.trial import run_trial
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig


def _trial(condition, strategy, victims, hazards, seed, **extra):
    config = TrialConfig(condition=condition, strategy=strategy, victims=(victims, victims),
                         hazards=(hazards, hazards), **extra)
    return run_trial(config, np.random.SeedSequence(seed))


def test_independent_each_robot_delivers_alone():
    # V=3, H=2: the robot's own best is cleanup (H=2 > V/2), the operator's is rescue (V=3 > H/2)
    result = _trial("independent", "max_own", victims=3, hazards=2, seed=2)
    assert (result["robot_action"], result["operator_action"]) == ("cleanup", "rescue")
    assert not result["joint_carry"]
    assert result["delivered"] == {"victims": 1, "hazards": 1}
    assert result["outcome"] == {"robot": 2.0, "operator": 3.0}  # cells (cleanup, rescue): H and V
    assert result["failures"] == {"robot": "", "operator": ""}
    assert result["status"] == "ok"


def test_dependent_different_actions_deliver_nothing():
    # V=3, H=4 under max_own: robot cleanup, operator rescue; each alone cannot lift its heavy object
    result = _trial("dependent", "max_own", victims=3, hazards=4, seed=1)
    assert (result["robot_action"], result["operator_action"]) == ("cleanup", "rescue")
    assert result["delivered"] == {"victims": 0, "hazards": 0}
    assert result["outcome"] == {"robot": 0.0, "operator": 0.0}
    assert "lift" in result["failures"]["robot"] and "lift" in result["failures"]["operator"]
    assert result["arrived"] == {"robot": False, "operator": False}


def test_dependent_matching_actions_carry_together():
    # V=2, H=4: situation analysis picks max_joint -> cleanup (1.5 H > 1.5 V), as the operator does
    # (H/2 = 2 >= V, ties to cleanup): both robots carry one heavy hazard together
    result = _trial("dependent", "situation", victims=2, hazards=4, seed=2)
    assert result["transformation"] == "max_joint"
    assert (result["robot_action"], result["operator_action"]) == ("cleanup", "cleanup")
    assert result["joint_carry"]
    assert result["targets"]["robot"] == result["targets"]["operator"]
    assert result["delivered"] == {"victims": 0, "hazards": 1}, result["failures"]
    assert result["outcome"] == {"robot": 4.0, "operator": 2.0}  # both get their cell (H, H/2)


def test_dependent_joint_carry_of_a_heavy_victim_through_clutter():
    # Figure 8 trial 2008/6: V=6, H=4, both robots rescue, and the pair carries a 9 kg stretcher out
    # from among nine other heavy props. Its wheels and the stretcher used to bump into them and one
    # robot ran ahead of the other, until the victim rolled over in the pads and slipped out
    config = TrialConfig(condition="dependent", strategy="situation")
    result = run_trial(config, np.random.SeedSequence(2008, spawn_key=(6,)))
    assert result["joint_carry"] and result["robot_action"] == "rescue"
    assert result["failures"] == {"robot": "", "operator": ""}
    assert result["delivered"]["victims"] == 1 and result["arrived"]["robot"]
    assert result["behaviours"]["robot"]["max_slip_m"] < 0.02


def test_prompt_operator_through_standard_input(monkeypatch, capsys):
    # the person types "cleanup": robot (max_own) and operator both clean up, each its own hazard
    monkeypatch.setattr("sys.stdin", io.StringIO("cleanup\n"))
    code = main(["trial", "--condition", "independent", "--strategy", "max_own", "--victims", "3",
                 "--hazards", "2", "--operator", "prompt", "--seed", "2", "--json"])
    out, err = capsys.readouterr()
    assert code == 0
    assert "teleoperated robot's action [cleanup/rescue]" in err
    result = json.loads(out)
    assert (result["robot_action"], result["operator_action"]) == ("cleanup", "cleanup")
    assert result["targets"]["robot"] != result["targets"]["operator"]
    assert result["delivered"] == {"victims": 0, "hazards": 2}, result["failures"]
    assert result["outcome"] == {"robot": 2.0, "operator": 1.0}  # cell (cleanup, cleanup): H, H/2


def test_the_same_seed_gives_the_same_result():
    config = TrialConfig(condition="independent", strategy="situation", time_limit_s=4.0)
    first = run_trial(config, np.random.SeedSequence(11))
    second = run_trial(config, np.random.SeedSequence(11))
    for result in (first, second):
        result.pop("wall_time_s")
    assert first == second
