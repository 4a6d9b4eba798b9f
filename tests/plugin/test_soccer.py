"""The soccer example: its matrices land where the module says, its behaviours drive, its job runs."""

import json

import numpy as np
import pytest

from sitrobot.cli import main
from sitrobot.errors import UsageError
from sitrobot.plugin.soccer import BEHAVIOURS, SoccerSituation, attack, cover
from sitrobot.plugin.soccer_job import run_job
from sitrobot.situation import decide
from sitrobot.specs import RunOptions


def observation(ball, teammate, opponents, own_goal=(-20.0, 0.0), their_goal=(20.0, 0.0)):
    """A player's ego observation (the player at the origin facing +x), positions in [m]."""
    def pos(xy):
        return np.array([[xy[0], xy[1], 0.0]])

    obs = {"ball_ego_position": pos(ball), "teammate_0_ego_position": pos(teammate),
           "team_goal_mid": pos(own_goal), "opponent_goal_mid": pos(their_goal),
           "sensors_gyro": np.zeros((1, 3))}
    for k, xy in enumerate(opponents):
        obs[f"opponent_{k}_ego_position"] = pos(xy)
    return obs


@pytest.mark.parametrize("obs, partner, area, transformation", [
    # teammate nearest the ball, both about as close: coordination, high correspondence
    (observation(ball=(4, 0), teammate=(6, 1), opponents=[(14, 0), (16, 3)]), "teammate", "l_hh",
     "max_joint"),
    # an opponent right at the ball: contested, constant-sum
    (observation(ball=(5, 0), teammate=(-10, 5), opponents=[(5.5, 0.5), (15, 0)]), "opponent", "l_hl",
     "min_risk"),
    # the robot at the ball, everyone else far: its own choice decides
    (observation(ball=(0.5, 0), teammate=(-18, 5), opponents=[(16, 0), (15, -8)]), "opponent", "l_l",
     "max_own"),
])
def test_situations_fall_in_the_area_the_partner_makes(obs, partner, area, transformation):
    situation = SoccerSituation()
    matrix = situation(obs)
    decision = decide(matrix)
    assert situation.last_partner == partner
    assert (decision.area, decision.transformation) == (area, transformation)
    if partner == "opponent":
        np.testing.assert_allclose(matrix.robot + matrix.human, 20.0)  # constant-sum
        assert decision.location.beta == pytest.approx(-1.0)
    else:
        assert decision.location.beta > 0.9


def test_contested_ball_makes_min_risk_cover_where_max_own_would_attack():
    obs = observation(ball=(8, 0), teammate=(-10, 5), opponents=[(9, 0.5), (15, 0)], own_goal=(-4, 0))
    matrix = SoccerSituation()(obs)
    assert decide(matrix).action_label == "cover"
    assert decide(matrix, transformation="max_own").action_label == "attack"


def test_behaviours_steer_towards_their_targets_within_the_action_bounds():
    ahead_left = observation(ball=(5, 3), teammate=(-5, 0), opponents=[(20, 0)])
    roll, steer, kick = attack(ahead_left)
    assert roll < 0 and steer < 0 and kick == 0  # forward, turning counter-clockwise (left)
    behind = observation(ball=(-5, 0.1), teammate=(9, 9), opponents=[(20, 0)])
    assert attack(behind)[0] == pytest.approx(0.0, abs=1e-6)  # turns in place before driving
    # cover point -7 + 0.35 * (13 + 7) = 0: the player is on it, stops and keeps facing the ball
    at_cover_point = observation(ball=(13, 0), teammate=(9, 9), opponents=[(30, 0)], own_goal=(-7, 0))
    assert tuple(cover(at_cover_point)) == (0.0, 0.0, 0.0)
    ball_to_the_right = observation(ball=(13, -13), teammate=(9, 9), opponents=[(30, 0)], own_goal=(-7, 7))
    roll, steer, _ = cover(ball_to_the_right)
    assert roll == 0.0 and steer > 0  # turning clockwise towards the ball, on the spot
    for behaviour in BEHAVIOURS.values():
        for obs in (ahead_left, behind, at_cover_point):
            action = behaviour(obs)
            assert action.shape == (3,) and np.all(np.abs(action) <= 1.0)


def test_quick_run_reports_the_three_areas_and_the_partners(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    spec = tmp_path / "soccer.toml"
    spec.write_text('[[job]]\nkind = "plugin_soccer"\nout = "out"\n[job.params]\nseed = 2008\n')
    assert main(["run", str(spec), "--quick", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["dm_control_task"].startswith("dm_control.locomotion.soccer.load(team_size=2")
    assert result["decisions"] == sum(v["decisions"] for v in result["locations_seen"].values()) > 100
    assert set(result["locations_seen"]) == {"l_l", "l_hh", "l_hl"}
    assert set(result["transformations_used"]) == {"max_own", "max_joint", "min_risk"}
    # teammates' situations correspond (l_hh), opponents' never do (beta = -1)
    assert "l_hh" in result["areas_by_partner"]["teammate"]
    assert "l_hh" not in result["areas_by_partner"]["opponent"]
    assert result["locations_seen"]["l_hl"]["beta"] == [-1.0, -1.0]
    # home runs Figure 5 (the mapping picks per area), away the fixed max_own control
    by_strategy = result["by_strategy"]
    assert set(by_strategy["max_own"]["transformations"]) == {"max_own"}
    assert len(by_strategy["situation"]["transformations"]) >= 2
    assert sum(sum(s["behaviours"].values()) for s in by_strategy.values()) == result["decisions"]
    assert by_strategy["situation"]["territory"] == -by_strategy["max_own"]["territory"]
    # 8 s at 0.025 s per step (dm_control's time limit test on summed floats may add one step);
    # 4 players deciding every 0.25 s: at most 4 * 33 decisions
    assert result["control_steps"] in (320, 321) and result["decisions"] <= 4 * 33
    lines = (tmp_path / "out" / "episodes.jsonl").read_text().splitlines()
    assert len(lines) == 1 and json.loads(lines[0])["steps"] == result["control_steps"]
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["decisions"] == result["decisions"]


def test_mirror_plays_each_seed_from_both_sides(tmp_path):
    result = run_job({"episodes": 1, "time_limit_s": 0.5, "mirror": True}, tmp_path, RunOptions())
    games = [json.loads(line) for line in (tmp_path / "episodes.jsonl").read_text().splitlines()]
    assert [g["strategies"]["home"] for g in games] == ["situation", "max_own"]
    assert result["games"] == 2 and all(s["games"] == 2 for s in result["by_strategy"].values())


def test_same_seed_same_game(tmp_path):
    params = {"episodes": 1, "time_limit_s": 1.0, "seed": 5}
    a = run_job(dict(params), tmp_path, RunOptions())
    b = run_job(dict(params), tmp_path, RunOptions())
    for key in ("decisions", "locations_seen", "areas_by_partner", "behaviours"):
        assert a[key] == b[key]


@pytest.mark.parametrize("params, message", [
    ({"teams": 2}, "unknown parameter(s) ['teams']"),
    ({"episodes": 0}, "episodes must be an integer >= 1, got 0"),
    ({"home_strategy": "telepathy"}, "home_strategy 'telepathy' is neither 'situation' nor a transformation"),
    ({"period_s": -0.5}, "period_s must be a number of seconds >= 0, got -0.5"),
    ({"time_limit_s": 0}, "time_limit_s must be a number of seconds > 0, got 0"),
    ({"seed": -3}, "seed must be a non-negative integer, got -3"),
    ({"seed": "x"}, "seed must be a non-negative integer, got 'x'"),
    ({"camera": 3}, "camera must be a camera name, got 3"),
    ({"convention": "mine"}, "job 'plugin_soccer': unknown convention 'mine'; known: kelley, paper"),
])
@pytest.mark.parametrize("quick", [False, True])
def test_bad_job_parameters_are_named(tmp_path, params, message, quick):
    with pytest.raises(UsageError) as error:
        run_job(params, tmp_path, RunOptions(quick=quick))
    assert message in str(error.value)


@pytest.mark.parametrize("params, message", [
    ({"episodes": -1}, "episodes must be an integer >= 1, got -1"),
    ({"mirror": 3}, "mirror must be true or false, got 3"),
])
def test_quick_checks_the_values_it_replaces(tmp_path, params, message):
    with pytest.raises(UsageError, match=message):
        run_job(params, tmp_path, RunOptions(quick=True))


def test_video_renders_the_first_episode_through_the_video_recorder(tmp_path):
    video = tmp_path / "soccer.mp4"
    result = run_job({"episodes": 1, "time_limit_s": 0.5, "seed": 3}, tmp_path, RunOptions(video=str(video)))
    # 0.5 s at 30 frames per simulated second: frames at t = 0, 1/30, ..., 0.5
    assert result["video"]["frames"] == 16 and result["video"]["camera"] == "soccer_ball/ball_cam_far"
    data = video.read_bytes()
    assert len(data) > 1000 and data[4:8] == b"ftyp"  # an MP4 container
