"""SituationWrapper on real dm_control environments: suite cartpole and composer soccer (1 vs 1)."""

import numpy as np
import pytest
from dm_control import suite
from dm_control.locomotion import soccer

from sitrobot.errors import UsageError
from sitrobot.plugin import SituationController, SituationWrapper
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
        np.testing.assert_array_equal(obs["situation_location"],
                                      [np.nan if v is None else v for v in record.location_tuple()])
    # each decision followed the matrix of the state it was made on: left while right of centre
    for record, x in fired:
        assert record.action_index == decide(record.matrix).action_index == (0 if x > 0 else 1)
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
    # situation function and behaviours both read the suite's own observation (no situation_* entries)
    assert len(seen) == 3 and all(keys == {"position", "velocity"} for keys in seen)


def test_single_agent_errors():
    controller = SituationController(cart_situation, [lambda p: LEFT, lambda p: np.array([0.1, 0.2])],
                                     name="cart")
    env = SituationWrapper(cartpole(), controller)
    env.reset()
    with pytest.raises(UsageError, match="call step\\(\\) without an action"):
        env.step(np.array([0.0]))
    env = SituationWrapper(cartpole(), SituationController(
        lambda p: OutcomeMatrix([[0, 0], [9, 9]], [[0, 0], [0, 0]]),
        [lambda p: LEFT, lambda p: np.array([0.1, 0.2])], name="cart"))
    env.reset()
    with pytest.raises(UsageError, match=r"cart: behaviour '1' \(<lambda>\) returned an action of shape "
                                         r"\(2,\), but the environment's action spec has shape \(1,\)"):
        env.step()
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
