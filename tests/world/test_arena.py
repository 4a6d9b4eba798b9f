"""Zones as data: they match the painted geoms of arena.xml and answer point and body queries."""

from __future__ import annotations

import numpy as np
import pytest

from sitrobot.errors import SitrobotError
from sitrobot.world.arena import ZONES, CleanupArena, zone, zone_of
from sitrobot.world.scene import STAGING_SLOTS, build_scene


def test_zone_data_matches_the_painted_geoms():
    arena = CleanupArena()
    for name, z in ZONES.items():
        geom = arena.mjcf_model.find("geom", f"zone_{name}")
        assert geom is not None, name
        np.testing.assert_allclose(geom.pos[:2], z.center, atol=1e-9)
        np.testing.assert_allclose(2 * np.asarray(geom.size[:2]), z.size, atol=1e-9)


def test_figure6_layout():
    disaster, disposal, triage = ZONES["disaster"], ZONES["disposal"], ZONES["triage"]
    assert disposal.y_max < disaster.y_min  # disposal toward the bottom
    assert triage.x_min > disaster.x_max  # triage to the right


@pytest.mark.parametrize(
    "point, expected",
    [((0.0, 1.0), "disaster"), ((-3.0, -1.2, 0.3), "disaster"), ((0.0, -4.0), "disposal"),
     ((4.6, 1.3), "triage"), ((-4.85, -3.45), "staging"), ((0.0, -2.0), None), ((3.0, 0.0), None),
     ((10.0, 10.0), None)],
)
def test_zone_of_known_points(point, expected):
    assert zone_of(point) == expected


def test_zones_do_not_overlap():
    names = list(ZONES)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            za, zb = ZONES[a], ZONES[b]
            apart_x = za.x_max <= zb.x_min or zb.x_max <= za.x_min
            assert apart_x or za.y_max <= zb.y_min or zb.y_max <= za.y_min


def test_unknown_zone_names_the_known_ones():
    known = "known: disaster, disposal, triage, staging"
    with pytest.raises(SitrobotError, match=f"unknown zone 'kitchen'; {known}"):
        zone("kitchen")


def test_body_zone_of_robots_and_props():
    scene = build_scene({"hazard_light": 1})
    physics = scene.physics()
    scene.reset(physics, np.random.RandomState(0))
    for k, robot in enumerate(scene.robots.values()):
        assert scene.arena.body_zone(physics, robot) == "staging"
        assert robot.base_pose(physics)[:2] == pytest.approx(STAGING_SLOTS[k][:2], abs=1e-9)
    assert scene.arena.body_zone(physics, scene.props[0]) == "disaster"
    assert scene.arena.body_zone(physics, scene.props[0].body) == "disaster"
