"""Differential drive through wheel-floor friction: straight drive speed and heading, turn in place."""

from __future__ import annotations

import math

import pytest

from sitrobot.bench.drive import drive_trial


@pytest.mark.parametrize("v", [0.3, -0.5])
def test_straight_drive_reaches_speed_within_5_percent_and_holds_heading(v):
    result = drive_trial(v=v, omega=0.0, duration_s=3.0)
    assert result.speed_rel_error < 0.05
    assert abs(result.heading_change_rad) < 0.01
    assert abs(result.lateral_drift_m) < 0.01
    assert result.warnings == 0


def test_turns_in_place():
    result = drive_trial(v=0.0, omega=1.0, duration_s=3.0)
    assert result.yaw_rate_rel_error < 0.1
    assert result.displacement_m < 0.03  # the base's origin stays put while it spins ~3 rad
    assert result.warnings == 0


def test_arc_turns_the_commanded_way():
    result = drive_trial(v=0.3, omega=-0.5, duration_s=2.0)
    assert result.yaw_rate_rad_s == pytest.approx(-0.5, rel=0.1)
    assert result.lateral_drift_m < 0 and not math.isnan(result.speed_m_s)
