"""Camera perception (overhead segmentation render) counts what state perception counts."""

from __future__ import annotations

import numpy as np
import pytest

from sitrobot.errors import UsageError
from sitrobot.tasks.cleanup_rescue.perception import camera_counts, perceive, pixel_to_floor, state_counts
from sitrobot.world.arena import zone
from sitrobot.world.scene import build_scene


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_camera_equals_state_perception_on_seeded_scenes(seed):
    rng = np.random.RandomState(seed)
    weight = ("light", "heavy")[seed % 2]
    victims, hazards = int(rng.randint(1, 7)), int(rng.randint(1, 7))
    scene = build_scene({f"victim_{weight}": victims, f"hazard_{weight}": hazards})
    physics = scene.physics()
    scene.reset(physics, rng)
    expected = {"victim": victims, "hazard": hazards}
    assert state_counts(physics, scene) == expected
    assert camera_counts(physics, scene) == expected


def test_an_object_outside_the_disaster_area_is_not_counted_by_either():
    scene = build_scene({"victim_light": 2, "hazard_light": 3})
    physics = scene.physics()
    scene.reset(physics, np.random.RandomState(5))
    triage = zone("triage")
    victim = scene.props_of("victim")[0]
    victim.set_pose(physics, position=(*triage.center, 0.0))  # as if already rescued
    physics.forward()
    assert state_counts(physics, scene) == {"victim": 1, "hazard": 3}
    assert camera_counts(physics, scene) == {"victim": 1, "hazard": 3}


def test_the_overhead_pixel_centre_projects_under_the_camera():
    scene = build_scene({})
    physics = scene.physics()
    physics.forward()
    camera_id = int(physics.bind(scene.arena.overhead_camera).element_id)
    centre = pixel_to_floor(physics, camera_id, 160.0, 120.0, 320, 240)
    np.testing.assert_allclose(centre[:2], physics.data.cam_xpos[camera_id][:2], atol=1e-9)
    assert centre[2] == pytest.approx(0.0)


def test_unknown_perception_is_refused():
    scene = build_scene({})
    with pytest.raises(UsageError, match="known: state, camera"):
        perceive(scene.physics(), scene, "sonar")
