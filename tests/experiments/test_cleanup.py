"""The Figure 8 experiment's conditions, per-condition sums, figure and spec job."""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import pytest

from sitrobot.errors import UsageError
from sitrobot.experiments.cleanup import figure8_conditions, plot_figure8, summarise
from sitrobot.specs import RunOptions, load_spec


def _record(name, trial, robot_action, operator_action, delivered, outcome, status="ok", failure=""):
    return {
        "condition_name": name, "trial": trial, "status": status, "robot_action": robot_action,
        "operator_action": operator_action, "delivered": delivered, "outcome": outcome,
        "failures": {"robot": failure, "operator": ""}, "sim_time_s": 10.0, "wall_time_s": 1.0,
    }


def test_the_four_conditions_of_section_4_1():
    conditions = figure8_conditions(time_limit_s=30.0)
    assert list(conditions) == [
        "independent-situation", "independent-max_own", "dependent-situation", "dependent-max_own"
    ]
    assert all(c.operator == "max_own" and c.time_limit_s == 30.0 for c in conditions.values())
    with pytest.raises(UsageError, match="fixed by the Figure 8"):
        figure8_conditions(strategy="max_joint")


def test_summary_sums_deliveries_outcomes_and_failures():
    conditions = figure8_conditions()
    records = [
        _record("dependent-situation", 0, "rescue", "rescue", {"victims": 1, "hazards": 0},
                {"robot": 2.5, "operator": 5.0}),
        _record("dependent-situation", 1, "cleanup", "rescue", {"victims": 0, "hazards": 0},
                {"robot": 0.0, "operator": 0.0}, failure="could not lift"),
        {"condition_name": "dependent-situation", "trial": 2, "status": "error", "reason": "boom"},
    ]
    row = summarise(records, conditions)["dependent-situation"]
    assert row["trials"] == 3 and row["completed"] == 2 and row["failed_trials"] == 1
    assert row["failure_reasons"] == ["boom"]
    assert (row["victims_rescued"], row["hazards_cleaned"]) == (1, 0)
    assert (row["net_outcome_robot"], row["net_outcome_operator"], row["net_outcome"]) == (2.5, 5.0, 7.5)
    assert row["robot_actions"] == {"cleanup": 1, "rescue": 1}
    assert row["robot_behaviour_failures"] == 1
    assert summarise(records, conditions)["independent-max_own"]["trials"] == 0


def test_figure8_is_a_png(tmp_path: Path):
    conditions = figure8_conditions()
    records = [
        _record(name, 0, "cleanup", "rescue", {"victims": 1, "hazards": 1}, {"robot": 3.0, "operator": 4.0})
        for name in conditions
    ]
    path = tmp_path / "figure8.png"
    plot_figure8(summarise(records, conditions), path)
    image = iio.imread(path)
    assert image.shape[0] > 300 and image.shape[1] > 500


def test_the_paper_spec_includes_the_cleanup_job():
    jobs = load_spec(Path(__file__).parents[2] / "tasks" / "paper.toml")
    cleanup = [job for job in jobs if job.kind == "cleanup"]
    assert len(cleanup) == 1 and cleanup[0].params["trials"] >= 1
    assert RunOptions(quick=True).quick


def test_the_job_refuses_unknown_parameters(tmp_path: Path):
    from sitrobot.experiments.cleanup import run_job

    with pytest.raises(UsageError, match=r"unknown parameter\(s\) \['trails'\]"):
        run_job({"trails": 3}, tmp_path, RunOptions())


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"trials": 1.5}, "trials must be a whole number"),  # was run as 1 trial
        ({"trials": True}, "trials must be a whole number"),
        ({"seed": 1.5}, "seed must be a non-negative integer"),  # was run as seed 1
        ({"seed": -1}, "seed must be a non-negative integer"),
        ({"scheduler": 5}, "scheduler must be an address string"),  # was a traceback
        ({"victims": "a"}, "victims must be a count or a \\[low, high\\] range"),
        ({"victims": [1, 2, 3]}, "victims must be a count or a"),
        ({"hazards": 1.5}, "hazards must be a count or a"),  # was a traceback
        ({"time_limit_s": "x"}, "time_limit_s must be a positive number of seconds"),  # was a traceback
    ],
)
def test_the_job_refuses_bad_values_naming_the_parameter(params, message, tmp_path: Path):
    from sitrobot.experiments.cleanup import run_job

    with pytest.raises(UsageError, match=message):
        run_job({"trials": 1, **params}, tmp_path, RunOptions())


def _physical(records):
    """Records without what may differ between runs (wall time) or backends (nothing else)."""
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in records]


def test_physical_trials_resume_and_match_across_jobs(tmp_path: Path):
    """Short physical trials (1 s of simulated time each) of two conditions: a run interrupted after
    one trial per condition and resumed to two with --jobs 1 equals a fresh run with --jobs 2."""
    from sitrobot.experiments.cleanup import figure8_conditions
    from sitrobot.experiments.runner import RESULTS_FILE, plan, read_results, run_trials
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    everything = figure8_conditions(time_limit_s=1.0, victims=(1, 2), hazards=(1, 2))
    conditions = {name: everything[name] for name in ("independent-situation", "dependent-situation")}
    trials = plan(conditions, 2, seed=5)
    serial = tmp_path / "serial"
    run_trials(run_trial, trials[:2], serial, progress=False)  # the interrupted run: trial 0 of each
    assert len(read_results(serial / RESULTS_FILE)) == 2
    resumed = run_trials(run_trial, trials, serial, progress=False)
    parallel = run_trials(run_trial, trials, tmp_path / "parallel", jobs=2, progress=False)
    assert len(read_results(serial / RESULTS_FILE)) == len(resumed) == len(parallel) == 4
    assert _physical(resumed) == _physical(parallel)
    assert {r["condition"] for r in parallel} == {"independent", "dependent"}


def test_physical_trials_on_a_dask_local_cluster(tmp_path: Path):
    distributed = pytest.importorskip("distributed")
    from sitrobot.experiments.cleanup import figure8_conditions
    from sitrobot.experiments.runner import plan, run_trials
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    conditions = dict(list(figure8_conditions(time_limit_s=1.0, victims=(1, 2), hazards=(1, 2)).items())[2:])
    trials = plan(conditions, 1, seed=3)
    local = run_trials(run_trial, trials, tmp_path / "local", progress=False)
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, protocol="tcp", host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        remote = run_trials(run_trial, trials, tmp_path / "dask", scheduler=cluster.scheduler_address,
                            progress=False)
    assert [r["status"] for r in remote] == ["ok", "ok"]
    assert _physical(remote) == _physical(local)
