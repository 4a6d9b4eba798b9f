"""Robots as data: the registry, a variant declared without a copied MJCF, its geometry read from the model
as built (IK, reach, parking), chosen per role in a trial, and refused where a joint carry cannot work."""

from __future__ import annotations

import numpy as np
import pytest

from sitrobot.adapters.robot_io import robot_only_model
from sitrobot.behaviours import BehaviourContext, PickCarry, make_behaviours
from sitrobot.behaviours.joint_carry import JointCarry
from sitrobot.bench.reach import farthest_reach_m
from sitrobot.errors import SitrobotError, UsageError
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig, parse_robots
from sitrobot.world.arena import ZONES
from sitrobot.world.robot import WHEELED_MANIPULATOR, WheeledManipulator
from sitrobot.world.robots import LONG_ARM, known_robots, register_robot, robot_spec, variant
from sitrobot.world.scene import build_scene


def test_robots_are_registered_by_name_and_unknown_names_are_listed():
    assert {"wheeled_manipulator", "long_arm"} <= set(known_robots())
    assert robot_spec("long_arm") is LONG_ARM and robot_spec("wheeled_manipulator") is WHEELED_MANIPULATOR
    with pytest.raises(SitrobotError, match="unknown robot 'tall'; known: .*long_arm"):
        robot_spec("tall")
    with pytest.raises(SitrobotError, match="already registered"):
        register_robot(variant("long_arm", upper_arm_m=0.40))
    with pytest.raises(SitrobotError, match="upper_arm_m must lie within"):
        variant("silly", upper_arm_m=2.0)
    with pytest.raises(SitrobotError, match="unknown robot spec field"):
        variant("typo", reach=0.6)


def test_a_variant_edits_the_base_model_as_loaded_and_its_ik_model_is_the_edited_one():
    base, long = WheeledManipulator(), WheeledManipulator(spec=LONG_ARM)
    assert LONG_ARM.model_path == WHEELED_MANIPULATOR.model_path  # one MJCF file, no copy
    assert list(long.mjcf_model.find("body", "forearm").pos) == [0.0, 0.0, 0.45]
    assert list(base.mjcf_model.find("body", "forearm").pos) == [0.0, 0.0, 0.30]
    # the IK's model is the entity's: at the same joints the long arm's grasp site lies elsewhere
    models = robot_only_model(base), robot_only_model(long)
    upright = []
    for model in models:
        import mujoco

        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)  # arm straight up at qpos0
        upright.append(float(data.site("grasp_site").xpos[2]))
    assert upright[1] - upright[0] == pytest.approx(0.15, abs=1e-9)
    assert robot_only_model(WheeledManipulator(name="other", spec=LONG_ARM)) is models[1]  # once per spec


def test_the_long_arm_reaches_farther_than_the_base_model():
    # a top grasp at the props' handle height (0.20 m), measured on each robot's own IK model
    base, long = farthest_reach_m(WHEELED_MANIPULATOR, 0.20, 0.02), farthest_reach_m(LONG_ARM, 0.20, 0.02)
    assert long >= base + 0.10
    assert base > WHEELED_MANIPULATOR.reach_m and long > LONG_ARM.reach_m > WHEELED_MANIPULATOR.reach_m


def test_a_long_arm_picks_a_light_hazard_parked_at_its_own_reach():
    scene = build_scene(["hazard_light"], robots=("robot",), models=("long_arm",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(11))
    context = BehaviourContext(scene, physics)
    assert context.robot("robot").spec is LONG_ARM
    behaviour = PickCarry(context, "robot", "cleanup")
    parked = None
    while not behaviour.done and physics.data.time < 120.0:
        behaviour.step(physics)
        if behaviour.state == "pre_grasp" and parked is None:  # parked: the handle its reach ahead
            x, y, _ = context.robot("robot").base_pose()
            handle = behaviour.prop.handle_matrix(behaviour.arm.handle)[:2, 3]
            parked = float(np.hypot(handle[0] - x, handle[1] - y))
        physics.step(25)
    assert behaviour.success, behaviour.summary()
    assert ZONES["disposal"].contains(physics.bind(scene.props[0].body).xpos)
    assert parked == pytest.approx(LONG_ARM.reach_m, abs=0.08)
    assert parked > WHEELED_MANIPULATOR.reach_m
    assert np.sum(physics.data.warning.number) == 0


def test_a_joint_carry_of_robots_that_park_differently_is_refused_in_one_line():
    wide = variant("wide_test", upper_arm_m=0.40, joint_reach_m=0.70)
    scene = build_scene(["hazard_heavy"], models=(WHEELED_MANIPULATOR, wide))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(5))
    context = BehaviourContext(scene, physics)
    with pytest.raises(SitrobotError, match=r"park alike .* robot \(wheeled_manipulator\) 0.60 m, "
                                            r"operator \(wide_test\) 0.70 m"):
        make_behaviours(context, {"robot": "cleanup", "operator": "cleanup"})
    # a long arm parks beside a heavy prop as the base model does: the pair forms
    scene = build_scene(["hazard_heavy"], models=("wheeled_manipulator", "long_arm"))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(5))
    pair = make_behaviours(BehaviourContext(scene, physics), {"robot": "cleanup", "operator": "cleanup"})
    assert [type(b) for b in pair] == [JointCarry] and pair[0].joint_reach_m == 0.60
    while not pair[0].done and physics.data.time < 150.0:
        pair[0].step(physics)
        physics.step(25)
    assert pair[0].success, pair[0].summary()
    assert ZONES["disposal"].contains(physics.bind(scene.props[0].body).xpos)


def test_every_shipped_robot_has_a_model_card():
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    for name in ("wheeled_manipulator", "long_arm"):  # (tests register variants of their own)
        card = robot_spec(name).card
        path, _, section = card.partition("#")
        text = (root / path).read_text()
        if section:  # a variant's section: "## Variant <name>"
            assert f"## Variant {name}" in text and section == f"variant-{name}", card


def test_the_trial_config_chooses_robots_per_role():
    assert TrialConfig().robots == ("wheeled_manipulator", "wheeled_manipulator")
    assert "robots" not in TrialConfig().to_dict()  # the paper's configs (and fingerprints) unchanged
    config = TrialConfig(robots={"operator": "long_arm"})
    assert config.robots == ("wheeled_manipulator", "long_arm")
    assert config.to_dict()["robots"] == ["wheeled_manipulator", "long_arm"]
    assert TrialConfig(robots="long_arm").robots == ("long_arm", "long_arm")
    assert parse_robots(["long_arm", "robot=wheeled_manipulator"]) == ("wheeled_manipulator", "long_arm")
    assert parse_robots(None) is None
    with pytest.raises(UsageError, match="unknown robot 'tall'"):
        TrialConfig(robots={"operator": "tall"})
    with pytest.raises(UsageError, match="unknown role"):
        parse_robots(["pilot=long_arm"])
    register_robot(variant("wide_config_test", joint_reach_m=0.70), replace=True)
    with pytest.raises(UsageError, match="joint reach differs"):
        TrialConfig(condition="dependent", robots={"operator": "wide_config_test"})
    TrialConfig(condition="independent", robots={"operator": "wide_config_test"})  # no joint carry there

