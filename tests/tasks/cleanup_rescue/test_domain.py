"""The domain facts agree with the models and the situation module they describe."""

from __future__ import annotations

from dm_control import mjcf

from sitrobot.situation import figure1
from sitrobot.tasks.cleanup_rescue import domain
from sitrobot.world.arena import ZONES, CleanupArena
from sitrobot.world.scene import STAGING_SLOTS, build_scene


def test_actions_and_conditions_are_figure_1s():
    assert domain.ACTIONS == figure1("independent", victims=1, hazards=1).robot_actions
    assert set(domain.CONDITIONS) == {"independent", "dependent"}


def test_every_action_fetches_a_category_to_a_zone_of_the_arena():
    assert set(domain.ACTION_CATEGORY) == set(domain.ACTIONS)
    assert set(domain.ACTION_CATEGORY.values()) == set(domain.CATEGORIES) == set(domain.GOAL_ZONE)
    for action in domain.ACTIONS:
        category, zone = domain.destination(action)
        assert domain.ACTION_CATEGORY[action] == category and zone in ZONES
    assert domain.SEARCH_ZONE in ZONES


def test_the_control_period_is_a_whole_number_of_the_arenas_physics_steps():
    physics = mjcf.Physics.from_mjcf_model(CleanupArena().mjcf_model)
    assert physics.model.opt.timestep == domain.PHYSICS_TIMESTEP_S
    assert domain.PHYSICS_STEPS_PER_CONTROL_STEP * domain.PHYSICS_TIMESTEP_S == domain.CONTROL_TIMESTEP_S


def test_the_scene_has_one_robot_per_role_at_its_staging_pose():
    scene = build_scene([])
    assert tuple(scene.robots) == domain.ROLES
    assert tuple(scene.start_poses.values()) == STAGING_SLOTS[: len(domain.ROLES)]
