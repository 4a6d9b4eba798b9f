"""A trial's configuration: count ranges, refusals naming what is wrong, and the drawn counts."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sitrobot.errors import UsageError
from sitrobot.tasks.cleanup_rescue.trial import draw_counts
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig, count_range, parse_count_range


@pytest.mark.parametrize(("text", "expected"), [("3", (3, 3)), ("1..6", (1, 6)), ("2-4", (2, 4))])
def test_command_line_ranges(text, expected):
    assert parse_count_range(text, "--victims") == expected


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (0, r"--victims must lie within 1..6 with low <= high, got 0..0"),
        (7, r"got 7..7"),
        ((3, 1), r"got 3..1"),
        ((0, 6), r"got 0..6"),
        ((1, 7), r"got 1..7"),
        (True, r"must be a count or a \[low, high\] range"),
        (1.5, r"must be a count or a \[low, high\] range"),
        ((1, 2, 3), r"must be a count or a \[low, high\] range"),
        ((1, 2.5), r"must be whole numbers"),
    ],
)
def test_bad_ranges_are_refused_naming_the_flag(value, message):
    with pytest.raises(UsageError, match=message):
        count_range(value, "--victims")


@pytest.mark.parametrize("text", ["x", "1..2..3", "", "1.5"])
def test_unparseable_ranges_are_refused(text):
    with pytest.raises(UsageError, match="--hazards must be a count like 3 or a range like 1..6"):
        parse_count_range(text, "--hazards")


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("condition", "bogus", "unknown condition 'bogus'; known: independent, dependent"),
        ("strategy", "bogus", "unknown strategy 'bogus'"),
        ("operator", "bogus", "unknown operator 'bogus'; known: max_own, min_own, "),
        ("perception", "bogus", "unknown perception 'bogus'; known: state, camera"),
        ("time_limit_s", 0.0, "time_limit_s must be a positive number of seconds"),
        ("time_limit_s", float("nan"), "time_limit_s must be a positive number of seconds"),
        ("time_limit_s", float("inf"), "time_limit_s must be a positive number of seconds"),
        ("time_limit_s", "x", "time_limit_s must be a positive number of seconds"),
    ],
)
def test_bad_fields_are_refused(field, value, message):
    with pytest.raises(UsageError, match=message):
        TrialConfig(**{field: value})


@given(st.integers(1, 6), st.integers(0, 5), st.integers(0, 2**32 - 1))
def test_drawn_counts_lie_in_the_ranges(low, width, seed):
    high = min(6, low + width)
    config = TrialConfig(victims=(low, high), hazards=(low, high))
    victims, hazards = draw_counts(config, np.random.SeedSequence(seed))
    assert low <= victims <= high and low <= hazards <= high
    assert (victims, hazards) == draw_counts(config, np.random.SeedSequence(seed))


def test_a_partner_prior_is_partner_models_normalised_and_left_out_when_uniform():
    from sitrobot.situation import PARTNER_TYPES

    config = TrialConfig(strategy="partner_model", partner_prior={t: 2.0 for t in PARTNER_TYPES})
    assert config.prior_dict() == pytest.approx({**{t: 1 / 9 for t in PARTNER_TYPES}, "random": 0.0})
    assert config.to_dict()["partner_prior"] == config.prior_dict()
    again = TrialConfig(**config.to_dict())  # a record's config gives the trial back
    assert again.prior_dict() == pytest.approx(config.prior_dict())
    assert again.to_dict() | {"partner_prior": None} == config.to_dict() | {"partner_prior": None}
    assert "partner_prior" not in TrialConfig(strategy="partner_model").to_dict()
    with pytest.raises(UsageError, match="belief of strategy 'partner_model', not of 'situation'"):
        TrialConfig(strategy="situation", partner_prior=config.partner_prior)
    with pytest.raises(UsageError, match="not of 'partner_model:told'"):  # the ceiling is told, not taught
        TrialConfig(strategy="partner_model:told", partner_prior=config.partner_prior)
    prior = {"max_own": 1.0, "random": 1.0, **{t: 0.0 for t in PARTNER_TYPES[1:]}}
    carried = TrialConfig(strategy="partner_model:carry", partner_prior=prior)
    assert carried.prior_dict()["random"] == pytest.approx(0.5)
    with pytest.raises(UsageError, match="partner_prior: .*missing: max_own"):
        TrialConfig(strategy="partner_model", partner_prior={t: 1.0 for t in PARTNER_TYPES[1:]})
    with pytest.raises(UsageError, match="partner_prior must map operator types"):
        TrialConfig(strategy="partner_model", partner_prior=0.5)
