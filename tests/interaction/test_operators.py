"""Operator types: the nine transformations, random, switch, prompt, and the registry's checks."""

from __future__ import annotations

import io

import numpy as np
import pytest

from sitrobot.errors import UsageError
from sitrobot.interaction.operators import (
    OperatorContext,
    OperatorKind,
    check_operator,
    make_operator,
    operator_kinds,
    register_operator,
)
from sitrobot.interaction.view import round_view
from sitrobot.situation import ACTIONS, TRANSFORMATION_NAMES, partner_actions

VIEWS = [round_view(1, c, v, h)
         for c in ("independent", "dependent") for v in range(1, 7) for h in range(1, 7)]


@pytest.mark.parametrize("name", TRANSFORMATION_NAMES)
def test_a_transformation_operator_acts_as_the_partner_model_predicts_its_type(name):
    operator = make_operator(name)
    for view in VIEWS:
        m = view.matrix
        assert operator.act(view) == ACTIONS[int(partner_actions(m.robot[None], m.human[None], name)[0])]
    assert operator.type_at(1) == operator.type_at(5) == name


def test_the_max_own_operator_is_the_papers_static_human():
    # V=3, H=4 dependent: the operator's own best cell is rescue (V = 3 > H/2 = 2)
    assert make_operator("max_own").act(round_view(1, "dependent", 3, 4)) == "rescue"
    assert make_operator("max_own").act(round_view(1, "dependent", 1, 4)) == "cleanup"  # H/2 >= V


def test_random_is_seeded_and_uses_both_actions():
    def actions(seed):
        operator = make_operator("random", OperatorContext(seed=np.random.SeedSequence(seed)))
        return [operator.act(view) for view in VIEWS]

    assert actions(1) == actions(1)
    assert actions(1) != actions(2)
    assert 0.3 < actions(1).count("rescue") / len(VIEWS) < 0.7
    with pytest.raises(UsageError, match="the random operator needs a seed"):
        make_operator("random")


def test_switch_changes_type_from_round_k():
    operator = make_operator("switch:max_own,max_other,3")
    # dependent V=4, H=2: max_own rescues (V > H/2), max_other cleans up (robot's H > V/2)
    actions = [operator.act(round_view(r, "dependent", 4, 2)) for r in range(1, 6)]
    assert actions == ["rescue", "rescue", "cleanup", "cleanup", "cleanup"]
    assert [operator.type_at(r) for r in (1, 2, 3)] == ["max_own", "max_own", "max_other"]
    mixed = make_operator("switch:random,max_own,2", OperatorContext(seed=np.random.SeedSequence(0)))
    assert mixed.type_at(1) is None and mixed.type_at(2) == "max_own"


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("bogus", "unknown operator 'bogus'; known: max_own, min_own, .*random, .*switch:A,B,K, prompt, web, "
                  "web-drive"),
        ("web:3", "operator 'web' takes no argument"),
        ("max_own:2", "operator 'max_own' takes no argument"),
        ("switch:max_own,max_joint", "operator switch needs three parts"),
        ("switch:max_own,prompt,2", "'prompt' cannot be switched to or from"),
        ("switch:max_own,max_joint,x", "the round K must be a whole number >= 1, got 'x'"),
        ("switch:max_own,max_joint,0", "the round K must be a whole number >= 1, got 0"),
        (3, "an operator must be named by a string"),
    ],
)
def test_bad_specs_get_one_clear_line(spec, message):
    with pytest.raises(UsageError, match=message):
        check_operator(spec)


def test_the_prompt_operator_asks_each_round():
    stdin, stdout = io.StringIO("r\ncleanup\n"), io.StringIO()
    operator = make_operator("prompt", OperatorContext(stdin=stdin, stdout=stdout))
    assert operator.act(round_view(1, "independent", 3, 2)) == "rescue"
    assert operator.act(round_view(2, "independent", 2, 1)) == "cleanup"
    assert "Round 2: 2 victims and 1 hazards left" in stdout.getvalue()
    assert operator.type_at(1) is None


def test_another_front_end_registers_its_own_kind():
    class Always:
        def __init__(self, action):
            self.spec, self.action = f"always:{action}", action

        def act(self, view):
            return self.action

        def type_at(self, round):
            return None

    def check(argument):
        if argument not in ACTIONS:
            raise UsageError(f"always: the action must be one of {ACTIONS}, got {argument!r}")

    register_operator(OperatorKind("always", "one action always", check, lambda a, c: Always(a)))
    try:
        assert "always" in operator_kinds()
        assert make_operator("always:rescue").act(VIEWS[0]) == "rescue"
        with pytest.raises(UsageError, match="always: the action must be one of"):
            check_operator("always:fly")
        with pytest.raises(ValueError, match="already exists"):
            register_operator(OperatorKind("always", "", check, lambda a, c: Always(a)))
    finally:
        from sitrobot.interaction import operators

        operators._KINDS.pop("always")


def test_the_console_operators_ask_the_person_and_fall_back_to_max_own():
    asked = []

    def ask(matrix, situation):
        asked.append(situation)
        return None if len(asked) > 1 else "cleanup"  # answers once, then times out

    operator = make_operator("web", OperatorContext(ask=ask))
    view = round_view(2, "dependent", 4, 2)
    assert operator.act(view) == "cleanup"
    assert operator.act(view) == make_operator("max_own").act(view) == "rescue"
    assert asked[0] == {"condition": "dependent", "victims": 4, "hazards": 2}
    with pytest.raises(UsageError, match="needs the operator's console"):
        make_operator("web-drive")
