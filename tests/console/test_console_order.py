"""Counterbalancing of a study's conditions (Latin squares) and the participant's order."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sitrobot.console.order import balanced_latin_square, condition_order, latin_square_rows
from sitrobot.errors import UsageError


@given(st.integers(1, 9))
def test_every_condition_takes_every_position_equally_often(n):
    rows = [balanced_latin_square(n, r) for r in range(latin_square_rows(n))]
    assert all(sorted(row) == list(range(n)) for row in rows)
    for position in range(n):
        counts = [sum(row[position] == c for row in rows) for c in range(n)]
        assert len(set(counts)) == 1


@given(st.integers(2, 9))
def test_every_condition_follows_every_other_equally_often(n):
    rows = [balanced_latin_square(n, r) for r in range(latin_square_rows(n))]
    pairs = [(a, b) for row in rows for a, b in itertools.pairwise(row)]
    counts = {pair: pairs.count(pair) for pair in itertools.permutations(range(n), 2)}
    assert len(set(counts.values())) == 1


def test_the_square_of_four_conditions():
    assert [balanced_latin_square(4, r) for r in range(4)] == [
        [0, 1, 3, 2], [1, 2, 0, 3], [2, 3, 1, 0], [3, 0, 2, 1]]
    assert balanced_latin_square(4, 4) == balanced_latin_square(4, 0)


def test_orders_by_participant_index():
    assert condition_order("latin_square", 4, 2) == [1, 2, 0, 3]
    assert condition_order("fixed", 3, 7) == [0, 1, 2]
    shuffled = condition_order("random", 6, 3, seed=2008)
    assert sorted(shuffled) == list(range(6)) and shuffled == condition_order("random", 6, 3, seed=2008)
    with pytest.raises(UsageError, match="unknown order 'alphabetical'; known: latin_square, fixed, random"):
        condition_order("alphabetical", 3, 1)
    with pytest.raises(UsageError, match="participant index must be a whole number >= 1"):
        condition_order("latin_square", 3, 0)
