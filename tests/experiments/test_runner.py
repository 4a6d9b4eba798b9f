"""The experiment runner: seeds, streaming, resume, failures, joblib and Dask backends."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import numpy as np
import pytest

from sitrobot.errors import UsageError
from sitrobot.experiments import runner
from sitrobot.experiments.runner import (
    RESULTS_FILE,
    execute,
    plan,
    read_results,
    run_trials,
)


def draw_trial(config: dict, seed: np.random.SeedSequence) -> dict:
    """A cheap trial: a few numbers drawn from the trial's seed (and a failure when asked for one)."""
    rng = np.random.default_rng(seed)
    value = int(rng.integers(0, 1_000_000))
    if config.get("fail_when_odd") and value % 2:
        raise RuntimeError("simulation unstable")
    return {"value": value, "scale": config["scale"] * value, "wall_time_s": 0.0}


def pid_trial(config: dict, seed: np.random.SeedSequence) -> dict:
    """draw_trial plus the id of the process that ran it."""
    return {**draw_trial(config, seed), "pid": os.getpid()}


def worker_trial(config: dict, seed: np.random.SeedSequence) -> dict:
    """draw_trial plus the address of the Dask worker that ran it."""
    from distributed import get_worker

    return {**draw_trial(config, seed), "worker": get_worker().address}


CONDITIONS = {"a": {"scale": 1}, "b": {"scale": 2}}


def _strip(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in records]


def test_plan_interleaves_conditions_and_pairs_seeds():
    trials = plan(CONDITIONS, 3, seed=7)
    assert [(t.condition, t.index) for t in trials] == [
        ("a", 0), ("b", 0), ("a", 1), ("b", 1), ("a", 2), ("b", 2)
    ]
    # trial k of each condition sees the same seed, and it does not depend on the number of trials
    assert trials[0].seed.spawn_key == trials[1].seed.spawn_key == (0,)
    assert trials[0].seed.entropy == trials[1].seed.entropy == 7  # the experiment's seed, for every condition
    assert draw_trial({"scale": 1}, trials[2].seed) == draw_trial({"scale": 1}, trials[3].seed)
    assert draw_trial({"scale": 1}, trials[0].seed) != draw_trial({"scale": 1}, trials[2].seed)
    longer = plan(CONDITIONS, 10, seed=7)
    assert draw_trial({"scale": 1}, longer[4].seed) == draw_trial({"scale": 1}, trials[4].seed)


def test_plan_refuses_no_trials():
    with pytest.raises(UsageError, match="must lie within 1..100000, got 0"):
        plan(CONDITIONS, 0, seed=1)
    with pytest.raises(UsageError, match="must lie within 1..100000, got 100001"):
        plan(CONDITIONS, 100_001, seed=1)


def test_execute_records_a_failure_with_its_reason():
    trials = plan({"f": {"scale": 1, "fail_when_odd": True}}, 8, seed=3)
    records = [execute(draw_trial, t) for t in trials]
    failed = [r for r in records if r["status"] == "error"]
    assert failed and len(failed) < len(records)
    assert all("RuntimeError: simulation unstable" in r["reason"] for r in failed)
    assert all("value" in r for r in records if r["status"] == "ok")


def test_results_are_streamed_and_a_run_resumes(tmp_path: Path):
    trials = plan(CONDITIONS, 4, seed=11)
    full = run_trials(draw_trial, trials, tmp_path / "full", progress=False)
    # an interrupted run: 3 trials finished, a fourth line half-written when the process was killed
    part = tmp_path / "part"
    run_trials(draw_trial, trials[:3], part, progress=False)
    with (part / RESULTS_FILE).open("a") as handle:
        handle.write('{"condition_name": "b", "tri')
    assert len(read_results(part / RESULTS_FILE)) == 3
    resumed = run_trials(draw_trial, trials, part, progress=False)
    assert _strip(resumed) == _strip(full)
    lines = (part / RESULTS_FILE).read_text().splitlines()
    assert len(lines) == len(trials)  # nothing ran twice, the broken line is gone
    assert all(json.loads(line) for line in lines)


def test_a_folder_of_another_experiment_is_refused(tmp_path: Path):
    trials = plan(CONDITIONS, 2, seed=1)
    run_trials(draw_trial, trials, tmp_path, manifest={"seed": 1}, progress=False)
    with pytest.raises(UsageError, match="different seed"):
        run_trials(draw_trial, trials, tmp_path, manifest={"seed": 2}, progress=False)


def test_the_manifest_names_the_sitrobot_that_ran_it_and_another_version_is_refused(tmp_path: Path,
                                                                                  monkeypatch):
    import sitrobot

    trials = plan(CONDITIONS, 2, seed=1)
    run_trials(draw_trial, trials[:1], tmp_path, manifest={"seed": 1}, progress=False)
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest == {"seed": 1, "sitrobot_version": sitrobot.__version__}
    written = sitrobot.__version__
    monkeypatch.setattr(sitrobot, "__version__", "99.0", raising=False)
    with pytest.raises(UsageError, match=rf"different sitrobot_version \(sitrobot {re.escape(written)} "
                                         r"there, 99.0 here\)"):
        run_trials(draw_trial, trials, tmp_path, manifest={"seed": 1}, progress=False)
    assert len(read_results(tmp_path / RESULTS_FILE)) == 1  # nothing ran
    # a manifest written before manifests named the version resumes (and is left as it was)
    (tmp_path / "manifest.json").write_text(json.dumps({"seed": 1}))
    assert len(run_trials(draw_trial, trials, tmp_path, manifest={"seed": 1}, progress=False)) == len(trials)
    assert json.loads((tmp_path / "manifest.json").read_text()) == {"seed": 1}


def test_joblib_processes_give_the_same_results(tmp_path: Path):
    trials = plan(CONDITIONS, 3, seed=5)
    serial = run_trials(draw_trial, trials, tmp_path / "one", jobs=1, progress=False)
    parallel = run_trials(pid_trial, trials, tmp_path / "two", jobs=2, progress=False)
    pids = {r.pop("pid") for r in parallel}
    assert os.getpid() not in pids and len(pids) >= 1  # worker processes ran them, not this one
    assert _strip(parallel) == _strip(serial)


def test_dask_local_cluster_runs_trials(tmp_path: Path):
    distributed = pytest.importorskip("distributed")
    trials = plan(CONDITIONS, 2, seed=9)
    serial = run_trials(draw_trial, trials, tmp_path / "one", progress=False)
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, protocol="tcp", host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        remote = run_trials(
            worker_trial, trials, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False
        )
        workers = {worker.address for worker in cluster.workers.values()}
    # the trials really ran on the cluster's worker (outside a worker, get_worker raises: status "error")
    assert {r["status"] for r in remote} == {"ok"} and {r.pop("worker") for r in remote} <= workers
    assert _strip(remote) == _strip(serial)
    assert len(read_results(tmp_path / "dask" / RESULTS_FILE)) == len(trials)


@pytest.mark.parametrize("text", ["{broken", "[1, 2]"])
def test_a_corrupt_manifest_is_named(tmp_path: Path, text: str):
    (tmp_path / "manifest.json").write_text(text)
    with pytest.raises(UsageError, match="manifest.json is not a run's manifest"):
        run_trials(draw_trial, plan(CONDITIONS, 1, seed=1), tmp_path, manifest={"seed": 1}, progress=False)


def test_a_results_line_that_is_not_a_record_is_named(tmp_path: Path):
    (tmp_path / RESULTS_FILE).write_text('{"condition_name": "a", "trial": 0}\n[1, 2]\n')
    with pytest.raises(UsageError, match="line 2 is not a trial's record"):
        run_trials(draw_trial, plan(CONDITIONS, 1, seed=1), tmp_path, progress=False)


def test_an_unreachable_scheduler_is_one_clear_error(tmp_path: Path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(runner, "SCHEDULER_TIMEOUT_S", 1.0)
    with pytest.raises(UsageError, match="cannot reach the Dask scheduler"):
        run_trials(draw_trial, plan(CONDITIONS, 1, seed=1), tmp_path, scheduler="tcp://127.0.0.1:9")


def test_more_jobs_than_cpus_run_as_many_workers_as_cpus_and_say_so(tmp_path: Path, monkeypatch, capsys):
    monkeypatch.setattr(runner.os, "sched_getaffinity", lambda pid: {0, 1}, raising=False)
    assert runner.worker_count(2) == 2 and capsys.readouterr().err == ""
    assert runner.worker_count(64) == 2
    assert "--jobs 64 is more than the 2 CPUs here: running 2 workers" in capsys.readouterr().err
    with pytest.raises(UsageError, match="--jobs must be at least 1, got 0"):
        runner.worker_count(0)
    trials = plan(CONDITIONS, 2, seed=5)
    capped = run_trials(draw_trial, trials, tmp_path / "capped", jobs=500, progress=False)
    assert _strip(capped) == _strip(run_trials(draw_trial, trials, tmp_path / "one", jobs=1, progress=False))
