"""Lift capacity: one robot lifts the light props; a heavy prop (mass M) needs two, because the measured
capacity C of one robot's arm and friction grasp satisfies M/2 < C < M (models/victim/README.md)."""

from __future__ import annotations

import pytest

from sitrobot.bench.lift import LIFT_CAPACITY_KG, lift_capacity_sweep, lift_trial
from sitrobot.world.props import PROP_KINDS, prop_geometry

LIGHT = [k for k in PROP_KINDS if k.endswith("_light")]
HEAVY = [k for k in PROP_KINDS if k.endswith("_heavy")]


def test_stated_masses_against_the_stated_capacity():
    for kind in LIGHT:
        assert prop_geometry(kind).mass_kg < LIFT_CAPACITY_KG / 2  # with margin
    for kind in HEAVY:
        mass = prop_geometry(kind).mass_kg
        assert mass / 2 < LIFT_CAPACITY_KG < mass


def test_capacity_is_what_the_simulation_measures():
    # 10 % below C per gripper is held in a two-robot lift, 10 % above slips out.
    (low, held_low), (high, held_high) = lift_capacity_sweep([0.9 * LIFT_CAPACITY_KG, 1.1 * LIFT_CAPACITY_KG])
    assert held_low and not held_high


@pytest.mark.parametrize("kind", LIGHT)
def test_one_robot_lifts_a_light_prop_level_and_carries_it(kind):
    result = lift_trial(kind, n_robots=1, lift_m=0.3, carry_v=0.5, carry_s=2.0)
    assert result.lifted and result.warnings == 0
    assert result.travel_m == pytest.approx(0.5 * 1.5, rel=0.05)  # 2 s at 0.5 m/s less the ramps
    assert result.prop_rise_m == pytest.approx(result.handle_rise_m, abs=0.03)  # held level, not swung
    assert result.handle_slip_m < 0.01


@pytest.mark.parametrize("kind", HEAVY)
def test_one_robot_only_tips_a_heavy_prop(kind):
    result = lift_trial(kind, n_robots=1, lift_m=0.3)  # 0.5 m: the top grasp's highest point
    assert not result.lifted and result.warnings == 0
    assert result.handle_rise_m > 0.05 or result.handle_slip_m > 0.05  # tipped one end, or lost the grip


@pytest.mark.parametrize("kind", HEAVY)
def test_two_robots_lift_a_heavy_prop_and_carry_it(kind):
    result = lift_trial(kind, n_robots=2, lift_m=0.3, carry_v=0.3, carry_s=2.0)
    assert result.lifted and result.warnings == 0
    assert result.travel_m == pytest.approx(0.3 * 1.5, rel=0.05)
    assert result.handle_rise_m > 0.2
