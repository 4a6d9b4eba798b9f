"""The cleanup-and-rescue task by name ("cleanup_rescue" in the task registry): `sitrobot task` and the
spec job kind "task" run it through the shared runner and leave the record `sitrobot trial` leaves."""

from __future__ import annotations

import json

import pytest

from sitrobot.cli import main
from sitrobot.errors import UsageError
from sitrobot.experiments.trials import plan
from sitrobot.specs import RunOptions
from sitrobot.tasks.cleanup_rescue.by_name import check
from sitrobot.tasks.cleanup_rescue.trial import run_trial
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig
from sitrobot.tasks.jobs import check_job, run_job
from sitrobot.tasks.registry import task_spec

RUNNER_KEYS = ("condition_name", "trial", "seed_sequence", "wall_time_s", "video")
PRIOR_TYPES = ("max_own", "min_own", "max_other", "min_other", "max_joint", "min_joint", "max_diff",
               "min_diff", "min_risk")


def test_the_task_is_registered_with_both_roles():
    spec = task_spec("cleanup_rescue")
    assert spec.roles == ("robot", "operator")
    assert spec.function("check") is check


@pytest.mark.parametrize("params", [
    {},
    {"condition": "dependent", "victims": [1, 3], "robots": {"operator": "long_arm"}},
    {"victims": 3, "behaviours": "push", "rounds": 2},
    {"strategy": "partner_model", "partner_prior": {t: 1 for t in PRIOR_TYPES}},
])
def test_checked_parameters_give_back_the_very_config(params):
    checked = check(params)
    assert TrialConfig(**checked) == TrialConfig(**params)  # the prior too: normalised once, as given
    assert check(checked) == checked and json.loads(json.dumps(checked)) == checked


@pytest.mark.parametrize(("params", "message"), [
    ({"conditon": "dependent"}, r"unknown parameter\(s\) \['conditon'\]; known: condition, strategy"),
    ({"victims": 9}, "victims must lie within 1..6"),
    ({"robots": "x"}, "robots: unknown robot 'x'"),
    ({"operator": "web"}, "operator 'web' is a person"),
    ({"operator": "prompt"}, "operator 'prompt' is a person"),
])
def test_bad_parameters_are_refused_in_one_line(params, message):
    with pytest.raises(UsageError, match=message):
        check(params)


def test_sitrobot_task_gives_the_record_of_sitrobot_trial(capsys, tmp_path):
    video = tmp_path / "trial.mp4"
    assert main(["task", "cleanup_rescue", "--seed", "3", "--param", "victims=2", "--param", "hazards=1",
                 "--json", "--video", str(video), "--width", "160", "--height", "120", "--fps", "5"]) == 0
    by_name = json.loads(capsys.readouterr().out)
    assert main(["trial", "--seed", "3", "--victims", "2", "--hazards", "1", "--json"]) == 0
    trial = json.loads(capsys.readouterr().out)
    assert video.is_file() and by_name["video"]["frames"] > 0 and by_name["status"] == "ok"
    for record in (by_name, trial):
        record.pop("wall_time_s")
        record.pop("video", None)
    assert by_name == trial
    assert main(["task", "cleanup_rescue", "--seed", "3", "--param", "operator=web"]) == 2
    assert "operator 'web' is a person" in capsys.readouterr().err


def test_the_task_job_streams_resumes_records_and_matches_run_trial(tmp_path):
    task_params = {"victims": 2, "hazards": 1}
    params = {"task": "cleanup_rescue", "trials": 2, "seed": 4, "videos": 1, "task_params": task_params,
              "video_settings": {"width": 160, "height": 120, "fps": 5}}
    assert check_job(params)["task_params"] == check(task_params)
    out = tmp_path / "cleanup"
    summary = run_job(params, out, RunOptions())
    lines = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    assert summary["trials"] == summary["ok"] == 2 and sorted(r["trial"] for r in lines) == [0, 1]
    assert summary["victims_rescued"] == sum(r["delivered"]["victims"] for r in lines)
    assert "victims rescued" in summary["text"]
    assert (out / "cleanup_rescue-episode-0.mp4").is_file()
    assert not (out / "cleanup_rescue-episode-1.mp4").exists()
    assert "video" in lines[0] or "video" in lines[1]
    config = TrialConfig(victims=(2, 2), hazards=(1, 1))
    by_index = {r["trial"]: r for r in lines}
    for trial in plan({"cleanup_rescue": check(task_params)}, 2, 4):
        record = by_index[trial.index]
        expected = run_trial(config, trial.seed)
        for result in (record, expected):
            for key in RUNNER_KEYS:
                result.pop(key, None)
        assert record == expected
    again = run_job(params, out, RunOptions())  # resumed: nothing left to run, the same records
    assert again["victims_rescued"] == summary["victims_rescued"]
    assert len((out / "results.jsonl").read_text().splitlines()) == 2


def test_a_spec_names_the_task_and_its_trial_config(tmp_path):
    from sitrobot.specs import load_spec

    spec = tmp_path / "cleanup_by_name.toml"
    spec.write_text('[[job]]\nkind = "task"\nout = "out"\n[job.params]\ntask = "cleanup_rescue"\n'
                    'task_params = { condition = "dependent", victims = [1, 3], '
                    'robots = { operator = "long_arm" } }\n')
    (job,) = load_spec(spec)
    assert check_job(job.params)["task_params"]["robots"] == ["wheeled_manipulator", "long_arm"]
    spec.write_text(spec.read_text().replace('condition = "dependent"', 'operator = "web"'))
    with pytest.raises(UsageError, match="is a person"):
        load_spec(spec)


def test_a_video_that_cannot_be_written_costs_the_video_not_the_trial(capfd, tmp_path):
    path = tmp_path / "x.mp4"
    path.mkdir()  # a folder where the file should go
    status = main(["task", "cleanup_rescue", "--seed", "1", "--param", "victims=1", "--param", "hazards=1",
                   "--param", "time_limit_s=1", "--json", "--video", str(path), "--width", "160",
                   "--height", "120"])
    out, err = capfd.readouterr()
    assert status == 2 and len(err.splitlines()) == 1
    assert err.startswith(f"sitrobot task: error: cannot write {path}: Is a directory; the trial's result is "
                          f"printed, with video_error")
    result = json.loads(out)
    assert result["status"] == "ok" and "video" not in result
    assert result["video_error"].startswith(f"cannot write {path}")
