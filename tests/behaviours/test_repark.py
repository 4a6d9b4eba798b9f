"""Re-parking instead of giving up: a robot that cannot park, or whose arm cannot reach the pre-grasp pose,
parks again (another approach, then the next-nearest prop of the kind, bounded), and a pair that cannot
park at its prop tries the other side and then the next-nearest heavy prop of the kind, both robots
together, passing over a prop it could not carry out once parked. The failures are provoked by short
limits or a scene placed by hand, not scripted."""

import numpy as np
from behaviours.test_behaviours import run, scene_of

from sitrobot.behaviours import BehaviourContext, BehaviourParams, JointCarry, PickCarry
from sitrobot.world.scene import build_scene


def reasons(behaviour) -> list[str]:
    return [t["reason"] for t in behaviour.summary()["transitions"]]


def test_an_arm_that_cannot_reach_re_parks_a_bounded_number_of_times():
    scene, physics = scene_of(["hazard_light"], seed=4, robots=("robot",))
    # the arm never gets to the pre-grasp pose within 0.1 s: every park is one it cannot reach from
    params = BehaviourParams(pre_grasp_s=0.1, grasp_attempts=1)
    context = BehaviourContext(scene, physics, params)
    behaviour = PickCarry(context, "robot", "cleanup")
    run(physics, [behaviour], limit_s=120.0)
    reparks = [r for r in reasons(behaviour) if r.startswith("re-park after pre_grasp")]
    # every approach to the only prop (both handles, each at the usual reach and closer), then it gives up
    assert len(reparks) == 3 == behaviour.reparks < params.repark_attempts
    assert "handle_" in reparks[0]
    parked = [r for r in reasons(behaviour) if r.startswith("parked at")]
    assert len(set(parked)) == len(parked) == 4
    assert behaviour.failure_reason == "pre_grasp: arm did not reach the pre-grasp pose (hazard_light_0)"


def test_a_robot_that_cannot_park_tries_its_other_approaches_then_the_next_nearest_prop():
    scene, physics = scene_of(["hazard_light", "hazard_light"], seed=4, robots=("robot",))
    # no plan counts as a way to the approach: every park pose looks blocked at once
    params = BehaviourParams(park_failed_plans=0, go_to_s=1.0)
    context = BehaviourContext(scene, physics, params)
    behaviour = PickCarry(context, "robot", "cleanup")
    run(physics, [behaviour], limit_s=30.0)
    log = reasons(behaviour)
    nearest = log[0].split("nearest hazard: ")[1].split(",")[0]
    other = ({"hazard_light_0", "hazard_light_1"} - {nearest}).pop()
    reparks = [r for r in log if r.startswith("re-park after go_to")]
    assert len(reparks) == params.repark_attempts == behaviour.reparks
    assert all(nearest in r for r in reparks[:3])  # its three other approaches first ...
    assert f"the next-nearest {other}" in reparks[3]  # ... then the other hazard
    assert behaviour.failure_reason.startswith("go_to: could not reach the object")


def test_a_pair_that_cannot_park_tries_the_other_side_then_the_next_nearest_prop():
    scene, physics = scene_of(["victim_heavy", "victim_heavy"], seed=3)
    # no plan counts as a way to the approach: every park pose looks blocked at once
    params = BehaviourParams(park_failed_plans=0, go_to_s=1.0)
    context = BehaviourContext(scene, physics, params)
    carry = JointCarry(context, ("robot", "operator"), "rescue")
    run(physics, [carry], limit_s=60.0)
    log = reasons(carry)
    first = carry.summary()["transitions"][0]["reason"]
    nearest = first.split("joint carry of ")[1].split(":")[0]
    other = ({"victim_heavy_0", "victim_heavy_1"} - {nearest}).pop()
    reparks = [r for r in log if r.startswith("re-park after go_to")]
    assert len(reparks) == 3 == carry.reparks < params.pair_repark_attempts  # every side of both props
    assert f"the other side of {nearest}" in reparks[0]
    assert f"the next-nearest {other}" in reparks[1] and f"the other side of {other}" in reparks[2]
    # one claim for the pair, moved with it; given up once every side was tried
    assert carry.failure_reason == f"go_to: could not reach the object ({other})"
    assert nearest not in context.claims and other not in context.claims


def test_a_pair_passes_over_a_prop_it_could_not_carry_out_before_driving_there():
    # the nearer heavy victim stands in a ring of heavy hazards with gaps far narrower than the pair
    # (2 m wide with the prop): parked at either side it could not leave, so the pair goes to the other
    kinds = ["victim_heavy", "victim_heavy"] + ["hazard_heavy"] * 12
    scene = build_scene(kinds)
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(0), clearance=0.0)  # placed by hand below
    boxed, open_ = scene.props[0], scene.props[1]
    boxed.set_pose(physics, position=(-1.2, 0.8, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0))
    open_.set_pose(physics, position=(1.2, 3.0, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0))
    for k, hazard in enumerate(scene.props[2:]):
        angle = 2 * np.pi * k / 12
        hazard.set_pose(physics, position=(-1.2 + 1.6 * np.cos(angle), 0.8 + 1.6 * np.sin(angle), 0.0),
                        quaternion=(np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)))
    physics.forward()
    context = BehaviourContext(scene, physics, BehaviourParams())
    names = {p.name for p in context.props}
    boxed_name, open_name = (n for n in sorted(names) if n.startswith("victim_heavy"))
    carry = JointCarry(context, ("robot", "operator"), "rescue")
    carry.step(physics)  # the first step locates the prop and chooses where to park
    first = reasons(carry)[0]
    assert carry.prop is not None and carry.prop.name == open_name, first
    assert f"passed over: {boxed_name} side" in first and "no way out with it from there" in first
    assert context.claims == {open_name: "robot+operator"}
