"""The robot's choice from a learned posterior: its decision, the trial's report, the config's refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest

from sitrobot.cli import main
from sitrobot.errors import UsageError
from sitrobot.experiments.learn_curves import learned_actions
from sitrobot.situation import (
    ACTIONS,
    CONDITIONS,
    OBJECT_CLASSES,
    TARGET_CLASS,
    DeliveryPosterior,
    decide,
    figure1,
)
from sitrobot.tasks.cleanup_rescue.choice import choose
from sitrobot.tasks.cleanup_rescue.learned_choice import LearnedSituation
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig


def figure1_posterior(n: float) -> DeliveryPosterior:
    """A posterior that saw n objects per used cell, delivered as Figure 1 says (all independent pairs,
    the matching dependent ones)."""
    model = DeliveryPosterior()
    for c, condition in enumerate(CONDITIONS):
        for i, robot in enumerate(ACTIONS):
            for j, operator in enumerate(ACTIONS):
                ok = condition == "independent" or i == j
                for k, object_class in enumerate(OBJECT_CLASSES):
                    if object_class in (TARGET_CLASS[robot], TARGET_CLASS[operator]):
                        model.a[c, i, j, k] += n * ok
                        model.b[c, i, j, k] += n * (not ok)
    return model


@pytest.mark.parametrize("condition", CONDITIONS)
@pytest.mark.parametrize(("v", "h"), [(1, 1), (2, 4), (5, 2), (4, 6), (6, 3)])
def test_a_certain_posterior_decides_as_figure_1(condition, v, h):
    situation = LearnedSituation(figure1_posterior(1e6), "most_probable_area", 200, seed=7)
    belief = situation.decide(condition, v, h, "situation")
    given = decide(figure1(condition, v, h), tie="partner")
    assert belief.uncertain.area == given.area
    assert belief.decision.transformation == given.transformation
    assert belief.decision.action_index == given.action_index
    np.testing.assert_allclose(belief.matrix.robot, figure1(condition, v, h).robot, atol=1e-4)


def test_the_decision_is_fixed_by_its_seed():
    model = figure1_posterior(3)
    decide_with = [LearnedSituation(model, "expected_outcome", 300, seed=s).decide("dependent", 2, 5,
                                                                                   "situation")
                   for s in (11, 11, 12)]
    first, again, other = (d.to_dict() for d in decide_with)
    assert first == again
    assert first["p_area"] != other["p_area"]  # other samples, other shares
    assert sum(first["p_area"].values()) == pytest.approx(1.0)
    assert first["rule"] == "expected_outcome" and "expected robot outcome" in first["reason"]


def test_a_fixed_control_acts_on_the_posterior_mean():
    belief = LearnedSituation(figure1_posterior(50), samples=100).decide("dependent", 3, 4, "max_own")
    assert belief.rule == "fixed" and belief.uncertain is None
    assert ACTIONS[belief.decision.action_index] == "cleanup"  # H = 4 > V/2, as on Figure 1
    assert belief.to_dict()["location"]["samples"] == 100


def test_choose_scores_by_figure_1_and_lets_the_operator_act_on_it():
    situation = LearnedSituation(DeliveryPosterior(), "most_probable_area", 200, seed=1)
    choice = choose("dependent", victims=5, hazards=2, strategy="situation", operator="max_own",
                    learned=situation)
    assert choice.matrix == figure1("dependent", 5, 2)  # the realised cell is scored by Figure 1
    assert choice.operator_action == "rescue"
    assert choice.learned is not None and choice.learned.rule == "most_probable_area"
    scripted = choose("dependent", 5, 2, strategy="cleanup", operator="rescue", learned=situation)
    assert (scripted.robot_action, scripted.operator_action) == ("cleanup", "rescue")


@pytest.mark.parametrize(
    ("keywords", "message"),
    [({"situation": "learned"}, "needs a posterior file"),
     ({"posterior": "p.json"}, "used only with situation 'learned'"),
     ({"situation": "guessed"}, "unknown situation 'guessed'; known: figure1, learned"),
     ({"situation": "learned", "posterior": "p.json", "decision_rule": "vote"}, "unknown decision rule"),
     ({"situation": "learned", "posterior": "p.json", "samples": 0}, "samples must be a whole number"),
     ({"situation": "learned", "posterior": "p.json", "rounds": 2}, "plays a single round"),
     ({"operator": "dance"}, "known: max_own, .*random, cleanup, rescue, ")],
)
def test_the_config_refuses_bad_situations(keywords, message):
    with pytest.raises(UsageError, match=message):
        TrialConfig(**keywords)


def test_a_figure1_config_writes_the_manifest_it_always_wrote():
    assert set(TrialConfig().to_dict()) == {"condition", "strategy", "operator", "victims", "hazards",
                                             "perception", "time_limit_s", "convention"}
    learned = TrialConfig(situation="learned", posterior="p.json").to_dict()
    assert learned["situation"] == "learned" and learned["posterior"] == "p.json"


def test_a_trial_with_a_learned_posterior_reports_its_uncertainty(tmp_path, capsys):
    path = figure1_posterior(4).save(tmp_path / "posterior.json")
    code = main(["trial", "--condition", "dependent", "--strategy", "situation", "--victims", "1",
                 "--hazards", "2", "--seed", "5", "--time-limit", "20", "--situation", "learned",
                 "--posterior", str(path), "--rule", "most_probable_area", "--samples", "400", "--json"])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    learned = result["learned"]
    assert result["situation"] == "learned"
    assert learned["posterior"]["file"] == str(path) and len(learned["posterior"]["sha256"]) == 64
    assert learned["rule"] == "most_probable_area" and learned["samples"] == 400
    assert sum(learned["p_area"].values()) == pytest.approx(1.0)
    assert learned["area"] == max(learned["p_area"], key=learned["p_area"].get)
    low, high = learned["location"]["intervals"]["alpha_robot"]
    assert 0.0 <= low < high <= 1.0
    assert learned["reason"].startswith(f"{learned['area']} is the most probable area")
    assert result["robot_action"] == ACTIONS[learned["action_index"]]
    assert result["transformation"] == learned["transformation"]
    # scored by Figure 1 as any trial: the matrix reported as figure1 is Figure 1's
    assert result["matrices"]["figure1"]["robot"] == figure1("dependent", 1, 2).robot.tolist()
    # experiment learn scores a learned robot by the action this trial took, without running it
    scene = {"victims": 1, "hazards": 2, "seed": np.random.SeedSequence(5)}
    actions = learned_actions(DeliveryPosterior.load(path), "dependent", scene, 400, "kelley")
    assert actions["most_probable_area"] == result["robot_action"]


def test_a_learned_trial_names_a_bad_posterior_in_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "something else"}')
    code = main(["trial", "--condition", "dependent", "--strategy", "situation", "--situation", "learned",
                 "--posterior", str(bad)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert str(bad) in err and "not a delivery posterior" in err


def test_the_readable_result_shows_the_belief_and_its_uncertainty():
    from sitrobot.commands.trial import learned_lines

    situation = LearnedSituation(figure1_posterior(4), "most_probable_area", 300, seed=2, source="p.json")
    part = {"posterior": situation.describe(), **situation.decide("dependent", 2, 5, "situation").to_dict()}
    text = "\n".join(learned_lines(part))
    assert "posterior mean of p.json" in text and "independent 0, dependent 0" in text
    assert "P(area) over 300 samples: l_l " in text and "90% credible intervals: alpha_robot [" in text
    assert "rule most_probable_area: " in text
    assert learned_lines(None) == []
