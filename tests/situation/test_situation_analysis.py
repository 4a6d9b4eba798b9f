"""Deconstruction, components and location on matrices computed by hand."""

import numpy as np
import pytest

from sitrobot.situation import (
    OutcomeMatrix,
    analyze,
    components_2x2,
    decompose,
    moments_from_components,
    moments_general,
)


def loc(robot, human, convention="kelley"):
    return analyze(OutcomeMatrix(robot, human), convention)[1]


def test_components_by_hand():
    # robot [[a, b], [c, d]] = [[4, 2], [1, 3]]: BC = (6 - 4)/2 = 1, PC = (5 - 5)/2 = 0, JC = (7 - 3)/2 = 2
    # human [[e, f], [g, h]] = [[1, 5], [2, 0]]: BC = ((1+2) - (5+0))/2 = -1, PC = (6 - 2)/2 = 2,
    # JC = ((1+0) - (5+2))/2 = -3
    comps, location = analyze(OutcomeMatrix([[4, 2], [1, 3]], [[1, 5], [2, 0]]))
    assert comps == {"bc_r": 1, "pc_r": 0, "jc_r": 2, "bc_h": -1, "pc_h": 2, "jc_h": -3}
    # S_R = 1 + 0 + 4 = 5, S_H = 1 + 4 + 9 = 14, S = 19
    assert location.alpha_robot == pytest.approx(4 / 5)
    assert location.alpha_human == pytest.approx(13 / 14)
    assert location.beta == pytest.approx(2 * (1 * 2 + (-1) * 0 + 2 * (-3)) / 19)
    sigma = (2 - 3) ** 2 + (2 + 3) ** 2
    nu = (1 + 2) ** 2 + (-1 + 0) ** 2 + (1 - 2) ** 2 + (-1 - 0) ** 2
    total = 4 + 2 + 1 + 3 + 1 + 5 + 2 + 0
    assert location.gamma == pytest.approx(4 * (sigma - nu) / total**2)
    assert location.gamma_star == pytest.approx((sigma - nu) / (2 * 19))
    assert location.delta == pytest.approx(((1 + 4 + 4) - (1 + 0 + 9)) / 19)


def test_landmarks_of_the_space():
    independent = loc([[5, 5], [1, 1]], [[3, 0], [3, 0]])
    assert independent.alpha_robot == 0 and independent.alpha_human == 0
    joint = loc([[1, 0], [0, 1]], [[1, 0], [0, 1]])
    assert joint.alpha_robot == 1 and joint.beta == 1 and joint.gamma_star == 1 and joint.gamma == 1
    assert joint.delta == 0
    # each controls only the other's outcomes (exchange): pure partner control
    exchange = loc([[1, 0], [1, 0]], [[1, 1], [0, 0]])
    assert exchange.alpha_robot == 1 and exchange.alpha_human == 1 and exchange.gamma_star == -1
    # zero-sum matching pennies: beta = -1, gamma undefined (cells sum to 0)
    pennies = loc([[1, -1], [-1, 1]], [[-1, 1], [1, -1]])
    assert pennies.beta == -1 and pennies.gamma is None and pennies.gamma_star == 1


def test_undefined_values_are_none():
    constant_robot = loc([[2, 2], [2, 2]], [[1, 0], [0, 1]])
    assert constant_robot.alpha_robot is None and constant_robot.alpha_human == 1
    assert constant_robot.beta == 0 and constant_robot.delta == -1
    constant = loc([[3, 3, 3], [3, 3, 3]], [[0.1, 0.1, 0.1], [0.1, 0.1, 0.1]])
    assert constant.alpha_robot is None and constant.alpha_human is None
    assert constant.beta is None and constant.delta is None and constant.gamma_star is None


def test_paper_convention_reads_the_transposed_matrix():
    m = OutcomeMatrix([[4, 2], [1, 3]], [[1, 5], [2, 0]])
    paper, _ = analyze(m, "paper")
    kelley, _ = analyze(m, "kelley")
    assert paper["bc_r"] == kelley["pc_r"] and paper["pc_r"] == kelley["bc_r"]
    assert paper["bc_h"] == kelley["pc_h"] and paper["jc_r"] == kelley["jc_r"]
    with pytest.raises(ValueError, match="unknown convention 'kt'; known: kelley, paper"):
        analyze(m, "kt")


def test_decomposition_adds_back_and_matches_closed_forms_on_2x2():
    rng = np.random.default_rng(3)
    robot, human = rng.normal(size=(50, 3, 4)), rng.normal(size=(50, 3, 4))
    for person, raw in zip(decompose(robot, human), (robot, human), strict=True):
        np.testing.assert_allclose(person.reconstruct(), raw, atol=1e-12)
    small_r, small_h = rng.normal(size=(50, 2, 2)), rng.normal(size=(50, 2, 2))
    general = moments_general(small_r, small_h)
    closed = moments_from_components(components_2x2(small_r, small_h))
    for g, c in zip(general, closed, strict=True):
        np.testing.assert_allclose(g, c, rtol=1e-12, atol=1e-12)
