"""Full physical runs of the behaviours in small scenes: one pickup-carry-drop of each light kind, a
joint carry, a lone robot failing on a heavy prop, and the failure paths of the state machine."""

import numpy as np
import pytest

from sitrobot.behaviours import (
    BehaviourContext,
    BehaviourParams,
    JointCarry,
    PickCarry,
    make_behaviours,
)
from sitrobot.errors import SitrobotError
from sitrobot.world.arena import ZONES
from sitrobot.world.scene import build_scene


def scene_of(kinds, seed, robots=("robot", "operator")):
    scene = build_scene(kinds, robots=robots)
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(seed))
    return scene, physics


def run(physics, behaviours, limit_s=150.0):
    """Step the behaviours at a 50 ms control period until all are done (or the time limit)."""
    while not all(b.done for b in behaviours) and physics.data.time < limit_s:
        for b in behaviours:
            b.step(physics)
        for _ in range(25):
            physics.step()
    assert all(b.done for b in behaviours), [b.state for b in behaviours]


def prop_positions(physics, scene):
    return {p.mjcf_model.model: physics.bind(p.body).xpos.copy() for p in scene.props}


def at_staging(physics, context, robot, tolerance=0.3):
    x, y, _ = context.robots[robot].base_pose()
    sx, sy, _ = context.staging[robot]
    return np.hypot(x - sx, y - sy) < tolerance


@pytest.mark.parametrize(("kind", "action", "zone"), [("hazard_light", "cleanup", "disposal"),
                                                      ("victim_light", "rescue", "triage")])
def test_pickup_carry_drop_return_of_a_light_prop(kind, action, zone):
    scene, physics = scene_of([kind], seed=11, robots=("robot",))
    context = BehaviourContext(scene, physics)
    behaviour = PickCarry(context, "robot", action)
    run(physics, [behaviour])
    assert behaviour.success, behaviour.summary()
    assert behaviour.object_name == f"{kind}_0"
    assert ZONES[zone].contains(physics.bind(scene.props[0].body).xpos)
    assert behaviour.max_slip_m < 0.01
    states = [t["to"] for t in behaviour.summary()["transitions"]]
    assert states == ["go_to", "pre_grasp", "grasp", "lift", "transport", "place", "release", "retreat",
                      "return", "done"]
    assert at_staging(physics, context, "robot")
    assert np.sum(physics.data.warning.number) == 0


def test_joint_carry_of_a_heavy_prop():
    scene, physics = scene_of(["hazard_heavy"], seed=5)
    context = BehaviourContext(scene, physics)
    behaviours = make_behaviours(context, {"robot": "cleanup", "operator": "cleanup"})
    assert len(behaviours) == 1 and isinstance(behaviours[0], JointCarry)
    carry = behaviours[0]
    run(physics, behaviours)
    assert carry.success, carry.summary()
    assert ZONES["disposal"].contains(physics.bind(scene.props[0].body).xpos)
    assert carry.max_slip_m < 0.01
    # lowered and released in step: one release transition for the pair
    assert [t["to"] for t in carry.summary()["transitions"]].count("release") == 1
    assert at_staging(physics, context, "robot") and at_staging(physics, context, "operator")


def test_a_lone_robot_fails_on_a_heavy_prop_gives_up_and_returns():
    scene, physics = scene_of(["victim_heavy"], seed=2, robots=("robot",))
    start = physics.bind(scene.props[0].body).xpos.copy()
    context = BehaviourContext(scene, physics)
    behaviour = PickCarry(context, "robot", "rescue")
    run(physics, [behaviour])
    assert behaviour.success is False
    assert behaviour.failure_reason.startswith("lift: the object did not leave the floor (victim_heavy_0)")
    transitions = behaviour.summary()["transitions"]
    assert "transport" not in [t["to"] for t in transitions]  # it never got it off the floor
    assert behaviour.attempts == BehaviourParams().grasp_attempts  # bounded retries, then gave up
    assert [t["to"] for t in transitions][-3:] == ["retreat", "return", "done"]
    assert at_staging(physics, context, "robot")
    # tipped at most: still in the disaster area, near where it was
    end = physics.bind(scene.props[0].body).xpos
    assert np.hypot(*(end - start)[:2]) < 0.3 and ZONES["disaster"].contains(end)


def test_a_state_timeout_is_a_failure_with_its_reason_then_the_robot_returns():
    scene, physics = scene_of(["hazard_light"], seed=4, robots=("robot",))
    # no re-parks: the first go_to timeout is final (test_repark.py covers the re-parks)
    context = BehaviourContext(scene, physics, BehaviourParams(go_to_s=2.0, repark_attempts=0))
    behaviour = PickCarry(context, "robot", "cleanup")
    run(physics, [behaviour])
    assert behaviour.success is False
    assert behaviour.failure_reason == "go_to: could not reach the object (hazard_light_0)"
    log = behaviour.summary()["transitions"]
    assert [t["to"] for t in log] == ["go_to", "return", "done"]
    assert log[1]["t"] == pytest.approx(2.05, abs=0.06)  # the first control step after the 2 s timeout
    assert "hazard_light_0" not in context.claims  # let go of its claim


def test_nothing_to_pick_up_fails_in_locate():
    scene, physics = scene_of(["victim_light"], seed=1, robots=("robot",))
    context = BehaviourContext(scene, physics)
    behaviour = PickCarry(context, "robot", "cleanup")
    run(physics, [behaviour], limit_s=10.0)
    assert behaviour.failure_reason == "locate: no hazard left to pick up"
    assert behaviour.object_name is None and behaviour.success is False


def test_same_light_action_gives_two_behaviours_on_different_props():
    scene, physics = scene_of(["hazard_light", "hazard_light"], seed=3)
    context = BehaviourContext(scene, physics)
    behaviours = make_behaviours(context, {"robot": "cleanup", "operator": "cleanup"})
    assert [type(b) for b in behaviours] == [PickCarry, PickCarry]
    for b in behaviours:
        b.step(physics)
    assert {b.object_name for b in behaviours} == {"hazard_light_0", "hazard_light_1"}


def test_bad_names_are_refused():
    scene, physics = scene_of(["hazard_light"], seed=0, robots=("robot",))
    context = BehaviourContext(scene, physics)
    with pytest.raises(SitrobotError, match="unknown behaviour 'tidy'; known: cleanup, rescue"):
        PickCarry(context, "robot", "tidy")
    with pytest.raises(SitrobotError, match="no robot named 'r2'"):
        make_behaviours(context, {"r2": "cleanup"})
