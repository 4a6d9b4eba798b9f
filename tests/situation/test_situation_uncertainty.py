"""Location distributions of matrix samples and the decision under uncertainty (hypothesis properties)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from sitrobot.situation import (
    DEFAULT_MAPPING,
    DIMENSIONS,
    TIE_RULES,
    OutcomeMatrix,
    analyze,
    decide,
    decide_uncertain,
    figure1,
    location_distribution,
)

SETTINGS = settings(max_examples=60, deadline=None)
cells = st.integers(-6, 6).map(float)  # integers: sums and means of copies are exact; 0/0 cases occur


@st.composite
def matrices(draw, square=False):
    n, m = (2, 2) if square or draw(st.booleans()) else (draw(st.integers(2, 3)), draw(st.integers(2, 3)))
    return (draw(arrays(np.float64, (n, m), elements=cells)),
            draw(arrays(np.float64, (n, m), elements=cells)))


def same(a, b):
    """Equal, NaN where the other is NaN."""
    return (np.isnan(a) and np.isnan(b)) or a == b


@SETTINGS
@given(matrices(), st.integers(1, 12), st.sampled_from(["kelley", "paper"]), st.sampled_from(TIE_RULES))
def test_samples_without_spread_give_exactly_the_point_location_and_decision(point, s, convention, tie):
    robot, human = np.repeat(point[0][None], s, axis=0), np.repeat(point[1][None], s, axis=0)
    dist = location_distribution(robot, human, convention)
    m = OutcomeMatrix(*point)
    expected = analyze(m, convention)[1].to_dict()
    for name in DIMENSIONS:
        value = np.nan if expected[name] is None else expected[name]
        assert all(same(x, value) for x in getattr(dist.samples, name)), name
        low, high = dist.intervals[name]
        assert same(low, value) and same(high, value), name
        assert dist.defined[name] == (0.0 if expected[name] is None else 1.0)
    d = decide(m, convention, tie=tie)
    p = dict(zip(dist.area_names, dist.p_area, strict=True))
    assert p[d.area] == 1.0 and sum(p.values()) == 1.0
    u = decide_uncertain(robot, human, rule="most_probable_area", convention=convention, tie=tie)
    assert (u.area, u.transformation, u.action_index) == (d.area, d.transformation, d.action_index)
    # expected outcome of each candidate: its action against the partner's max_own, in the one sample
    column = decide(m.swapped(), transformation="max_own").action_index
    for name, row in u.actions.items():
        assert row == decide(m, convention, transformation=name, tie=tie).action_index
        assert u.expected_outcome[name] == m.robot[row, column]
    summary = u.to_dict()["location"]
    assert summary["most_probable_area"] == d.area and summary["samples"] == s


@SETTINGS
@given(st.integers(0, 2**32 - 1), st.integers(1, 3), st.integers(1, 25), st.booleans())
def test_area_probabilities_sum_to_one_and_count_the_samples(seed, k, s, degenerate):
    rng = np.random.default_rng(seed)
    robot = rng.integers(-3, 4, (k, s, 2, 2)).astype(float)
    human = rng.integers(-3, 4, (k, s, 2, 2)).astype(float)
    if degenerate:  # constant situations: alpha, beta undefined, yet every sample has an area
        robot[:, 0], human[:, 0] = 2.0, 2.0
    dist = location_distribution(robot, human)
    assert dist.p_area.shape == (k, 3) and dist.areas.shape == (k, s)
    np.testing.assert_allclose(dist.p_area.sum(axis=-1), 1.0, rtol=0, atol=1e-12)
    for code in range(3):
        np.testing.assert_allclose(dist.p_area[:, code] * s, (dist.areas == code).sum(axis=-1), atol=1e-12)
    if degenerate:
        assert (dist.defined["alpha_robot"] <= (s - 1) / s).all()


@SETTINGS
@given(matrices(square=True), st.integers(0, 2**32 - 1), st.integers(1, 8),
       st.sampled_from([0.5, 0.8, 0.9, 0.99]))
def test_intervals_contain_the_point_when_most_samples_are_the_point(point, seed, k, level):
    # 2k + 1 samples, k + 1 of them the point itself and k anything: the median is the point's value
    rng = np.random.default_rng(seed)
    robot = np.concatenate([np.repeat(point[0][None], k + 1, 0), rng.normal(0, 5, (k, 2, 2))])
    human = np.concatenate([np.repeat(point[1][None], k + 1, 0), rng.normal(0, 5, (k, 2, 2))])
    dist = location_distribution(robot, human, level=level)
    expected = analyze(OutcomeMatrix(*point))[1].to_dict()
    for name in DIMENSIONS:
        if expected[name] is not None:
            low, high = dist.intervals[name]
            assert low <= expected[name] <= high, name


def test_intervals_of_concentrated_samples_are_narrow_around_the_point():
    m = figure1("dependent", victims=4, hazards=2)
    rng = np.random.default_rng(3)
    robot = m.robot + rng.normal(0, 1e-6, (400, 2, 2))
    human = m.human + rng.normal(0, 1e-6, (400, 2, 2))
    dist = location_distribution(robot, human)
    point = analyze(m)[1].to_dict()
    for name in DIMENSIONS:
        low, high = dist.intervals[name]
        assert low - 1e-5 <= point[name] <= high + 1e-5 and high - low < 1e-4, name
    assert dist.to_dict()["p_area"]["l_hh"] == 1.0


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([(2, 2), (3, 2)]), st.sampled_from(["kelley", "paper"]))
def test_each_sample_is_located_as_the_single_matrix_path_locates_it(seed, shape, convention):
    rng = np.random.default_rng(seed)
    robot = rng.integers(0, 4, (2, 7, *shape)).astype(float)
    human = rng.integers(0, 4, (2, 7, *shape)).astype(float)
    dist = location_distribution(robot, human, convention)
    for k in range(2):
        for s in range(7):
            m = OutcomeMatrix(robot[k, s], human[k, s])
            single = analyze(m, convention)[1]
            for name, value in single.to_dict().items():
                got = float(getattr(dist.samples, name)[k, s])
                assert (value is None and np.isnan(got)) or abs(got - value) <= 1e-12 * max(1, abs(value))
            assert dist.area_names[dist.areas[k, s]] == DEFAULT_MAPPING.area(single)


def test_expected_outcome_weighs_the_samples_and_says_why():
    # 7 samples of a dependent situation (l_hh: max_joint -> the pair's action) and 3 of an independent
    # one (l_l): the most probable area is l_hh, and max_joint's action pays most on average
    dep, ind = figure1("dependent", 4, 2), figure1("independent", 4, 2)
    robot = np.array([dep.robot] * 7 + [ind.robot] * 3)
    human = np.array([dep.human] * 7 + [ind.human] * 3)
    u = decide_uncertain(robot, human)
    assert u.p_area == {"l_l": 0.3, "l_hh": 0.7, "l_hl": 0.0} and u.area == "l_hh"
    columns = [decide(OutcomeMatrix(r, h).swapped(), transformation="max_own").action_index
               for r, h in zip(robot, human, strict=True)]
    for name, row in u.actions.items():
        assert u.expected_outcome[name] == pytest.approx(np.mean([r[row, c] for r, c in zip(robot, columns,
                                                                                             strict=True)]))
    # max_own and max_joint both rescue here (equal expected outcomes): the tie goes to f(most probable)
    assert u.expected_outcome[u.transformation] == max(u.expected_outcome.values())
    assert u.expected_outcome["max_own"] == u.expected_outcome["max_joint"]
    assert u.transformation == "max_joint"
    assert u.rule == "expected_outcome" and u.transformation in u.reason and "l_hh (P = 0.700)" in u.reason
    # a partner known to clean up: the robot's best is to clean up with it
    known = decide_uncertain(robot, human, partner=0)
    assert known.action_index == 0 and "column 0 partner" in known.reason
    assert decide_uncertain(robot, human, rule="most_probable_area").transformation == "max_joint"


def test_bad_input_is_named():
    r = np.zeros((3, 2, 2))
    with pytest.raises(ValueError, match="credible level must lie strictly between 0 and 1, got 1"):
        location_distribution(r, r, level=1)
    with pytest.raises(ValueError, match=r"matrix samples must be arrays \(..., S, n, m\) of one shape"):
        location_distribution(r[0], r[0])
    with pytest.raises(ValueError, match="there are no matrix samples"):
        location_distribution(r[:0], r[:0])
    with pytest.raises(ValueError, match="unknown rule 'safest'; known: expected_outcome, "
                                         "most_probable_area"):
        decide_uncertain(r, r, rule="safest")
    with pytest.raises(ValueError, match="partner action 2 is not a column 0..1"):
        decide_uncertain(r, r, partner=2)
    with pytest.raises(ValueError, match="unknown transformation 'max_fun'"):
        decide_uncertain(r, r, partner="max_fun")
    with pytest.raises(ValueError, match=r"the point estimate must be two \(2, 2\) matrices"):
        decide_uncertain(r, r, point=(np.zeros(3), np.zeros((2, 2))))
    with pytest.raises(ValueError, match=r"takes the samples of one situation \(S, n, m\)"):
        decide_uncertain(r[None], r[None])
