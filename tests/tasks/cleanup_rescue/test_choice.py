"""Both robots' choices from the Figure 1 matrix, including a person at the operator prompt."""

from __future__ import annotations

import io

import pytest

from sitrobot.errors import UsageError
from sitrobot.tasks.cleanup_rescue.choice import choose


def test_the_control_robot_maximises_its_own_outcome():
    # dependent, 3 victims and 4 hazards: the robot's own best cell is cleanup (H = 4 > V/2),
    # the operator's is rescue (V = 3 > H/2): they miss each other and both get 0
    choice = choose("dependent", victims=3, hazards=4, strategy="max_own", operator="max_own")
    assert (choice.robot_action, choice.operator_action) == ("cleanup", "rescue")
    assert choice.cell() == (0.0, 0.0)


def test_situation_analysis_coordinates_in_the_dependent_situation():
    choice = choose("dependent", victims=5, hazards=2, strategy="situation", operator="max_own")
    assert choice.decision.transformation == "max_joint"
    assert (choice.robot_action, choice.operator_action) == ("rescue", "rescue")
    assert choice.cell() == (2.5, 5.0)  # robot V/2, operator V


@pytest.mark.parametrize("count", [1, 3, 6])
def test_a_tie_of_the_robots_actions_goes_to_the_operators_action(count):
    # V = H: max_joint gives [[1.5 H, 0], [0, 1.5 V]], a tie; the operator's max_own rescues (V > H/2),
    # so the robot joins it instead of leaving both lone lifts to fail
    choice = choose("dependent", victims=count, hazards=count, strategy="situation", operator="max_own")
    assert choice.decision.transformation == "max_joint" and choice.decision.tie == "partner"
    assert (choice.robot_action, choice.operator_action) == ("rescue", "rescue")
    assert choice.cell() == (count / 2, float(count))


@pytest.mark.parametrize(
    ("typed", "action", "cell"),
    [("fly\nCLEANUP\n", "cleanup", (4.0, 2.0)),  # robot H, operator H/2
     ("fly\nr\n", "rescue", (4.0, 3.0))],  # robot H, operator V
)
def test_prompt_operator_reads_the_action_from_standard_input(typed, action, cell):
    stdin, stdout = io.StringIO(typed), io.StringIO()
    choice = choose("independent", victims=3, hazards=4, strategy="max_own", operator="prompt",
                    stdin=stdin, stdout=stdout)
    assert choice.operator_action == action
    assert choice.robot_action == "cleanup"
    text = stdout.getvalue()
    assert "'fly' is not an action" in text and text.count("[cleanup/rescue]") == 2
    assert choice.cell() == cell


def test_prompt_operator_without_an_answer_is_a_clear_error():
    with pytest.raises(UsageError, match="standard input ended"):
        choose("independent", 1, 1, "max_own", "prompt", stdin=io.StringIO(""), stdout=io.StringIO())
