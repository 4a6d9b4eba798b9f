"""The platform layout's shelf: placements along it, and props that really rest on it in the simulation."""

from __future__ import annotations

import numpy as np
import pytest

from sitrobot.errors import SitrobotError
from sitrobot.world.arena import ZONES
from sitrobot.world.platform import PLATFORM
from sitrobot.world.props import prop_geometry
from sitrobot.world.scene import build_scene, warning_count


def test_placements_lie_along_the_shelf_apart_and_too_many_are_refused():
    kinds = ["victim_light", "hazard_light", "victim_light", "hazard_light"]
    halves = [(prop_geometry(k).half_x_m, prop_geometry(k).half_y_m) for k in kinds]
    spots = PLATFORM.placements(halves, np.random.default_rng(3), clearance=0.3)
    assert spots == PLATFORM.placements(halves, np.random.default_rng(3), clearance=0.3)  # seeded
    spans = sorted((x - hy, x + hy) for (x, y, yaw), (_, hy) in zip(spots, halves, strict=True))
    inner = (PLATFORM.x_min + PLATFORM.rim_width_m, PLATFORM.x_max - PLATFORM.rim_width_m)  # inside the rim
    assert inner[0] <= spans[0][0] and spans[-1][1] <= inner[1]
    assert all(b[0] - a[1] >= 0.3 - 1e-9 for a, b in zip(spans, spans[1:], strict=False))
    assert all(y == PLATFORM.center[1] and abs(abs(yaw) - np.pi / 2) < 1e-12 for _, y, yaw in spots)
    with pytest.raises(SitrobotError, match="holds 4 props, not 5"):
        PLATFORM.placements(halves + halves[:1], np.random.default_rng(3), clearance=0.3)
    floor = PLATFORM.floor_zone(ZONES["disaster"])
    assert floor.y_max == pytest.approx(PLATFORM.y_min - PLATFORM.lane_m)


def test_a_light_prop_put_on_the_platform_rests_there_and_heavy_ones_spawn_on_the_floor():
    scene = build_scene({"victim_light": 1, "hazard_light": 1, "hazard_heavy": 2}, robots=("robot",),
                        platform=PLATFORM, raised_kinds=("victim_light", "hazard_light"))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(7))
    physics.step(1000)  # 2 s
    raised = scene.raised(physics)
    assert sorted(p.kind for p in raised) == ["hazard_light", "victim_light"]
    for prop in raised:
        body = physics.bind(prop.body)
        assert body.xpos[2] == pytest.approx(PLATFORM.height_m, abs=0.01)  # on the shelf, not sunk or fallen
        assert np.linalg.norm(body.cvel) < 1e-2  # at rest
    floor = PLATFORM.floor_zone(ZONES["disaster"])
    for prop in scene.props_of("hazard_heavy"):
        position = prop.position(physics)
        assert floor.contains(position) and abs(position[2]) < 0.01
    assert warning_count(physics) == 0



def test_the_shelf_has_a_rim_and_its_props_stand_inside_it():
    """Four static rim boxes on the shelf's top edges; props put on the shelf touch the top, not the rim
    (what the rim stops is the base arm's push in learning trials 12 and 21, tests/experiments)."""
    scene = build_scene({"victim_light": 2, "hazard_light": 2}, robots=("robot",), platform=PLATFORM,
                        raised_kinds=("victim_light", "hazard_light"))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(11))
    physics.step(1000)  # 2 s
    model = physics.model
    rim = {model.name2id(f"platform_rim_{side}", "geom") for side in ("front", "back", "left", "right")}
    assert len(rim) == 4
    top = PLATFORM.height_m + PLATFORM.rim_height_m
    for g in rim:
        assert physics.data.geom_xpos[g][2] + model.geom_size[g][2] == pytest.approx(top)
    touching = {int(c.geom1) for c in physics.data.contact} | {int(c.geom2) for c in physics.data.contact}
    assert not rim & touching
    assert len(scene.raised(physics)) == 4 and warning_count(physics) == 0
