"""The state-machine framework: transitions, timeouts, failures, the log."""

import pytest

from sitrobot.errors import SitrobotError
from sitrobot.skills.state_machine import DONE, STATES, StateMachine, StateSpec


def machine() -> StateMachine:
    specs = [StateSpec(name, timeout_s=1.0 + i, timeout_reason=f"{name} took too long") for i, name in
             enumerate(STATES)]
    return StateMachine(specs, "locate", start_time_s=0.5, name="test")


def test_states_are_those_of_section_4_1():
    assert STATES == ("locate", "go_to", "pre_grasp", "grasp", "lift", "transport", "place", "release",
                      "retreat", "return")


def test_transitions_are_logged_and_time_in_state_restarts():
    m = machine()
    assert m.time_in_state(1.0) == pytest.approx(0.5)
    m.transition("go_to", 1.25, "found hazard_0")
    assert m.state == "go_to" and m.time_in_state(2.0) == pytest.approx(0.75)
    assert m.log() == [{"t": 1.25, "from": "locate", "to": "go_to", "reason": "found hazard_0"}]


def test_timeout_fires_only_after_the_states_own_limit():
    m = machine()
    m.transition("go_to", 0.0)  # go_to's timeout is 2 s
    assert not m.timed_out(2.0)
    assert m.timed_out(2.01)


def test_failure_keeps_first_reason_and_finish_reports_it():
    m = machine()
    m.fail("grasp: no finger contact")
    m.fail("later reason")
    m.transition("return", 3.0, "giving up")
    m.finish(4.0)
    assert m.done and m.success is False and m.failure_reason == "grasp: no finger contact"
    assert m.transitions[-1].target == DONE and m.transitions[-1].reason == "grasp: no finger contact"
    assert not m.timed_out(1e9)


def test_success_when_no_failure():
    m = machine()
    m.finish(1.0)
    assert m.success is True and m.failure_reason == ""


def test_bad_states_are_refused_with_names():
    m = machine()
    with pytest.raises(SitrobotError, match="unknown state 'fly'"):
        m.transition("fly", 1.0)
    with pytest.raises(SitrobotError, match="timeout_s must be > 0"):
        StateSpec("x", 0.0, "")
    with pytest.raises(SitrobotError, match="duplicate"):
        StateMachine([StateSpec("a", 1, ""), StateSpec("a", 1, "")], "a")
    m.finish(1.0)
    with pytest.raises(SitrobotError, match="done"):
        m.transition("locate", 2.0)


def test_a_state_may_be_allowed_past_its_timeout_until_it_ends():
    m = machine()
    m.transition("transport", 0.0)  # transport's timeout is 6 s
    m.allow_until(10.0)
    m.allow_until(8.0)  # a deadline is never moved earlier
    assert not m.timed_out(9.9)
    assert m.timed_out(10.01)
    m.transition("place", 10.0)  # the allowance ends with the state: place's own timeout (7 s) holds
    assert m.timed_out(17.01) and not m.timed_out(16.9)
    m.transition("release", 20.0)
    m.allow_until(0.0)  # an allowance earlier than the timeout changes nothing
    assert not m.timed_out(27.9) and m.timed_out(28.01)
