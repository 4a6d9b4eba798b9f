"""SituationController: decisions follow the user's matrices, at the chosen rate, with clear errors."""

import math

import numpy as np
import pytest
from dm_env import specs
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.errors import UsageError
from sitrobot.plugin import SituationController
from sitrobot.situation import Mapping, OutcomeMatrix, decide, register_transformation

SPEC = specs.BoundedArray((2,), np.float64, minimum=-1.0, maximum=1.0)


def behaviours(n=2):
    """Behaviour i returns the action (i / 10, -i / 10): which one ran is visible in the action."""
    return [lambda state, i=i: np.array([i / 10, -i / 10]) for i in range(n)]


def fixed(matrix):
    return lambda state: matrix


# a 2x2 situation in each of the paper's three areas (kelley convention)
HIGH_CORRESPONDENCE = OutcomeMatrix([[0, 10], [10, 0]], [[0, 10], [10, 0]])  # coordination: l_hh
ZERO_SUM = OutcomeMatrix([[1, 9], [2, 3]], [[9, 1], [8, 7]])  # partner control, beta = -1: l_hl
OWN_CHOICE = OutcomeMatrix([[9, 8], [1, 0]], [[9, 8], [1, 0]])  # actor control dominates: l_l


@pytest.mark.parametrize("matrix, area, transformation",
                         [(HIGH_CORRESPONDENCE, "l_hh", "max_joint"), (ZERO_SUM, "l_hl", "min_risk"),
                          (OWN_CHOICE, "l_l", "max_own")])
def test_each_area_maps_to_the_papers_transformation_and_its_action(matrix, area, transformation):
    controller = SituationController(fixed(matrix), behaviours())
    controller.bind_action_spec(SPEC)
    action = controller.act(0.0, state=None)
    record = controller.current
    expected = decide(matrix, tie="partner")  # the plug-in's default tie rule
    assert (record.area, record.transformation) == (area, transformation)
    assert record.action_index == expected.action_index
    np.testing.assert_allclose(action, [expected.action_index / 10, -expected.action_index / 10])
    assert record.location_tuple() == expected.location.as_tuple()


cells = st.lists(st.integers(0, 23), min_size=4, max_size=4)


@settings(max_examples=60, deadline=None)
@given(robot=cells, human=cells, convention=st.sampled_from(["kelley", "paper"]))
def test_decisions_follow_the_matrices_the_function_returns(robot, human, convention):
    matrix = OutcomeMatrix(np.reshape(robot, (2, 2)), np.reshape(human, (2, 2)))
    controller = SituationController(fixed(matrix), behaviours(), convention=convention)
    action = controller.act(0.0, None)
    expected = decide(matrix, convention=convention, tie="partner")
    assert controller.current.decision.action_index == expected.action_index
    assert controller.current.area == expected.area
    assert controller.current.transformation == expected.transformation
    assert action[0] == pytest.approx(expected.action_index / 10)


def test_the_situation_function_is_asked_again_when_the_state_changes():
    """The matrix depends on the state: the chosen behaviour switches with it."""
    table = {"a": OutcomeMatrix([[9, 9], [0, 0]], [[0, 0], [0, 0]]),  # row 0 best
             "b": OutcomeMatrix([[0, 0], [9, 9]], [[0, 0], [0, 0]])}  # row 1 best
    controller = SituationController(lambda state: table[state], behaviours(), period_s=0.0)
    assert controller.act(0.0, "a")[0] == 0.0
    assert controller.act(0.01, "b")[0] == pytest.approx(0.1)
    assert controller.current.behaviour == "1"


@pytest.mark.parametrize("period, dt, steps, expected_times",
                         [(0.1, 0.025, 21, [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]),
                          (0.0, 0.05, 4, [0.0, 0.05, 0.1, 0.15]),
                          (0.07, 0.02, 11, [0.0, 0.08, 0.16])])
def test_hook_fires_at_the_chosen_rate(period, dt, steps, expected_times):
    fired = []
    controller = SituationController(fixed(OWN_CHOICE), behaviours(), period_s=period,
                                     on_decision=lambda r: fired.append(r.time_s))
    for k in range(steps):
        t = sum([dt] * k)  # as a simulator accumulates time
        controller.act(t, None)
        controller.decision(t, None)  # asking twice at one instant never decides twice
    assert fired == pytest.approx(expected_times)
    assert controller.totals.decisions == len(expected_times)


def test_reset_starts_a_new_episode_and_time_going_back_without_it_is_refused():
    fired = []
    controller = SituationController(fixed(OWN_CHOICE), behaviours(), period_s=1.0, on_decision=fired.append)
    controller.act(0.0, None)
    controller.act(0.5, None)
    with pytest.raises(UsageError, match="simulated time went back from 0.5 s to 0 s; call reset()"):
        controller.act(0.0, None)
    controller.reset()
    controller.act(0.0, None)
    assert [r.index for r in fired] == [0, 0]


def test_fixed_transformation_custom_mapping_and_registered_transformation():
    # a fixed control ignores the location
    assert SituationController(fixed(ZERO_SUM), behaviours(), transformation="max_own").decision(
        0, None).transformation == "max_own"
    # a mapping of one's own: l_hl -> max_other
    mine = Mapping(f={"l_l": "max_own", "l_hh": "max_joint", "l_hl": "max_other"})
    record = SituationController(fixed(ZERO_SUM), behaviours(), mapping=mine).decision(0, None)
    assert (record.area, record.transformation) == ("l_hl", "max_other")
    assert record.action_index == decide(ZERO_SUM, mapping=mine).action_index
    # a transformation of one's own, registered with the situation module
    register_transformation("plugin_test_prefer_row_1", lambda r, h: np.array([[0.0, 0.0], [1.0, 1.0]]),
                            replace=True)
    record = SituationController(fixed(OWN_CHOICE), behaviours(),
                                 transformation="plugin_test_prefer_row_1").decision(0, None)
    assert record.action_index == 1 and record.behaviour == "1"


def test_behaviours_by_label_follow_the_matrix_labels():
    matrix = OutcomeMatrix([[0, 0], [9, 9]], [[0, 0], [0, 0]], robot_actions=("wait", "go"))
    ran = []
    controller = SituationController(fixed(matrix), {"go": lambda s: ran.append("go") or [0.0, 0.0],
                                                     "wait": lambda s: ran.append("wait") or [0.0, 0.0]})
    controller.act(0.0, None)
    assert ran == ["go"] and controller.current.behaviour == "go"


def test_random_ties_are_reproducible_from_the_seed():
    tie = OutcomeMatrix([[5, 5], [5, 5]], [[1, 2], [3, 4]])

    def choices(seed):
        controller = SituationController(fixed(tie), behaviours(), seed=seed)
        return [controller.decision(0.1 * k, None).action_index for k in range(40)]

    assert choices(7) == choices(7)
    assert set(choices(7)) == {0, 1}
    assert set(SituationController(fixed(tie), behaviours()).decision(0, None).action_index
               for _ in range(3)) == {0}  # no seed: ties to the first action


# -- errors ---------------------------------------------------------------------------------------------
def run_once(situation, behaviour_list, spec=SPEC, **kwargs):
    controller = SituationController(situation, behaviour_list, name="robot", **kwargs)
    controller.bind_action_spec(spec)
    return controller.act(0.0, None)


@pytest.mark.parametrize("situation, behaviour_list, message", [
    (lambda s: [[1, 2], [3, 4]], behaviours(),
     "robot: the situation function returned list, expected a sitrobot.situation.OutcomeMatrix"),
    (fixed(OWN_CHOICE), behaviours(3),
     "robot: the situation function's matrix has 2 robot actions (0, 1) but 3 behaviours were given"),
    (fixed(OWN_CHOICE), {"0": lambda s: [0, 0]},
     "robot: no behaviour for robot action(s) '1' of the situation function's matrix"),
    (fixed(OWN_CHOICE), [lambda s: [0.0, 0.0, 0.0], lambda s: [0.0, 0.0]],
     "robot: behaviour '0' (<lambda>) returned an action of shape (3,), but the environment's action "
     "spec has shape (2,)"),
    (fixed(OWN_CHOICE), [lambda s: [math.nan, 0.0]] * 2, "returned a non-finite action: [nan, 0.0]"),
    (fixed(OWN_CHOICE), [lambda s: [0.0, 1.5]] * 2,
     "returned an action outside the action spec's bounds: element 1 is 1.5, allowed [-1, 1]"),
    (fixed(OWN_CHOICE), [lambda s: "left"] * 2, "returned str, not an array of numbers"),
])
def test_bad_user_functions_fail_with_one_clear_message(situation, behaviour_list, message):
    with pytest.raises(UsageError) as error:
        run_once(situation, behaviour_list)
    assert message in str(error.value)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize("kwargs, message", [
    ({"situation": "not callable"}, "situation must be a callable state -> OutcomeMatrix, got str"),
    ({"behaviours": [lambda s: 0, 42]}, "behaviour 1 is not callable (int)"),
    ({"behaviours": []}, "no behaviours given"),
    ({"behaviours": lambda s: 0}, "behaviours must be a list of callables"),
    ({"reads": "pixels"}, "reads must be one of physics, observation; got 'pixels'"),
    ({"period_s": -1}, "period_s must be a finite number of seconds >= 0, got -1"),
    ({"transformation": "max_happiness"}, "unknown transformation 'max_happiness'; known: max_own"),
    ({"convention": "mine"}, "unknown convention 'mine'; known: kelley, paper"),
    ({"on_decision": [print, 3]}, "on_decision hooks must be callables, got int"),
    ({"period_s": True}, "period_s must be a finite number of seconds >= 0, got True"),
    ({"mapping": {"l_l": "max_own"}}, "mapping must be a sitrobot.situation.Mapping (or have area(location)"),
    ({"mapping": Mapping(), "transformation": "max_own"},
     "give mapping= or transformation=, not both (a fixed transformation never uses the mapping)"),
    ({"tie": "random"}, "unknown tie rule 'random'; known: first, partner"),
])
def test_bad_arguments_are_refused_at_construction(kwargs, message):
    arguments = {"situation": fixed(OWN_CHOICE), "behaviours": behaviours(), **kwargs}
    with pytest.raises(UsageError) as error:
        SituationController(arguments.pop("situation"), arguments.pop("behaviours"), **arguments)
    assert message in str(error.value)


@pytest.mark.parametrize("matrix", [HIGH_CORRESPONDENCE, ZERO_SUM, OWN_CHOICE])
def test_observation_entries_encode_the_decision_of_each_area(matrix):
    from sitrobot.plugin import LOCATION_KEYS, decision_arrays
    from sitrobot.situation import AREA_NAMES, known_transformations

    record = SituationController(fixed(matrix), behaviours()).decision(0.0, None)
    entries = decision_arrays(record)
    assert AREA_NAMES[int(entries["situation_area"])] == record.area
    assert known_transformations()[int(entries["situation_transformation"])] == record.transformation
    assert int(entries["situation_action"]) == record.action_index
    location = record.location.to_dict()
    np.testing.assert_array_equal(entries["situation_location"],
                                  [np.nan if location[k] is None else location[k] for k in LOCATION_KEYS])


def test_ties_go_to_the_action_best_against_the_partners_by_default():
    # coordination: max_joint [[0, 20], [20, 0]] ties; the partner's max_own takes column 0 (its first
    # best cell), where row 1 pays 20: the default rule meets it, "first" misses it (row 0: 0)
    partner = SituationController(fixed(HIGH_CORRESPONDENCE), behaviours()).decision(0, None)
    first = SituationController(fixed(HIGH_CORRESPONDENCE), behaviours(), tie="first").decision(0, None)
    assert (partner.transformation, partner.action_index, partner.decision.tie) == ("max_joint", 1, "partner")
    assert (first.action_index, first.decision.tie) == (0, "first")
    column = decide(HIGH_CORRESPONDENCE.swapped(), transformation="max_own").action_index
    assert (HIGH_CORRESPONDENCE.robot[partner.action_index, column],
            HIGH_CORRESPONDENCE.robot[first.action_index, column]) == (10, 0)
