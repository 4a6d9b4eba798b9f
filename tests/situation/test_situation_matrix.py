"""OutcomeMatrix: validation, immutability, JSON."""

import math

import numpy as np
import pytest

from sitrobot.situation import OutcomeMatrix


def test_holds_both_persons_outcomes_read_only():
    m = OutcomeMatrix([[1, 2, 3], [4, 5, 6]], [[6, 5, 4], [3, 2, 1]], ("a", "b"), ("x", "y", "z"))
    assert m.shape == (2, 3)
    assert m.robot[1, 2] == 6 and m.human[1, 2] == 1
    with pytest.raises(ValueError):
        m.robot[0, 0] = 9
    with pytest.raises(AttributeError):
        m.robot = np.zeros((2, 3))  # type: ignore[misc]


def test_json_round_trip_and_default_labels():
    m = OutcomeMatrix([[1.5, 2], [3, 4]], [[0, 1], [1, 0]])
    assert m.robot_actions == ("0", "1")
    again = OutcomeMatrix.from_json(m.to_json())
    assert again == m and hash(again) == hash(m)
    assert OutcomeMatrix.from_dict(m.to_dict()) == m


def test_swapped_transposes_and_swaps_roles():
    m = OutcomeMatrix([[1, 2, 3], [4, 5, 6]], [[7, 8, 9], [10, 11, 12]], ("a", "b"), ("x", "y", "z"))
    s = m.swapped()
    assert s.robot.tolist() == [[7, 10], [8, 11], [9, 12]]
    assert s.human.tolist() == [[1, 4], [2, 5], [3, 6]]
    assert s.robot_actions == ("x", "y", "z") and s.swapped() == m


@pytest.mark.parametrize(
    ("robot", "human", "labels", "message"),
    [
        ([[1, math.nan], [0, 0]], [[0, 0], [0, 0]], {}, r"robot outcome \[0\]\[1\] is not finite"),
        ([[1, 0], [0, 0]], [[0, 0], [math.inf, 0]], {}, r"human outcome \[1\]\[0\] is not finite"),
        ([[1, "x"], [0, 0]], [[0, 0], [0, 0]], {}, r"robot outcome \[0\]\[1\] is not a number"),
        ([[1, True], [0, 0]], [[0, 0], [0, 0]], {}, r"robot outcome \[0\]\[1\] is not a number"),
        ([[1, 2], [3]], [[0, 0], [0, 0]], {}, "robot outcomes are ragged"),
        ([[1, 2], [3, 4]], [[0, 0, 0], [0, 0, 0]], {}, "robot outcomes are 2x2 but human outcomes are 2x3"),
        ([], [], {}, "robot outcomes are empty"),
        ([[]], [[]], {}, "robot outcomes row 0 is empty"),
        ("12", [[0]], {}, "robot outcomes must be a list of rows"),
        ([1, 2], [[0]], {}, "robot outcomes row 0 is not a list"),
        ([[1, 2], [3, 4]], [[0, 0], [0, 0]], {"robot_actions": ("a",)}, "robot has 2 actions but 1 labels"),
        ([[1, 2], [3, 4]], [[0, 0], [0, 0]], {"human_actions": ("a", "a")},
         "human action labels are duplicated: a"),
        ([[1, 2], [3, 4]], [[0, 0], [0, 0]], {"robot_actions": ("a", "")}, "non-empty strings"),
    ],
)
def test_refuses_bad_input_naming_the_problem(robot, human, labels, message):
    with pytest.raises(ValueError, match=message):
        OutcomeMatrix(robot, human, **labels)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("{", "not valid JSON"),
        ("[1, 2]", "must be a JSON object"),
        ('{"robot": [[1]]}', "lacks 'human'"),
        ('{"robot": [[1]], "human": [[1]], "colour": 1}', r"unknown key\(s\) \['colour'\]"),
        ('{"robot": [[NaN]], "human": [[1]]}', "not finite"),
    ],
)
def test_refuses_bad_json(text, message):
    with pytest.raises(ValueError, match=message):
        OutcomeMatrix.from_json(text)
