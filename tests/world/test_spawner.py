"""The spawner: inside the disaster area, upright, no overlaps, reproducible, clear refusal."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.errors import SitrobotError
from sitrobot.world.arena import ZONES
from sitrobot.world.props import PROP_KINDS, prop_geometry
from sitrobot.world.scene import build_scene
from sitrobot.world.spawner import _corners, _overlap, sample_placements

HALVES = [(prop_geometry(k).half_x_m, prop_geometry(k).half_y_m) for k in PROP_KINDS for _ in range(3)]


def _check(placements, halves, clearance, zone):
    grown = [(hx + clearance / 2, hy + clearance / 2) for hx, hy in halves]
    corners = [_corners(h, p) for h, p in zip(grown, placements, strict=True)]
    for c in corners:
        assert np.all(c[:, 0] >= zone.x_min - 1e-9) and np.all(c[:, 0] <= zone.x_max + 1e-9)
        assert np.all(c[:, 1] >= zone.y_min - 1e-9) and np.all(c[:, 1] <= zone.y_max + 1e-9)
    for i in range(len(corners)):
        for j in range(i + 1, len(corners)):
            assert not _overlap(corners[i], corners[j]), (i, j)


@given(seed=st.integers(0, 2**31 - 1))
@settings(max_examples=15, deadline=None)
def test_twelve_objects_fit_without_overlap(seed):
    placements = sample_placements(HALVES, np.random.RandomState(seed), "disaster", clearance=0.3)
    _check(placements, HALVES, 0.3, ZONES["disaster"])


def test_overlap_test_on_known_rectangles():
    from sitrobot.world.spawner import Placement

    a = _corners((1.0, 0.2), Placement(0.0, 0.0, 0.0))
    assert _overlap(a, _corners((1.0, 0.2), Placement(0.0, 0.3, 0.0)))  # 0.1 m band shared
    assert not _overlap(a, _corners((1.0, 0.2), Placement(0.0, 0.41, 0.0)))
    assert _overlap(a, _corners((1.0, 0.2), Placement(0.0, 0.0, math.pi / 2)))  # a cross
    # Turned by 45 deg, a square's corner reaches 0.2 * sqrt(2) = 0.283 m from its centre.
    assert not _overlap(a, _corners((0.2, 0.2), Placement(0.0, 0.2 + 0.29, math.pi / 4)))
    assert _overlap(a, _corners((0.2, 0.2), Placement(0.0, 0.2 + 0.27, math.pi / 4)))


def test_same_seed_same_arrangement_and_different_seed_different():
    first = sample_placements(HALVES, np.random.RandomState(5))
    assert first == sample_placements(HALVES, np.random.RandomState(5))
    assert first != sample_placements(HALVES, np.random.RandomState(6))
    generator = sample_placements(HALVES, np.random.default_rng(5))
    assert generator == sample_placements(HALVES, np.random.default_rng(5))


def test_too_many_objects_are_refused_with_a_clear_error():
    message = r"48 objects need 48.0 m\^2 with 0.3 m clearance but the disaster area is 27.5 m\^2"
    with pytest.raises(SitrobotError, match=message):
        sample_placements(HALVES * 4, np.random.RandomState(0))
    with pytest.raises(SitrobotError, match="could not fit 26 objects in the disaster area"):
        sample_placements(HALVES * 2 + HALVES[:2], np.random.RandomState(0), restarts=3)


def test_spawned_props_are_upright_at_rest_inside_the_disaster_area():
    scene = build_scene()
    physics = scene.physics()
    scene.reset(physics, np.random.RandomState(9))
    for _ in range(250):
        physics.step()
    for prop in scene.props:
        position = prop.position(physics)
        assert ZONES["disaster"].contains(position)
        assert abs(position[2]) < 1e-3
        up = physics.bind(prop.body).xmat.reshape(3, 3)[:, 2]
        assert up[2] > 0.9999
    scene.reset(physics, np.random.RandomState(9))
    again = [prop.position(physics) for prop in scene.props]
    scene.reset(physics, np.random.RandomState(9))
    np.testing.assert_array_equal(again, [prop.position(physics) for prop in scene.props])


RECTANGLE = st.tuples(st.floats(0.05, 1.0), st.floats(0.05, 1.0), st.floats(-2, 2), st.floats(-2, 2),
                      st.floats(-4, 4))  # half x, half y, centre x, centre y, yaw


@given(a=RECTANGLE, b=RECTANGLE)
@settings(max_examples=200, deadline=None)
def test_vectorised_overlap_agrees_with_the_scalar_one(a, b):
    from sitrobot.world.spawner import Placement, _overlap_many

    ca = _corners(a[:2], Placement(*a[2:]))
    cb = _corners(b[:2], Placement(*b[2:]))
    assert bool(_overlap_many(ca[None], cb)[0]) == _overlap(ca, cb)
