"""`sitrobot trial --video`, `experiment cleanup --videos K` and `run --video` answer a video that cannot be
written (a full disk, a read-only folder, a path that is a folder, a killed or missing ffmpeg) in one
stderr line naming the file and the cause, exit status 2, no file under the video's name, and the
result kept: printed, or every finished trial in results.jsonl, with the video's failure in it."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass

import numpy as np
import pytest
from render_scene import decoded_frames, make_physics
from video_faults import EncoderKiller, leftovers, read_only_folder

from sitrobot.cli import main
from sitrobot.experiments.runner import RESULTS_FILE, plan, read_results, run_trials
from sitrobot.render.trial_videos import RecordingTrial

TRIAL = ["trial", "--victims", "1", "--hazards", "1", "--seed", "1", "--time-limit", "1", "--json"]


def one_error_line(capfd) -> tuple[str, str]:
    """(stdout, the one line on stderr) of the command just run; fails unless stderr is one line."""
    out, err = capfd.readouterr()
    assert len(err.splitlines()) == 1, err  # nothing of ffmpeg's own log among it
    return out, err.strip()


@pytest.mark.parametrize("fault", ["full disk", "read-only folder", "killed encoder", "folder"])
def test_trial_prints_its_result_then_one_line_and_exits_2(fault, tmp_path, tmpfs, capfd):
    killer = None
    if fault == "full disk":
        folder = tmpfs.mount("full", size="16k")  # the 640x480 video of 1 s needs 24 kB
        cause = "No space left on device"
    elif fault == "read-only folder":
        folder = read_only_folder(tmp_path, tmpfs)
        cause = "(Read-only file system|Permission denied)"
    elif fault == "killed encoder":
        folder, killer = tmp_path, EncoderKiller(tmp_path)
        cause = r"the video encoder \(ffmpeg\) was killed by SIGKILL"
    else:
        folder = tmp_path
        (folder / "x.mp4").mkdir()
        cause = "Is a directory"
    path = folder / "x.mp4"
    if killer is not None:
        with killer:
            status = main([*TRIAL, "--video", str(path)])
        assert killer.killed == 1
    else:
        status = main([*TRIAL, "--video", str(path)])
    out, line = one_error_line(capfd)
    assert status == 2
    message = f"cannot write {path}: {cause}"
    assert re.fullmatch(
        f"sitrobot trial: error: {message}; the trial's result is printed, with video_error", line), line
    result = json.loads(out)  # the whole trial, run to its end
    assert re.fullmatch(message, result["video_error"]) and "video" not in result
    assert result["status"] in ("ok", "time_limit") and result["sim_time_s"] >= 0.9
    assert leftovers(folder, "x.mp4") == [] and (fault == "folder" or not path.exists())


def test_trial_with_a_missing_encoder_is_refused_before_it_runs(tmp_path, monkeypatch, capfd):
    missing = tmp_path / "no-ffmpeg"
    monkeypatch.setenv("IMAGEIO_FFMPEG_EXE", str(missing))
    assert main([*TRIAL, "--video", str(tmp_path / "x.mp4")]) == 2
    out, line = one_error_line(capfd)
    assert out == "" and line == (f"sitrobot trial: error: cannot write {tmp_path / 'x.mp4'}: the video "
                                  f"encoder (ffmpeg) is missing: {missing}: No such file or directory")
    assert leftovers(tmp_path) == []


def test_experiment_keeps_every_trial_when_videos_fail(tmp_path, capfd):
    out = tmp_path / "run"
    out.mkdir()
    (out / "independent-max_own-trial-0.mp4").mkdir()  # where one video should go
    with EncoderKiller(out, "/.dependent-situation-trial-0.") as killer:  # another's ffmpeg dies
        status = main(["experiment", "cleanup", "--trials", "1", "--videos", "1", "--time-limit", "0.2",
                       "--victims", "1", "--hazards", "1", "--out", str(out), "--no-progress",
                       "--width", "64", "--height", "48", "--json"])
    assert killer.killed == 1
    stdout, line = one_error_line(capfd)
    assert status == 2
    killed = (f"cannot write {out / 'dependent-situation-trial-0.mp4'}: the video encoder (ffmpeg) was "
              "killed by SIGKILL")
    folder = f"cannot write {out / 'independent-max_own-trial-0.mp4'}: Is a directory"
    assert line == (f"sitrobot experiment: error: {killed}; 1 more video(s) not written; every trial is kept "
                    f"in {out / RESULTS_FILE}, each lost video under video_error")
    summary = json.loads(stdout)
    assert summary["video_errors"] == [killed, folder]
    assert sum(row["completed"] for row in summary["conditions"].values()) == 4
    records = {r["condition_name"]: r for r in read_results(out / RESULTS_FILE)}
    assert len(records) == 4 and all(r["status"] == "ok" for r in records.values())
    assert records["dependent-situation"]["video_error"] == killed
    assert records["independent-max_own"]["video_error"] == folder
    for name in ("dependent-max_own", "independent-situation"):  # the others are written, whole
        video = records[name]["video"]
        assert len(decoded_frames(video["path"])[1]) == video["frames"] and "video_error" not in records[name]
    assert not any(p.name.startswith(".") for p in out.iterdir())  # no temporary file left


@dataclass(frozen=True)
class Cart:
    condition: str
    strategy: str


def cart_trial(config: Cart, seed: np.random.SeedSequence, recorder=None) -> dict:
    """A real little episode: the cart drives at a seeded speed for 2 s, captured every 10 ms."""
    speed = float(np.random.default_rng(seed).uniform(0.5, 1.5))
    physics = make_physics(speed)
    while True:
        if recorder is not None:
            recorder.capture(physics)
        if physics.data.time >= 2.0 - 1e-9:
            break
        for _ in range(5):
            physics.step()
    return {"speed": speed, "x": float(physics.data.qpos[0])}


def test_a_full_disk_costs_the_videos_and_no_trial(tmpfs, capfd):
    out = tmpfs.mount("run", size="4k")  # a page: the results fit, a 7 kB video does not
    trial_fn = RecordingTrial(cart_trial, str(out), 1, {"width": 320, "height": 240, "fps": 30})
    trials = plan({"a": Cart("a", "s"), "b": Cart("b", "s")}, 2, seed=5)
    records = run_trials(trial_fn, trials, out, progress=False)
    assert [(r["condition_name"], r["trial"]) for r in records] == [("a", 0), ("a", 1), ("b", 0), ("b", 1)]
    assert len(read_results(out / RESULTS_FILE)) == 4  # every trial, in the file
    for r in records:
        assert ("video_error" in r) == (r["trial"] == 0)  # trial 0 of each condition had a video to write
    assert records[0]["video_error"] == f"cannot write {out / 'a-s-trial-0.mp4'}: No space left on device"
    assert leftovers(out) == [RESULTS_FILE] and capfd.readouterr().err == ""


def test_run_video_keeps_the_jobs_results_and_ends_in_one_line(tmp_path, capfd):
    spec = tmp_path / "soccer.toml"
    spec.write_text(f'[[job]]\nkind = "plugin_soccer"\nout = "{tmp_path / "soccer"}"\n'
                    '[job.params]\nepisodes = 1\ntime_limit_s = 0.5\nseed = 3\nmirror = false\n')
    video = tmp_path / "soccer.mp4"
    video.mkdir()
    assert main(["run", str(spec), "--video", str(video), "--json"]) == 2
    stdout, line = one_error_line(capfd)
    error = f"cannot write {video}: Is a directory"
    assert line == (f"sitrobot run: error: {error}; every job ran and its results are kept (the video's job: "
                    f"{tmp_path / 'soccer'})")
    summary = json.loads(stdout)
    assert summary["video_error"] == error and summary["games"] == 1
    episode = json.loads((tmp_path / "soccer" / "episodes.jsonl").read_text())
    assert episode["video_error"] == error and "video" not in episode
