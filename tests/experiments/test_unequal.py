"""The unequal-robots experiment: its cells and config checks, the built matrices' delta signs, the spec
job, and a tiny resumable physical run (the platform layout, robot and long-armed operator)."""

from __future__ import annotations

import json
from pathlib import Path

import imageio.v3 as iio
import pytest

from sitrobot.errors import UsageError
from sitrobot.experiments.unequal import run_experiment, run_job, unequal_cells
from sitrobot.experiments.unequal_design import count_cells, experience, takes_platform
from sitrobot.experiments.unequal_stats import format_summary
from sitrobot.situation import DeltaMapping
from sitrobot.specs import RunOptions, load_spec
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

ROOT = Path(__file__).parents[2]


def test_the_platform_layout_and_f_delta_are_checked_configs():
    config = TrialConfig(condition="dependent", layout="platform", strategy="f_delta",
                         mapping=DeltaMapping().to_dict())
    assert config.to_dict()["layout"] == "platform" and "layout" not in TrialConfig().to_dict()
    with pytest.raises(UsageError, match="variant of the dependent condition"):
        TrialConfig(layout="platform")
    with pytest.raises(UsageError, match="unknown layout 'shelf'"):
        TrialConfig(layout="shelf")
    with pytest.raises(UsageError, match="needs its mapping"):
        TrialConfig(strategy="f_delta")
    with pytest.raises(UsageError, match="used only by strategy 'f_delta'"):
        TrialConfig(mapping=DeltaMapping().to_dict())
    cells = unequal_cells(f_delta=DeltaMapping(delta_edges=(0.0,), f={"l_hh:d0": "max_own"}))
    assert len(cells) == 8 and cells["max_joint-f_delta"].mapping["f"] == {"l_hh:d0": "max_own"}
    assert cells["max_own-situation"].robots == ("wheeled_manipulator", "long_arm")


def test_who_reaches_the_platform_is_measured_and_experience_names_its_doers():
    assert takes_platform(("wheeled_manipulator", "long_arm")) == {"robot": False, "human": True}
    assert len(count_cells()) > 300
    record = {"joint_carry": False, "sent_for": {
        "robot": {"object": "victim_light_0", "class": "victim", "delivered": False},
        "operator": {"object": "hazard_heavy_1", "class": "hazard", "delivered": False}}}
    assert experience(record) == [("robot", "victim", "light", False), ("human", "hazard", "heavy", False)]
    joint = {"joint_carry": True, "sent_for": {r: {"object": "victim_heavy_0", "class": "victim",
                                                   "delivered": True} for r in ("robot", "operator")}}
    assert experience(joint) == [("joint", "victim", "heavy", True)]


def test_the_job_refuses_unknown_parameters_and_the_spec_loads(tmp_path):
    with pytest.raises(UsageError, match=r"unknown parameter\(s\) \['trails'\]"):
        run_job({"trails": 3}, tmp_path, RunOptions())
    with pytest.raises(UsageError, match="learn_trials must be a whole number"):
        run_job({"learn_trials": -1}, tmp_path, RunOptions())
    (job,) = load_spec(ROOT / "tasks" / "unequal.toml")
    assert job.kind == "unequal" and job.params["trials"] == 30 and job.params["learn_trials"] == 40


def test_a_tiny_run_writes_its_files_and_resumes(tmp_path):
    options = dict(trials=1, learn_trials=1, strategies=("situation", "f_delta"), operators=("max_own",),
                   progress=False)
    summary = run_experiment(tmp_path, **options)
    records = [json.loads(line) for line in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert len(records) == 3 and all(r["status"] == "ok" for r in records), records
    assert all("capabilities" in r and r["robots"] == ["wheeled_manipulator", "long_arm"] for r in records)
    signs = summary["design"]["distribution"]["delta_sign"]
    assert signs["+"] > 0.2 and signs["-"] > 0.2  # both signs, for a physical reason
    assert summary["design"]["perceived_as_built"] == 1.0
    assert summary["learning"]["curve"][-1]["k"] == 1
    assert "max_own f_delta" in format_summary(summary)
    assert iio.imread(tmp_path / "unequal.png").shape[1] > 500
    again = run_experiment(tmp_path, **options)  # resumed: nothing runs again
    assert len((tmp_path / "results.jsonl").read_text().splitlines()) == 3
    assert again["cells"] == summary["cells"]


def test_the_base_arm_no_longer_pushes_a_shelf_prop_to_the_floor():
    """Learning trials 12 and 21 (seed 2026): before the shelf had its rim, the base arm's tries pushed
    the light victim off it, then it took it from the floor. Now it never lifts it."""
    from sitrobot.experiments.unequal import learning_trials
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    trials, _ = learning_trials(22, 2026)
    for trial in (trials[12], trials[21]):
        record = run_trial(trial.config, trial.seed)
        sent = record["sent_for"]["robot"]
        assert "light" in sent["object"] and not sent["delivered"], trial.index
        states = {t["to"] for t in record["behaviours"]["robot"]["transitions"]}
        assert "lift" not in states and "arm did not reach the pre-grasp pose" in record["failures"]["robot"]
