"""Tasks as plug-ins: the task registry, the one-robot rescue task run by name, and its job kind through
the shared runner (results streamed to results.jsonl, resumed, the first trial on video)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from sitrobot.errors import SitrobotError, UsageError
from sitrobot.specs import RunOptions, load_spec
from sitrobot.tasks import registry
from sitrobot.tasks.jobs import check_job, run_job


def test_tasks_are_registered_by_name_and_unknown_ones_listed():
    assert "rescue_one" in registry.known_tasks()
    with pytest.raises(SitrobotError, match="unknown task 'sort'; known: .*rescue_one"):
        registry.task_spec("sort")
    spec = registry.task_spec("rescue_one")
    with pytest.raises(SitrobotError, match="already registered"):
        registry.register_task(registry.TaskSpec("rescue_one", ("robot",), "another", spec.trial, spec.check))
    # a package's tasks through the entry point group: tests/test_entry_points.py, for real


def test_one_robot_rescues_a_victim_by_the_tasks_name():
    spec = registry.task_spec("rescue_one")
    result = spec.function("trial")({"victims": 2}, np.random.SeedSequence(3))
    assert result["status"] == "ok" and result["delivered"] == 1 and result["arrived"]
    assert result["behaviour"]["robots"] == ["robot"] and result["behaviour"]["success"]
    assert result["params"] == {"victims": 2, "behaviour": "pick_carry", "robot": "wheeled_manipulator",
                                "time_limit_s": 120.0}
    with pytest.raises(UsageError, match="unknown parameter"):
        spec.function("check")({"hazards": 1})
    with pytest.raises(UsageError, match="unknown behaviour 'fly'"):
        spec.function("check")({"behaviour": "fly"})


def test_the_task_job_runs_streams_resumes_and_records_the_first_trial(tmp_path):
    import imageio.v3 as iio

    params = {"task": "rescue_one", "trials": 2, "seed": 5, "videos": 1, "task_params": {"victims": 1},
              "video_settings": {"width": 160, "height": 120, "fps": 5}}
    assert check_job(params)["task_params"]["behaviour"] == "pick_carry"
    with pytest.raises(UsageError, match="unknown task"):
        check_job({**params, "task": "sort"})
    with pytest.raises(UsageError, match="job 'task': scheduler must be an address string, got 5"):
        check_job({**params, "scheduler": 5})
    out = tmp_path / "rescue"
    summary = run_job(params, out, RunOptions())
    assert summary["trials"] == 2 and summary["ok"] == 2 and summary["delivered"] == 2
    lines = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    assert sorted(r["trial"] for r in lines) == [0, 1] and all(r["task"] == "rescue_one" for r in lines)
    video = out / "rescue_one-episode-0.mp4"
    assert video.is_file() and not (out / "rescue_one-episode-1.mp4").exists()
    frame = iio.imread(video, index=0)
    assert frame.shape == (120, 160, 3)
    again = run_job(params, out, RunOptions())  # resumed: nothing left to run, the same records
    assert again["delivered"] == 2 and len((out / "results.jsonl").read_text().splitlines()) == 2


def test_the_shipped_spec_names_the_task(tmp_path):
    from pathlib import Path

    (job,) = load_spec(Path(__file__).resolve().parents[2] / "tasks" / "rescue_one.toml")
    assert job.kind == "task" and job.params["task"] == "rescue_one"


def test_a_lost_video_keeps_its_trial_in_the_job(tmp_path):
    out = tmp_path / "rescue"
    (out / "rescue_one-episode-0.mp4").mkdir(parents=True)  # a folder where the video should go
    summary = run_job({"task": "rescue_one", "trials": 1, "videos": 1, "task_params": {"time_limit_s": 5},
                       "video_settings": {"width": 160, "height": 120, "fps": 5}}, out, RunOptions())
    (record,) = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    assert record["status"] == "ok" and "video" not in record and "Is a directory" in record["video_error"]
    assert summary["ok"] == 1 and summary["video_errors"] == [record["video_error"]]
    assert "1 video(s) could not be written" in summary["text"]
