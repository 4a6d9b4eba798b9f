"""Slots out of play: parked under the floor, asleep, colliding with nothing; back as built in play."""

from __future__ import annotations

import numpy as np
import pytest

from sitrobot.errors import SitrobotError
from sitrobot.tasks.cleanup_rescue.task import CleanupRescue
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig
from sitrobot.tasks.environment import Environment
from sitrobot.world.parking import HIDDEN_GROUP, PARK_DEPTH_M
from sitrobot.world.scene import build_scene

CONFIG = TrialConfig(condition="independent", strategy="max_own", time_limit_s=5.0)


def _geoms(physics, prop) -> np.ndarray:
    return np.asarray(physics.bind(prop.mjcf_model.find_all("geom")).element_id).ravel()


def _body(physics, prop) -> int:
    return int(physics.bind(prop.body).element_id)


def test_parked_slots_sleep_below_the_floor_and_come_back_as_built():
    task = CleanupRescue(CONFIG, 1, 1, slots=3)
    env = Environment(task, time_limit=CONFIG.time_limit_s, random_state=np.random.RandomState(1),
                      recompile_mjcf_every_episode=False)
    physics = env.physics
    model = physics.model.ptr
    compiled = {p.mjcf_model.model: (model.geom_contype[_geoms(physics, p)].copy(),
                                     model.geom_group[_geoms(physics, p)].copy()) for p in task.scene.slots}
    env.reset()
    assert len(task.scene.props) == 2 and len(task.scene.parked) == 4
    start = {p.mjcf_model.model: p.position(physics) for p in task.scene.parked}
    for _ in range(3):  # 75 physics steps: past MuJoCo's minimum awake time (10 steps)
        env.step(np.zeros(0))
    data = physics.data.ptr
    for prop in task.scene.parked:
        np.testing.assert_array_equal(prop.position(physics), start[prop.mjcf_model.model])
        assert prop.position(physics)[2] == -PARK_DEPTH_M
        assert data.tree_asleep[model.body_treeid[_body(physics, prop)]] >= 0  # asleep
        assert not model.geom_contype[_geoms(physics, prop)].any()
        assert not model.geom_conaffinity[_geoms(physics, prop)].any()
        assert (model.geom_group[_geoms(physics, prop)] == HIDDEN_GROUP).all()
    for prop in task.scene.props:
        contype, group = compiled[prop.mjcf_model.model]
        np.testing.assert_array_equal(model.geom_contype[_geoms(physics, prop)], contype)
        np.testing.assert_array_equal(model.geom_group[_geoms(physics, prop)], group)
        assert prop.position(physics)[2] > -0.1  # in the disaster area, on the floor
    # the next episode puts all three victims in play: the ones parked before are as built again
    task.prepare(CONFIG, 3, 1)
    env.reset()
    for prop in task.scene.props_of("victim"):
        contype, group = compiled[prop.mjcf_model.model]
        np.testing.assert_array_equal(model.geom_contype[_geoms(physics, prop)], contype)
        np.testing.assert_array_equal(model.geom_group[_geoms(physics, prop)], group)
        assert model.body_gravcomp[_body(physics, prop)] == 0.0
    assert task.delivered(physics) == {"victims": 0, "hazards": 0}
    assert len(task.scene.parked) == 2


def test_a_scene_puts_in_play_no_more_than_its_slots():
    scene = build_scene({"victim_light": 2, "hazard_light": 1})
    assert [p.mjcf_model.model for p in scene.select({"victim_light": 1})] == ["victim_light_0"]
    assert [p.mjcf_model.model for p in scene.parked] == ["victim_light_1", "hazard_light_0"]
    with pytest.raises(SitrobotError, match="holds 1 hazard_light slot"):
        scene.select({"hazard_light": 2})


def test_a_task_keeps_the_condition_its_scene_was_built_for():
    task = CleanupRescue(CONFIG, 1, 1, slots=2)
    with pytest.raises(SitrobotError, match="holds light props"):
        task.prepare(TrialConfig(condition="dependent"), 1, 1)
    with pytest.raises(SitrobotError, match="cannot put 3 in play"):
        task.prepare(CONFIG, 3, 1)
