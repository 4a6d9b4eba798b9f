"""SituationWrapper on real dm_control environments: suite cartpole and composer soccer (1 vs 1)."""

import numpy as np
import pytest
from dm_control import suite
from dm_control.locomotion import soccer

from sitrobot.errors import UsageError
from sitrobot.plugin import LOCATION_KEYS, SituationController, SituationWrapper
from sitrobot.situation import AREA_NAMES, OutcomeMatrix, decide, known_transformations

LEFT, RIGHT = np.array([-0.4]), np.array([0.4])


def cart_situation(physics):
    """Row 0 (left) is best while the cart is right of centre, row 1 (right) otherwise: l_l."""
    x = float(physics.named.data.qpos["slider"][0])
    best = 0 if x > 0 else 1
    robot = np.zeros((2, 2))
    robot[best] = [5.0, 4.0]
    return OutcomeMatrix(robot, np.ones((2, 2)))


def cartpole():
    return suite.load("cartpole", "balance", task_kwargs={"random": 3})


def test_decisions_act_on_the_physics_and_appear_in_the_observation():
    fired = []
    env = None

    def hook(record):
        fired.append((record, float(env.physics.named.data.qpos["slider"][0])))

    controller = SituationController(cart_situation, [lambda p: LEFT, lambda p: RIGHT], period_s=0.05,
                                     on_decision=hook)
    env = SituationWrapper(cartpole(), controller)
    timestep = env.reset()
    xs = []
    for _ in range(60):
        timestep = env.step()
        xs.append(float(env.physics.named.data.qpos["slider"][0]))
        obs = timestep.observation
        record = controller.current
        assert int(obs["situation_action"]) == record.action_index
        assert AREA_NAMES[int(obs["situation_area"])] == record.area
        assert known_transformations()[int(obs["situation_transformation"])] == record.transformation
        location = record.location.to_dict()
        np.testing.assert_array_equal(obs["situation_location"],
                                      [np.nan if location[k] is None else location[k] for k in LOCATION_KEYS])
    # each decision followed the matrix of the state it was made on: left while right of centre
    for record, x in fired:
        assert record.action_index == decide(record.matrix, tie="partner").action_index == (0 if x > 0 else 1)
    # the hook fired every 0.05 s = 5 control steps of 0.01 s: at steps 0, 5, ..., 60
    assert [round(r.time_s, 6) for r, _ in fired] == [round(0.05 * k, 6) for k in range(13)]
    # the chosen behaviours keep the cart near the centre (a bang-bang controller on its position)
    assert max(abs(x) for x in xs) < 0.3 and {r.behaviour for r, _ in fired} == {"0", "1"}
    spec = env.observation_spec()
    assert {"position", "velocity", "situation_location", "situation_area"} <= set(spec)
    spec["situation_location"].validate(timestep.observation["situation_location"])


def test_a_new_episode_resets_the_controllers_and_observation_mode_reads_the_timestep():
    seen = []

    def situation(observation):
        seen.append(set(observation))
        return OutcomeMatrix([[1, 0], [0, 0]], [[0, 0], [0, 0]])

    def behaviour(observation):
        seen.append(set(observation))
        return LEFT

    controller = SituationController(situation, [behaviour, behaviour], reads="observation", period_s=1.0)
    env = SituationWrapper(cartpole(), controller)
    env.reset()
    env.step()
    env.reset()
    assert controller.current.index == 0 and controller.current.time_s == 0.0
    # situation function and behaviours both read the suite's own observation (no situation_* entries):
    # per reset both behaviours once (the check against the action spec) and the situation; the step's
    # behaviour once (the decision of t = 0 still holds)
    assert len(seen) == 7 and all(keys == {"position", "velocity"} for keys in seen)


def test_single_agent_errors():
    controller = SituationController(cart_situation, [lambda p: LEFT, lambda p: RIGHT], name="cart")
    env = SituationWrapper(cartpole(), controller)
    env.reset()
    with pytest.raises(UsageError, match="call step\\(\\) without an action"):
        env.step(np.array([0.0]))
    env = SituationWrapper(cartpole(), SituationController(
        lambda p: OutcomeMatrix([[0, 0], [9, 9]], [[0, 0], [0, 0]]),
        [lambda p: LEFT, lambda p: np.array([0.1, 0.2])], name="cart"))
    with pytest.raises(UsageError, match=r"cart: behaviour '1' \(<lambda>\) returned an action of shape "
                                         r"\(2,\), but the environment's action spec has shape \(1,\)"):
        env.reset()
    with pytest.raises(UsageError, match="this environment has a single agent"):
        SituationWrapper(cartpole(), {0: controller})


@pytest.fixture(scope="module")
def soccer_1v1():
    return soccer.load(team_size=1, time_limit=2.0, random_state=5)


def ball_chaser(observation):
    ball = np.ravel(observation["ball_ego_position"])[:2]
    return np.array([-1.0, float(np.clip(-2 * np.arctan2(ball[1], ball[0]), -1, 1)), 0.0])


def test_multi_agent_controller_fills_its_slot_and_leaves_the_others_to_the_caller(soccer_1v1):
    def situation(observation):
        ego = np.ravel(observation["ball_ego_position"])[:2]
        near = float(np.linalg.norm(ego)) < 10
        return OutcomeMatrix([[9, 9], [0, 0]] if near else [[0, 0], [9, 9]], [[1, 2], [3, 4]],
                             robot_actions=("chase", "stay"))

    controller = SituationController(situation, {"chase": ball_chaser, "stay": lambda o: np.zeros(3)},
                                     reads="observation", period_s=0.1)
    env = SituationWrapper(soccer_1v1, {0: controller})
    timestep = env.reset()
    assert "situation_area" in timestep.observation[0] and "situation_area" not in timestep.observation[1]
    for _ in range(8):
        timestep = env.step([None, np.zeros(3)])
    assert env.physics.bind(env.task.players[0].walker.root_body).xpos is not None
    assert controller.totals.decisions == 3  # t = 0, 0.1, 0.2 at 0.025 s per control step
    assert len(env.observation_spec()) == 2 and "situation_action" in env.observation_spec()[0]
    with pytest.raises(UsageError, match=r"agents \[1\] have no controller: pass step\(actions\)"):
        env.step()
    with pytest.raises(UsageError, match="step\\(\\) needs a list of 2 actions"):
        env.step([None])
    with pytest.raises(UsageError, match="agent index 5 is not one of the environment's agents 0..1"):
        SituationWrapper(soccer_1v1, {5: controller})
    with pytest.raises(UsageError, match="give controllers as a dict agent index -> SituationController"):
        SituationWrapper(soccer_1v1, controller)


# -- a two-agent composer task with composer's default flat observation ---------------------------------
def cart_controller(k, seen=None, name=None):
    """Cart k approaches the other cart while they are apart (row 0), else waits (row 1)."""
    own, other = f"cart_{k}/position", f"cart_{1 - k}/position"

    def situation(observation):
        if seen is not None:
            seen.append(set(observation))
        gap = abs(float(np.ravel(observation[other])[0]) - float(np.ravel(observation[own])[0]))
        apart = gap > 0.3
        return OutcomeMatrix([[2, 2], [0, 0]] if apart else [[0, 0], [2, 2]], [[1, 0], [0, 1]],
                             robot_actions=("approach", "wait"))

    def approach(observation):
        towards = np.sign(float(np.ravel(observation[other])[0]) - float(np.ravel(observation[own])[0]))
        return np.array([0.8 * towards])

    return SituationController(situation, {"approach": approach, "wait": lambda o: np.zeros(1)},
                               reads="observation", period_s=0.1, name=name or f"cart {k}")


def test_two_agents_sharing_one_flat_observation_dict():
    from two_agent_task import load

    seen = []
    env = SituationWrapper(load(), {0: cart_controller(0, seen), 1: cart_controller(1, seen)})
    assert env.layout == "flat"
    assert env.observation_keys(1) == ("situation_1_location", "situation_1_area",
                                       "situation_1_transformation", "situation_1_action")
    timestep = env.reset()
    obs = timestep.observation
    own = {"cart_0/position", "cart_0/velocity", "cart_1/position", "cart_1/velocity"}
    assert set(obs) == own | set(env.observation_keys(0)) | set(env.observation_keys(1))
    for _ in range(40):
        timestep = env.step()
        obs = timestep.observation
        for k, controller in env.controllers.items():
            assert int(obs[f"situation_{k}_action"]) == controller.current.action_index
            assert obs[f"situation_{k}_location"].shape == (5,)
    # both carts pushed towards each other until they met, then waited
    x = [float(np.ravel(obs[f"cart_{k}/position"])[0]) for k in range(2)]
    assert abs(x[0] - x[1]) < 0.45 and x[0] > -0.45 and x[1] < 0.45
    assert {r for c in env.controllers.values() for r in c.totals.behaviours} == {"approach", "wait"}
    # each controller read the task's own flat dict, never the added decision entries
    assert seen and all(keys == own for keys in seen)
    spec = env.observation_spec()
    assert set(spec) == set(obs)
    for key in env.observation_keys(0) + env.observation_keys(1):
        spec[key].validate(obs[key])


def test_flat_layout_with_one_controller_and_the_caller_acting_for_the_other_agent():
    from two_agent_task import load

    env = SituationWrapper(load(), {1: cart_controller(1)})
    timestep = env.reset()
    assert "situation_1_area" in timestep.observation and "situation_0_area" not in timestep.observation
    for _ in range(5):
        timestep = env.step([np.zeros(1), None])
    with pytest.raises(UsageError, match=r"agents \[0\] have no controller"):
        env.step()
    with pytest.raises(UsageError, match="agent 0 has no controller; agents with one: 1"):
        env.observation_keys(0)


def test_a_decision_entry_may_not_hide_an_observation_of_the_task():
    inner = SituationWrapper(cartpole(), SituationController(cart_situation, [lambda p: LEFT] * 2))
    controller = SituationController(cart_situation, [lambda p: RIGHT] * 2)
    with pytest.raises(UsageError, match="already has situation_action, situation_area, situation_location, "
                                         "situation_transformation: choose another prefix="):
        SituationWrapper(inner, controller)
    outer = SituationWrapper(inner, controller, prefix="outer")
    assert {"situation_area", "outer_area"} <= set(outer.reset().observation)


def test_a_broken_behaviour_is_reported_at_reset_though_it_is_never_chosen():
    from two_agent_task import load

    # cart_situation chooses by the cart's side; the behaviour out of bounds is caught either way
    bounded = SituationController(cart_situation, [lambda p: LEFT, lambda p: np.array([7.0])], name="cart")
    with pytest.raises(UsageError, match="element 0 is 7, allowed \\[-1, 1\\]"):
        SituationWrapper(cartpole(), bounded).reset()
    always_first = SituationController(lambda o: OutcomeMatrix([[9, 9], [0, 0]], [[0, 0], [0, 0]]),
                                       [lambda o: np.zeros(1), lambda o: np.zeros(3)], reads="observation",
                                       name="cart 0")
    env = SituationWrapper(load(), {0: always_first})
    with pytest.raises(UsageError, match=r"cart 0: behaviour '1' \(<lambda>\) returned an action of shape "
                                         r"\(3,\), but the environment's action spec has shape \(1,\)"):
        env.reset()


def test_per_agent_layout_is_told_apart_from_the_flat_one(soccer_1v1):
    controller = SituationController(lambda o: OutcomeMatrix([[1, 0], [0, 1]], [[1, 0], [0, 1]]),
                                     [ball_chaser, lambda o: np.zeros(3)], reads="observation")
    env = SituationWrapper(soccer_1v1, {1: controller})
    assert env.layout == "per_agent" and env.observation_keys(1)[0] == "situation_location"
    assert SituationWrapper(cartpole(), SituationController(cart_situation, [lambda p: LEFT] * 2)).layout \
        == "single"
