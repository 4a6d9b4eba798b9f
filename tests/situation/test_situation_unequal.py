"""Matrices of unequal robots: Figure 1 is the equal robots' case, counts set by what each robot can do,
and a capability posterior sure of every rate gives the built matrix."""

from __future__ import annotations

import numpy as np
import pytest

from sitrobot.situation import decide, figure1
from sitrobot.situation.unequal import capability_matrix
from sitrobot.situation.unequal_learned import CapabilityPosterior

NONE = {"victim": 0, "hazard": 0}


@pytest.mark.parametrize("victims, hazards", [(1, 1), (2, 5), (6, 3)])
def test_figure1_is_the_case_of_equal_robots(victims, hazards):
    counts = {"victim": victims, "hazard": hazards}
    for condition, alone, joint in (("independent", counts, NONE), ("dependent", NONE, counts)):
        built = capability_matrix({"robot": alone, "human": alone}, joint)
        paper = figure1(condition, victims, hazards)
        assert np.array_equal(built.robot, paper.robot) and np.array_equal(built.human, paper.human)


def test_a_partner_that_can_act_alone_moves_delta():
    # heavy props need both; the partner's long arm also takes light ones alone (the platform layout)
    m = capability_matrix({"robot": NONE, "human": {"victim": 2, "hazard": 1}}, {"victim": 3, "hazard": 2})
    assert m.robot.tolist() == [[2.0, 0.0], [0.0, 1.5]]
    assert m.human.tolist() == [[1.0, 2.0], [0.5, 3.0]]
    equal = capability_matrix({"robot": NONE, "human": NONE}, {"victim": 3, "hazard": 2})
    # its outcomes hang less on the joint action (JC_H shrinks), so delta (eq. 4) moves up; the robot
    # acting alone moves it down
    robot_alone = capability_matrix({"robot": {"victim": 2, "hazard": 1}, "human": NONE},
                                    {"victim": 3, "hazard": 2})
    deltas = [decide(x).location.delta for x in (robot_alone, equal, m)]
    assert deltas == sorted(deltas) and deltas[0] < -0.5 < deltas[1] < deltas[2] < 0
    with pytest.raises(ValueError, match="3 victims delivered but only 2 in play"):
        capability_matrix({"robot": NONE, "human": NONE}, {"victim": 3, "hazard": 2},
                          totals={"victim": 2, "hazard": 2})
    with pytest.raises(ValueError, match="alone must map each of robot, human"):
        capability_matrix({"robot": NONE}, NONE)


def test_a_sure_capability_posterior_gives_the_built_matrix():
    model = CapabilityPosterior()
    for _ in range(400):
        model.update("human", "light", True)
        model.update("robot", "light", False)
        model.update("joint", "heavy", True)
        for doer in ("robot", "human"):
            model.update(doer, "heavy", False)
    counts = {"light": {"victim": 2, "hazard": 1}, "heavy": {"victim": 3, "hazard": 2}}
    learned = model.matrix(counts)
    built = capability_matrix({"robot": NONE, "human": counts["light"]}, counts["heavy"])
    assert np.allclose(learned.robot, built.robot, atol=0.02)
    assert np.allclose(learned.human, built.human, atol=0.02)
    assert decide(learned).area == decide(built).area
    assert model.observations() == 400 * 5
    robot, human = model.sample_outcomes(np.array([[1, 2]]), np.array([[2, 3]]), 3, 0)  # hazard, victim
    assert robot.shape == (1, 3, 2, 2) and np.allclose(robot[0], built.robot, atol=0.05)
    assert np.allclose(human[0], built.human, atol=0.05)
    with pytest.raises(ValueError, match="unknown doer 'both'"):
        model.update("both", "heavy", True)
