"""Robot strategies: fixed transformations, situation analysis and the partner-modelling robot."""

from __future__ import annotations

import doctest

import numpy as np
import pytest

import sitrobot.interaction.strategies as strategies
from sitrobot.errors import UsageError
from sitrobot.interaction import ExternalChooser, make_chooser, make_operator, make_strategy
from sitrobot.interaction.view import round_view
from sitrobot.situation import TRANSFORMATION_NAMES, decide

CELLS = [(v, h) for v in range(1, 7) for h in range(1, 7)]


def test_the_module_examples_hold():
    assert doctest.testmod(strategies).failed == 0


@pytest.mark.parametrize("name", ("situation", *TRANSFORMATION_NAMES))
def test_fixed_and_situation_strategies_are_decide(name):
    robot = make_strategy(name)
    for v, h in CELLS:
        view = round_view(1, "dependent", v, h)
        fixed = None if name == "situation" else name
        expected = decide(view.matrix, transformation=fixed, tie="partner")  # the physical trials' rule
        assert robot.decide(view).action_index == expected.action_index
        assert robot.observe(view, "rescue") == {}


def _coordination(strategy, operator, rounds=6, trials=100, seed=0, after=0):
    """Rounds per trial, after the first `after`, in which both robots chose the same action (dependent:
    only then outcomes), each round's counts drawn afresh."""
    rng = np.random.default_rng(seed)
    matches = 0
    for _ in range(trials):
        chooser = make_chooser(strategy, operator)
        for r in range(1, rounds + 1):
            v, h = CELLS[rng.integers(len(CELLS))]
            choice = chooser.choose(round_view(r, "dependent", v, h)).choice
            matches += r > after and choice.robot_action == choice.operator_action
    return matches / trials


@pytest.mark.parametrize("operator", ["max_other", "min_risk"])
def test_partner_model_learns_operators_that_situation_analysis_misreads(operator):
    # Figure 1, dependent: situation analysis presumes a partner who acts for the pair (or max_own, on
    # ties), which these operators are not; over six rounds the partner model learns what they are
    # (it acts as situation analysis until its prediction is confident, which costs it the first rounds)
    assert _coordination("partner_model", operator) > _coordination("situation", operator) + 1.0


@pytest.mark.parametrize("operator", ["max_own", "max_joint"])
def test_once_it_has_learned_partner_model_coordinates_at_least_as_often(operator):
    # rounds 4-6: after three observations it predicts these operators at least as well as the
    # paper's analysis does from the start (its uniform prior costs it in the first rounds)
    assert _coordination("partner_model", operator, after=3) > _coordination("situation", operator, after=3)


def test_partner_model_reports_its_belief_each_round():
    chooser = make_chooser("partner_model", "max_own")
    first = chooser.choose(round_view(1, "dependent", 3, 4))
    assert first.operator_type == "max_own"
    belief = first.belief
    assert set(belief) == {"prior", "predicted_operator", "followed", "posterior"}
    assert np.isclose(sum(belief["prior"].values()), 1.0) and not belief["followed"]
    assert max(belief["prior"], key=belief["prior"].get) == "max_own"  # the paper's assumption first
    assert belief["posterior"]["max_own"] > belief["prior"]["max_own"]
    second = chooser.choose(round_view(2, "dependent", 3, 3))
    assert second.belief["prior"] == belief["posterior"]  # carried from round to round


ALL_CELLS = [(c, v, h) for c in ("independent", "dependent") for v in range(7) for h in range(7) if v or h]
OPERATOR_TYPES = (*TRANSFORMATION_NAMES, "random", "switch:max_own,max_other,2")


@pytest.mark.parametrize("operator", OPERATOR_TYPES)
def test_with_no_evidence_partner_model_is_situation_analysis(operator):
    # item 2 of issue 31: in the first round of a trial, and so in every trial of single interactions
    # from a fresh belief, partner_model takes situation analysis's action in every Figure 1 situation
    for condition, v, h in ALL_CELLS:
        view = round_view(1, condition, v, h)
        chosen = make_chooser("partner_model", operator, seed=np.random.SeedSequence(v * 7 + h)).choose(view)
        assert chosen.choice.robot_action == make_strategy("situation").decide(view).action_label
        assert not chosen.belief["followed"]


def test_partner_model_follows_a_confident_prediction_and_falls_back_on_an_uncertain_one():
    view = round_view(1, "dependent", 3, 4)  # situation: cleanup (max_joint); a max_own operator rescues
    told = {t: 0.0 for t in TRANSFORMATION_NAMES}
    sure = make_strategy("partner_model", prior={**told, "max_own": 1.0})
    assert sure.decide(view).action_label == "rescue"
    torn = make_strategy("partner_model", prior={**told, "max_own": 1.0, "max_joint": 1.0})  # P = 1/2
    assert torn.decide(view).action_label == "cleanup"
    coin = make_strategy("partner_model", prior={**told, "random": 1.0})  # no type explains it
    assert coin.decide(view).action_label == "cleanup"
    with pytest.raises(UsageError, match=r"confidence must lie in \[0.5, 1\]"):
        strategies.PartnerModelStrategy(confidence=0.2)


def test_the_told_ceiling_best_responds_to_the_true_type_of_each_round():
    chooser = make_chooser("partner_model:told", "switch:max_own,max_other,2")
    first = chooser.choose(round_view(1, "dependent", 3, 4))  # max_own rescues
    assert first.choice.robot_action == first.choice.operator_action == "rescue"
    assert first.belief["posterior"] == {"max_own": 1.0}
    second = chooser.choose(round_view(2, "dependent", 4, 3))  # max_other cleans up; situation rescues
    assert second.choice.robot_action == second.choice.operator_action == "cleanup"
    for v, h in CELLS:  # a random operator has no type to tell: situation analysis
        view = round_view(1, "dependent", v, h)
        chooser = make_chooser("partner_model:told", "random", seed=np.random.SeedSequence(v))
        assert (chooser.choose(view).choice.robot_action
                == make_strategy("situation").decide(view).action_label)
    with pytest.raises(UsageError, match="only strategies partner_model and partner_model:carry"):
        make_strategy("partner_model:told", prior={t: 1.0 for t in TRANSFORMATION_NAMES})


def test_unknown_strategies_are_refused_naming_the_known_ones():
    known = ("unknown strategy 'bogus'; known: situation, partner_model, partner_model:carry, "
             "partner_model:told, f_delta, max_own")
    with pytest.raises(UsageError, match=known):
        make_strategy("bogus")


def test_an_external_chooser_waits_for_submitted_actions():
    chooser = ExternalChooser()
    view = round_view(1, "independent", 2, 2)
    assert chooser.choose(view) is None
    chooser.submit("rescue", "cleanup")
    choice = chooser.choose(view).choice
    assert (choice.robot_action, choice.operator_action, choice.decision) == ("rescue", "cleanup", None)
    assert chooser.choose(view) is None  # one submission, one round
    scripted = ExternalChooser(make_operator("max_own"))
    scripted.submit("cleanup")
    chosen = scripted.choose(view)
    assert chosen.choice.operator_action == "rescue" and chosen.operator_type == "max_own"
    with pytest.raises(UsageError, match="unknown robot action 'fly'"):
        scripted.submit("fly")
    with pytest.raises(UsageError, match="exactly when no scripted operator"):
        scripted.submit("cleanup", "rescue")


def test_f_delta_decides_by_its_delta_mapping_and_needs_one():
    from sitrobot.errors import UsageError
    from sitrobot.interaction.strategies import make_strategy
    from sitrobot.interaction.view import RoundView
    from sitrobot.situation import DeltaMapping, OutcomeMatrix

    matrix = OutcomeMatrix([[10, 2], [10, 2]], [[9, 1], [9, 1]])  # the partner holds the control: delta -1
    view = RoundView(1, "dependent", 1, 1, matrix)
    mapping = DeltaMapping(delta_edges=(-0.5,), f={"l_hh:d0": "max_own"})
    decision = make_strategy("f_delta", mapping=mapping.to_dict()).decide(view)
    assert (decision.area, decision.transformation) == ("l_hh:d0", "max_own")
    assert make_strategy("situation").decide(view).transformation == "max_joint"  # the paper's f
    with pytest.raises(UsageError, match="needs its mapping"):
        make_strategy("f_delta")
    with pytest.raises(UsageError, match="only strategy 'f_delta' decides by a given mapping"):
        make_strategy("situation", mapping=mapping)
