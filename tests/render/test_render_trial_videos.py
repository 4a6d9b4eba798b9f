"""RecordingTrial writes the first K trials of each condition, named by condition, strategy and k."""

from __future__ import annotations

import json
import math
import pickle
from dataclasses import dataclass

import numpy as np
import pytest
from render_scene import decoded_frames, make_physics

from sitrobot.errors import UsageError
from sitrobot.render.trial_videos import RecordingTrial, trial_index


@dataclass(frozen=True)
class CartConfig:
    condition: str
    strategy: str


def cart_trial(config: CartConfig, seed: np.random.SeedSequence, recorder=None) -> dict:
    """A real little episode: the cart drives at a seeded speed for 0.5 s, captured per 10 ms step."""
    speed = float(np.random.default_rng(seed).uniform(0.5, 1.5))
    physics = make_physics(speed)
    while True:
        if recorder is not None:
            recorder.capture(physics, {"condition": config.condition})
        if physics.data.time >= 0.5 - 1e-9:
            break
        for _ in range(5):
            physics.step()
    return {"speed": speed, "x": float(physics.data.qpos[0])}


def test_the_first_k_trials_of_each_condition_are_recorded(tmp_path):
    settings = {"width": 96, "height": 64, "fps": 20}
    trial = pickle.loads(pickle.dumps(RecordingTrial(cart_trial, str(tmp_path), 2, settings)))
    seeds = np.random.SeedSequence(7).spawn(3)
    results = {}
    for config in (CartConfig("dependent", "situation"), CartConfig("independent", "max_own")):
        for seed in seeds:
            results[(config.condition, trial_index(seed))] = trial(config, seed)
    names = sorted(p.name for p in tmp_path.glob("*.mp4"))
    conditions = ("dependent-situation", "independent-max_own")
    assert names == [f"{c}-trial-{k}.mp4" for c in conditions for k in (0, 1)]
    for (condition, k), result in results.items():
        assert ("video" in result) == (k < 2)
        # recording does not change the trial: same seed, same result as without a recorder
        assert result["x"] == cart_trial(CartConfig(condition, "x"), seeds[k])["x"]
    video = results[("dependent", 1)]["video"]
    assert video["frames"] == 11 == len(decoded_frames(video["path"])[1])  # 0.5 s at 20 fps, both ends


def test_bad_video_settings_fail_before_any_trial_runs(tmp_path):
    with pytest.raises(UsageError, match="video width must be even"):
        RecordingTrial(cart_trial, str(tmp_path), 1, {"width": 99})
    with pytest.raises(UsageError, match="--videos must be 0 or more, got -1"):
        RecordingTrial(cart_trial, str(tmp_path), -1)


def test_sitrobot_trial_writes_the_episode_as_video(tmp_path, capsys):
    from sitrobot.cli import main

    path = tmp_path / "trial.mp4"
    assert main(["trial", "--condition", "dependent", "--strategy", "situation", "--time-limit", "1",
                 "--video", str(path), "--width", "96", "--height", "72", "--fps", "10", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    frames = math.floor(result["sim_time_s"] * 10 + 1e-9) + 1
    assert result["video"]["frames"] == frames == len(decoded_frames(path)[1])


def test_experiment_cleanup_videos_names_the_trials_videos(tmp_path, capsys):
    # (which trials get one is RecordingTrial's job, tested above with a cheaper episode)
    from sitrobot.cli import main

    out = tmp_path / "run"
    assert main(["experiment", "cleanup", "--trials", "1", "--videos", "1", "--time-limit", "0.2",
                 "--out", str(out), "--no-progress", "--width", "64", "--height", "48", "--json"]) == 0
    capsys.readouterr()
    names = sorted(p.name for p in out.glob("*.mp4"))
    assert names == sorted(f"{c}-{s}-trial-0.mp4" for c in ("independent", "dependent")
                           for s in ("situation", "max_own"))
