"""The Bayesian partner-type posterior: one formula for the numerical and the physical partner model."""

from __future__ import annotations

import doctest

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import sitrobot.situation.partner as partner
from sitrobot.situation import PARTNER_TYPES, OutcomeMatrix, PartnerBelief, figure1, partner_actions
from sitrobot.situation.partner import (
    DEFAULT_HAZARD,
    RANDOM,
    action_distribution,
    normalise,
    type_predictions,
    update,
)

cells = st.integers(0, 23)
counts = st.integers(1, 6)
figure1_matrices = st.tuples(st.sampled_from(["independent", "dependent"]), counts, counts).map(
    lambda c: figure1(c[0], victims=c[1], hazards=c[2]))


def fixed_type(**kw) -> PartnerBelief:
    """The fixed-type posterior from a uniform prior (no change of type, no "random")."""
    return PartnerBelief(hazard=0.0, random_weight=0.0, base=dict.fromkeys(PARTNER_TYPES, 1.0), **kw)


def acts(matrix, partner_type: str) -> int:
    return int(partner_actions(matrix.robot[None], matrix.human[None], partner_type)[0])
matrices = st.tuples(*[cells] * 8).map(
    lambda c: OutcomeMatrix([[c[0], c[1]], [c[2], c[3]]], [[c[4], c[5]], [c[6], c[7]]]))


def test_the_module_examples_hold():
    assert doctest.testmod(partner).failed == 0


@given(st.lists(st.tuples(matrices, st.integers(0, 1)), min_size=1, max_size=6), st.floats(0.001, 0.3),
       st.floats(0.0, 0.5), st.floats(0.0, 0.5))
@settings(max_examples=80, deadline=None)
def test_the_belief_stays_a_distribution_and_favours_types_that_predicted(history, epsilon, hazard, weight):
    belief = PartnerBelief(epsilon=epsilon, hazard=hazard, random_weight=weight)
    for matrix, action in history:
        predicted = belief.predictions(matrix)
        before = dict(zip(belief.hypotheses, belief.predicted(), strict=True))  # after the predict step
        p = belief.action_distribution(matrix)
        assert np.isclose(p.sum(), 1.0) and (p >= 0).all()
        belief.observe(matrix, action)
        after = belief.posterior()
        assert np.isclose(sum(after.values()), 1.0) and all(v >= 0 for v in after.values())
        hits = [t for t, a in zip(PARTNER_TYPES, predicted, strict=True) if a == action]
        misses = [t for t in belief.hypotheses if t not in hits]
        if hits and misses:  # evidence moves mass from the types that missed to those that predicted
            assert sum(after[t] for t in hits) > sum(before[t] for t in hits)


@given(st.lists(st.tuples(matrices, st.integers(0, 1)), min_size=1, max_size=8), st.floats(0.001, 0.3))
@settings(max_examples=60, deadline=None)
def test_with_no_hazard_and_no_random_hypothesis_it_is_the_fixed_type_posterior(history, epsilon):
    # the change-point filter at hazard 0 is the batched fixed-type update of the numerical robot
    belief = fixed_type(epsilon=epsilon)
    log_post = np.zeros((1, len(PARTNER_TYPES)))
    for matrix, action in history:
        predicted = type_predictions(matrix.robot[None], matrix.human[None])
        assert np.allclose(belief.action_distribution(matrix),
                           action_distribution(normalise(log_post), predicted, 2)[0])
        belief.observe(matrix, action)
        log_post = update(log_post, predicted, np.array([action]), 2, epsilon)
        assert np.allclose(list(belief.posterior().values()), normalise(log_post)[0], atol=1e-12)


@given(st.sampled_from([t for t in PARTNER_TYPES if t != "max_own"]),
       st.lists(figure1_matrices, min_size=1, max_size=12),
       st.lists(figure1_matrices, min_size=40, max_size=40))
@settings(max_examples=60, deadline=None)
def test_after_a_switch_the_new_type_is_followed_within_two_interactions(new, before, after):
    # a max_own partner for a while, then type `new`: at the default hazard, once the new type has acted
    # against max_own twice (or once, where only one situation shows the switch), the robot predicts the
    # new type's action (the types that acted alike so far share the belief with "random"; they need not
    # be told apart)
    belief = PartnerBelief()
    for m in before:
        belief.observe(m, acts(m, "max_own"))
    seen = [m for m in after if acts(m, new) != acts(m, "max_own")][:2]  # where the switch shows
    if not seen:
        return
    for m in seen:
        belief.observe(m, acts(m, new))
    for m in seen:
        assert belief.action_distribution(m)[acts(m, new)] > 0.5


def test_after_a_switch_between_two_types_the_new_one_leads_after_one_interaction():
    m = figure1("dependent", victims=5, hazards=4)  # max_own rescues, max_other cleans up
    belief = PartnerBelief(types=("max_own", "max_other"))
    for _ in range(20):
        belief.observe(m, acts(m, "max_own"))
    assert belief.posterior()["max_own"] > 0.95
    belief.observe(m, acts(m, "max_other"))
    assert belief.posterior()["max_other"] > 0.5
    belief.observe(m, acts(m, "max_other"))
    assert belief.posterior()["max_other"] > 0.85
    assert DEFAULT_HAZARD == 0.1  # the rate docs/partners.md states


def test_a_partner_no_type_explains_is_recognised_as_random():
    # a coin over 12 dependent rounds: "random" holds most of the belief, and the prediction stays
    # below partner_model's confidence; a max_own partner keeps "random" small
    coin = np.random.default_rng(5)
    rng = np.random.default_rng(6)
    flips, typed = PartnerBelief(), PartnerBelief()
    for _ in range(12):
        m = figure1("dependent", victims=int(rng.integers(1, 7)), hazards=int(rng.integers(1, 7)))
        flips.observe(m, int(coin.integers(2)))
        typed.observe(m, acts(m, "max_own"))
    assert flips.posterior()[RANDOM] > 0.5
    assert typed.posterior()[RANDOM] < 0.05
    m = figure1("dependent", victims=3, hazards=4)
    assert flips.action_distribution(m).max() < 0.8 < typed.action_distribution(m).max()


@given(matrices)
def test_each_type_predicts_what_partner_actions_gives(matrix):
    predicted = PartnerBelief().predictions(matrix)
    for t, action in zip(PARTNER_TYPES, predicted, strict=True):
        assert action == partner_actions(matrix.robot[None], matrix.human[None], t)[0]


def test_a_consistent_max_own_partner_is_learned_on_the_figure1_matrices():
    # after ten dependent rounds with varied counts, the robot predicts a max_own partner's action in
    # every one of the 36 situations with probability > 0.9
    rng = np.random.default_rng(3)
    belief = PartnerBelief()
    for _ in range(10):
        m = figure1("dependent", victims=int(rng.integers(1, 7)), hazards=int(rng.integers(1, 7)))
        belief.observe(m, int(partner_actions(m.robot[None], m.human[None], "max_own")[0]))
    for v in range(1, 7):
        for h in range(1, 7):
            m = figure1("dependent", victims=v, hazards=h)
            actual = int(partner_actions(m.robot[None], m.human[None], "max_own")[0])
            assert belief.action_distribution(m)[actual] > 0.9, (v, h)


def test_the_batched_update_is_the_single_one():
    rng = np.random.default_rng(0)
    robot, human = rng.integers(0, 24, (2, 5, 2, 2)).astype(float)
    actual = rng.integers(0, 2, 5)
    predicted = type_predictions(robot, human)
    log_post = update(np.zeros((5, len(PARTNER_TYPES))), predicted, actual, 2, 0.05)
    p_col = action_distribution(normalise(log_post), predicted, 2)
    for k in range(5):
        belief = fixed_type(epsilon=0.05)
        m = OutcomeMatrix(robot[k], human[k])
        belief.observe(m, int(actual[k]))
        assert np.allclose(list(belief.posterior().values()), normalise(log_post)[k])
        assert np.allclose(belief.action_distribution(m), p_col[k])


def test_epsilon_must_be_a_probability():
    import pytest

    for bad in (0.0, 1.0, -0.1):
        with pytest.raises(ValueError, match="epsilon must lie strictly between 0 and 1"):
            PartnerBelief(epsilon=bad)
    for what in ("hazard", "random_weight"):
        for bad in (1.0, -0.1, float("nan"), True):
            with pytest.raises(ValueError, match=f"{what} must lie in"):
                PartnerBelief(**{what: bad})


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 10.0), min_size=len(PARTNER_TYPES), max_size=len(PARTNER_TYPES))
       .filter(lambda w: sum(w) > 1e-6),
       st.lists(st.tuples(st.integers(1, 6), st.integers(1, 6), st.integers(0, 1)), max_size=4))
def test_a_carried_posterior_continues_where_it_stopped(weights, history):
    # a belief started from another's posterior is that belief: splitting a history in two gives the
    # posterior of the whole (up to the floor a type at 0 keeps)
    whole, first = PartnerBelief(prior=dict(zip(PARTNER_TYPES, weights, strict=True))), None
    for k, (v, h, action) in enumerate(history):
        if k == len(history) // 2:
            first = PartnerBelief(prior=whole.posterior())
        m = figure1("dependent", victims=v, hazards=h)
        whole.observe(m, action)
        if first is not None:
            first.observe(m, action)
    start = PartnerBelief(prior=dict(zip(PARTNER_TYPES, weights, strict=True))).posterior()
    assert np.allclose([start[t] for t in PARTNER_TYPES], np.asarray(weights) / sum(weights))
    assert start[RANDOM] < 1e-300  # a prior may leave "random" out
    if first is not None:
        assert np.allclose(list(first.posterior().values()), list(whole.posterior().values()), atol=1e-12)


def test_a_prior_names_every_type_with_a_probability():
    import pytest

    uniform = {t: 1.0 for t in PARTNER_TYPES}
    fresh = PartnerBelief()
    assert np.allclose(list(PartnerBelief(prior=fresh.posterior()).posterior().values()),
                       list(fresh.posterior().values()))
    assert not fresh.informed and PartnerBelief(prior=uniform).informed
    assert max(fresh.posterior(), key=fresh.posterior().get) == "max_own"  # the paper's assumption first
    for bad, words in (({**uniform, "max_mine": 1.0}, "unknown: max_mine"),
                       ({t: 1.0 for t in PARTNER_TYPES[1:]}, f"missing: {PARTNER_TYPES[0]}"),
                       ({**uniform, "max_own": -1.0}, "type max_own must be a finite probability"),
                       ({**uniform, "max_own": float("nan")}, "type max_own must be a finite probability"),
                       ({t: 0.0 for t in PARTNER_TYPES}, "some partner type")):
        with pytest.raises(ValueError, match=words):
            PartnerBelief(prior=bad)
    sure = PartnerBelief(prior={**{t: 0.0 for t in PARTNER_TYPES}, "max_own": 1.0}, hazard=0.0)
    m = figure1("dependent", victims=5, hazards=2)
    actual = int(partner_actions(m.robot[None], m.human[None], "max_own")[0])
    assert sure.action_distribution(m)[actual] > 0.999
