"""Transformations, action selection, the mapping f and decide() (Figure 5)."""

import numpy as np
import pytest

from sitrobot.situation import (
    DEFAULT_MAPPING,
    TRANSFORMATION_NAMES,
    Mapping,
    OutcomeMatrix,
    analyze_batch,
    decide,
    decide_batch,
    figure1,
    register_transformation,
    select_action,
    select_actions,
    transform,
)
from sitrobot.situation.batch import partner_actions

M = OutcomeMatrix([[4, 2], [1, 9]], [[1, 5], [2, 0]])


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("max_own", [[4, 2], [1, 9]]),
        ("min_own", [[-4, -2], [-1, -9]]),
        ("max_other", [[1, 5], [2, 0]]),
        ("min_other", [[-1, -5], [-2, 0]]),
        ("max_joint", [[5, 7], [3, 9]]),
        ("min_joint", [[-5, -7], [-3, -9]]),
        ("max_diff", [[3, -3], [-1, 9]]),
        ("min_diff", [[-3, -3], [-1, -9]]),
        ("min_risk", [[2, 2], [1, 1]]),
    ],
)
def test_the_nine_transformations_by_hand(name, expected):
    np.testing.assert_array_equal(transform(name, M), expected)
    assert name in TRANSFORMATION_NAMES


def test_paper_convention_reads_max_diff_as_absolute_difference():
    np.testing.assert_array_equal(transform("max_diff", M, "paper"), [[3, 3], [1, 9]])


def test_selection_ties_lowest_index_or_random():
    tied = np.array([[1.0, 5.0], [5.0, 0.0], [5.0, 2.0]])
    assert select_action(tied) == 0
    picks = {select_action(tied, np.random.default_rng(seed)) for seed in range(40)}
    assert picks == {0, 1, 2}
    assert select_actions(np.stack([tied, -tied])).tolist() == [0, 1]
    with pytest.raises(ValueError, match="one \\(n, m\\) matrix"):
        select_action(np.zeros(3))


def test_user_transformation_and_unknown_name():
    register_transformation("max_second", lambda r, h: np.where(r == r.max(axis=(-2, -1), keepdims=True),
                                                                  -np.inf, r), replace=True)
    assert decide(M, transformation="max_second").action_index == 0
    with pytest.raises(ValueError, match="unknown transformation 'nope'; known: max_own, min_own"):
        decide(M, transformation="nope")
    with pytest.raises(ValueError, match="already exists"):
        register_transformation("max_own", lambda r, h: r)


def test_mapping_is_replaceable_data():
    assert DEFAULT_MAPPING.f == {"l_l": "max_own", "l_hh": "max_joint", "l_hl": "min_risk"}
    m = figure1("dependent", victims=4, hazards=2)  # alpha_R = 1, beta > 0: l_hh
    assert decide(m).area == "l_hh" and decide(m).transformation == "max_joint"
    strict = Mapping(alpha_threshold=1.0, f={"l_l": "min_own", "l_hh": "max_own", "l_hl": "max_own"})
    assert decide(m, mapping=strict).area == "l_hh"
    lax = Mapping(alpha_threshold=0.0, beta_threshold=0.9, f=dict(DEFAULT_MAPPING.f))
    assert decide(m, mapping=lax).area == "l_hl" and decide(m, mapping=lax).transformation == "min_risk"
    with pytest.raises(ValueError, match="lacks area\\(s\\) l_hl"):
        Mapping(f={"l_l": "max_own", "l_hh": "max_own"})
    with pytest.raises(ValueError, match="unknown transformation 'bogus'"):
        Mapping(f={"l_l": "bogus", "l_hh": "max_own", "l_hl": "max_own"})
    with pytest.raises(ValueError, match="alpha_threshold must lie in"):
        Mapping(alpha_threshold=2.0)


def test_thresholds_are_inclusive_for_alpha_and_exclusive_for_beta_on_every_path():
    """alpha_R >= threshold is high interdependence; beta > threshold high correspondence (section 3.4)."""
    # 2 x 4 by hand: robot row effects +-0.5 (BC_R^2 = 2), column effects (0.5, 0.5, -1, 0) (PC_R^2 = 3),
    # centred cells' squares sum to 8, so JC_R^2 = 3 and alpha_R = 6 / 8 = 0.75 exactly; beta = 0 exactly
    robot = np.array([[[3.0, 3, 0, 2], [1, 1, 1, 1]]])
    human = np.array([[[0.0, 1, 2, 3], [0, 0, 0, 0]]])
    single = decide(OutcomeMatrix(robot[0], human[0]))
    assert (single.location.alpha_robot, single.location.beta, single.area) == (0.75, 0.0, "l_hl")
    assert analyze_batch(robot, human).area_of(0) == "l_hl"
    # 2x2 (the compiled kernel and numpy): BC_R = PC_R = 1, JC_R = 0 gives alpha_R = 0.5 exactly
    half = Mapping(alpha_threshold=0.5, f=dict(DEFAULT_MAPPING.f))
    robot, human = np.array([[[2.0, 1], [1, 0]]]), np.array([[[1.0, 0], [0, 1]]])
    assert decide(OutcomeMatrix(robot[0], human[0]), mapping=half).location.alpha_robot == 0.5
    for backend in ("numba", "numpy"):
        assert analyze_batch(robot, human, mapping=half, backend=backend).area_of(0) != "l_l"
    assert decide(OutcomeMatrix(robot[0], human[0]), mapping=half).area != "l_l"


def test_figure1_reconstruction():
    ind = figure1("independent", victims=4, hazards=3)
    assert ind.robot.tolist() == [[3, 3], [2, 2]] and ind.human.tolist() == [[1.5, 4], [1.5, 4]]
    assert ind.robot_actions == ("cleanup", "rescue")
    dep = figure1("dependent", victims=4, hazards=3)
    assert dep.robot.tolist() == [[3, 0], [0, 2]] and dep.human.tolist() == [[1.5, 0], [0, 4]]
    d = decide(ind)
    assert d.area == "l_l" and d.location.alpha_robot == 0 and d.action_label == "cleanup"
    # dependent: the robot goes where the human goes (max_joint: rescue 2 + 4 > cleanup 3 + 1.5)
    assert decide(dep).action_label == "rescue"
    assert decide(dep, transformation="max_own").action_label == "cleanup"
    with pytest.raises(ValueError, match="unknown condition 'mixed'"):
        figure1("mixed", 1, 1)
    with pytest.raises(ValueError, match="victims must be a non-negative number"):
        figure1("dependent", -1, 1)


def test_decision_dict_and_undefined_rule():
    d = decide(OutcomeMatrix([[2, 2], [2, 2]], [[1, 0], [0, 1]], ("a", "b"), ("x", "y")))
    out = d.to_dict()
    assert out["alpha_robot"] is None and out["location"] == "l_l" and out["robot_action"] == "a"
    assert set(out) >= {"alpha_robot", "alpha_human", "beta", "gamma", "gamma_star", "delta", "location",
                        "transformation", "robot_action", "components"}


def test_decide_batch_equals_decide():
    rng = np.random.default_rng(5)
    robot = rng.integers(0, 24, size=(300, 2, 2)).astype(float)
    human = rng.integers(0, 24, size=(300, 2, 2)).astype(float)
    for convention in ("kelley", "paper"):
        batch = decide_batch(robot, human, convention)
        partner = partner_actions(robot, human)
        for k in range(len(robot)):
            m = OutcomeMatrix(robot[k], human[k])
            assert batch.actions[k] == decide(m, convention).action_index
            assert partner[k] == decide(m.swapped(), transformation="max_own").action_index
        fixed = decide_batch(robot, human, convention, transformation="max_diff")
        assert all(fixed.actions[k] == decide(OutcomeMatrix(robot[k], human[k]), convention,
                                              transformation="max_diff").action_index for k in range(300))


def test_batch_refuses_bad_input():
    good = np.zeros((3, 2, 2))
    with pytest.raises(ValueError, match="must be \\(N, n, m\\)"):
        analyze_batch(np.zeros((2, 2)), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="robot batch is \\(3, 2, 2\\) but human batch is"):
        analyze_batch(good, np.zeros((3, 2, 3)))
    with pytest.raises(ValueError, match="batch is empty"):
        analyze_batch(np.zeros((0, 2, 2)), np.zeros((0, 2, 2)))
    bad = good.copy()
    bad[2, 1, 0] = np.nan
    for backend in ("numba", "numpy"):
        with pytest.raises(ValueError, match="matrix 2 of the batch has a non-finite outcome"):
            analyze_batch(good, bad, backend=backend)
    with pytest.raises(ValueError, match="unknown backend 'gpu'"):
        analyze_batch(good, good, backend="gpu")


def test_outcomes_too_large_to_square_are_refused_not_reported_as_undefined():
    # from ~1e154 the squares overflow: inf / NaN would pose as "undefined" values and NaN in JSON
    with pytest.raises(ValueError, match=r"robot outcome \[0\]\[0\] is too large to analyse: 1e\+200"):
        OutcomeMatrix([[1e200, 0], [0, 1]], [[1, 0], [0, 1]])
    just_below = decide(OutcomeMatrix([[9e99, 0], [0, 0]], [[0, 0], [0, 9e99]]))
    assert just_below.location.alpha_robot == pytest.approx(2 / 3)  # finite: scale-invariant values
    for shape, backend in (((4, 2, 2), "numba"), ((4, 2, 2), "numpy"), ((4, 3, 2), "auto")):
        robot, human = np.zeros(shape), np.ones(shape)
        human[1, 0, 1] = -1e200
        with pytest.raises(ValueError, match="matrix 1 of the batch has an outcome too large to analyse"):
            analyze_batch(robot, human, backend=backend)
