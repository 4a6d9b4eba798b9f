"""observe_decisions: the decision as composer observables of dm_control's soccer task (1 vs 1)."""

import numpy as np
import pytest
from dm_control import suite
from dm_control.locomotion import soccer

from sitrobot.errors import UsageError
from sitrobot.plugin import LOCATION_KEYS, SituationController, observe_decisions
from sitrobot.situation import OutcomeMatrix


def build(period_s=0.1, fired=None):
    env = soccer.load(team_size=1, time_limit=1.0, random_state=11)
    ball = env.task.ball
    walker = env.task.players[0].walker

    def situation(physics):
        """Chase (row 0) when the ball is within 12 m of player 0, else stay (row 1)."""
        gap = physics.bind(ball.geom).xpos[:2] - physics.bind(walker.root_body).xpos[:2]
        near = float(np.linalg.norm(gap)) < 12.0
        return OutcomeMatrix([[9, 9], [0, 0]] if near else [[0, 0], [9, 9]], [[1, 2], [3, 4]])

    hooks = (fired.append,) if fired is not None else ()
    controller = SituationController(situation, [lambda p: np.array([-1.0, 0, 0]), lambda p: np.zeros(3)],
                                     period_s=period_s, on_decision=hooks)
    names = observe_decisions(env, controller, entity=walker)
    return env, controller, names


def test_the_decision_is_in_the_players_own_observation_at_the_chosen_rate():
    fired = []
    env, controller, names = build(period_s=0.1, fired=fired)
    assert names == ("situation_location", "situation_area", "situation_transformation", "situation_action")
    for _ in range(2):  # two episodes
        timestep = env.reset()
        first = timestep.observation[0]
        assert controller.current is not None and controller.current.time_s == 0.0
        assert int(np.ravel(first["situation_action"])[0]) == controller.current.action_index
        assert "situation_area" not in timestep.observation[1]  # only player 0's walker has them
        steps = 0
        while not timestep.last():
            action = controller.act(float(env.physics.time()), env.physics)
            timestep = env.step([action, np.zeros(3)])
            steps += 1
            obs = timestep.observation[0]
            assert int(np.ravel(obs["situation_action"])[0]) == controller.current.action_index
            location = controller.current.location.to_dict()
            expected = [np.nan if location[k] is None else location[k] for k in LOCATION_KEYS]
            np.testing.assert_allclose(np.ravel(obs["situation_location"]), expected)
        assert steps == 40  # 1 s at 0.025 s per control step
    # every 0.1 s of each 1 s episode (t = 0 .. 1.0), never twice at one instant, never at compile time
    times = [round(r.time_s, 6) for r in fired]
    assert times == [round(0.1 * k, 6) for k in range(11)] * 2


def test_observables_need_a_composer_environment_and_physics_reading():
    controller = SituationController(lambda p: None, [print, print])
    with pytest.raises(UsageError, match="needs a dm_control composer.Environment, got Environment; "
                                         "for suite environments use SituationWrapper"):
        observe_decisions(suite.load("cartpole", "balance"), controller)
    env = soccer.load(team_size=1, time_limit=1.0, random_state=0)
    with pytest.raises(UsageError, match="composer observables see only physics"):
        observe_decisions(env, SituationController(lambda o: None, [print, print], reads="observation"))


def test_a_reset_of_ones_own_after_the_environments_counts_the_first_decision_once():
    fired = []
    env, controller, _ = build(period_s=0.1, fired=fired)
    for _ in range(2):
        timestep = env.reset()  # the environment resets the controller and decides on the first state
        controller.reset()  # what a user's loop may well do too: it changes nothing now
        observed = int(np.ravel(timestep.observation[0]["situation_action"])[0])
        assert observed == controller.current.action_index
        for _ in range(4):  # 0.1 s: decisions at t = 0 and t = 0.1
            action = controller.act(float(env.physics.time()), env.physics)
            timestep = env.step([action, np.zeros(3)])
    assert [round(r.time_s, 6) for r in fired] == [0.0, 0.1] * 2
    assert controller.totals.decisions == 4 and [r.index for r in fired] == [0, 1] * 2
    controller.reset()  # once time has moved on, reset() forgets the episode as before
    assert controller.current is None
