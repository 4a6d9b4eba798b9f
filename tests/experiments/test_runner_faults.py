"""Faults injected for real: broken results files, a full disk, a read-only folder, killed workers, a
killed parent, a Dask scheduler without workers. No fault loses a finished trial or leaves a half line."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from sitrobot.errors import BackendError, OutputError, UsageError
from sitrobot.experiments import dask_backend, results_file
from sitrobot.experiments.runner import MANIFEST_FILE, RESULTS_FILE, plan, read_results, run_trials

CONDITIONS = {"a": {"scale": 1}, "b": {"scale": 2}}


def draw_trial(config: dict, seed: np.random.SeedSequence) -> dict:
    """A cheap trial: a number drawn from the trial's seed, and `pad` characters to fill a disk."""
    value = int(np.random.default_rng(seed).integers(0, 1_000_000))
    return {"value": value, "scale": config["scale"] * value, "pad": "x" * config.get("pad", 0),
            "wall_time_s": 0.0}


def crashing_trial(config: dict, seed: np.random.SeedSequence) -> dict:
    """draw_trial, except that trial `crash_at` SIGKILLs the process running it (as the out-of-memory
    killer would): every time, or only the first time when `once`. Each attempt is logged to a file."""
    k = seed.spawn_key[0]
    if k == config.get("crash_at"):
        log = Path(config["log"]) / f"{config['name']}-{k}"
        attempts = log.read_text().count("\n") if log.exists() else 0
        with log.open("a") as handle:
            handle.write(f"{os.getpid()}\n")
        if not (config.get("once") and attempts):
            os.kill(os.getpid(), signal.SIGKILL)
    return draw_trial(config, seed)


def _strip(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in records]


def _whole_lines(path: Path) -> list[dict]:
    """Every line of the file, each a complete record (the file ends with a newline)."""
    data = path.read_bytes()
    assert data == b"" or data.endswith(b"\n"), data[-80:]
    return [json.loads(line) for line in data.decode().splitlines()]


# -- 1. broken lines ---------------------------------------------------------------------------------

def test_a_broken_line_inside_the_file_is_repaired_once_and_never_appended_after(tmp_path, capsys):
    trials = plan(CONDITIONS, 6, seed=4)
    full = run_trials(draw_trial, trials, tmp_path / "full", progress=False)
    part = tmp_path / "part"
    run_trials(draw_trial, trials[:9], part, progress=False)
    # killed between writing a line's first half and the next run's line: a half line, then newline
    lines = (part / RESULTS_FILE).read_text().splitlines(keepends=True)
    lines[4] = lines[4][: len(lines[4]) // 2] + "\n"
    (part / RESULTS_FILE).write_text("".join(lines))
    capsys.readouterr()
    resumed = run_trials(draw_trial, trials, part, progress=False)
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "repaired" in err and "removed line 5" in err, err
    assert _strip(resumed) == _strip(full)
    assert len(_whole_lines(part / RESULTS_FILE)) == len(trials)  # the broken trial ran again, once
    # every later run reads the file as it is: nothing to repair, nothing to run, the same records
    again = run_trials(draw_trial, trials, part, progress=False)
    assert capsys.readouterr().err == "" and _strip(again) == _strip(full)


@pytest.mark.parametrize("cut", [0.3, 0.5, 0.99])
def test_a_truncated_file_resumes_to_the_uninterrupted_results(tmp_path, cut):
    trials = plan(CONDITIONS, 4, seed=8)
    full = run_trials(draw_trial, trials, tmp_path / "full", progress=False)
    part = tmp_path / "part"
    run_trials(draw_trial, trials, part, progress=False)
    path = part / RESULTS_FILE
    os.truncate(path, int(path.stat().st_size * cut))  # cut anywhere, inside a line or on its end
    assert _strip(run_trials(draw_trial, trials, part, progress=False)) == _strip(full)
    assert len(_whole_lines(path)) == len(trials)


# -- 2. full disk, read-only folder --------------------------------------------------------------------

def _disk_full_after(monkeypatch, path: Path, whole_lines: int) -> None:
    """Simulate ENOSPC: the results file takes `whole_lines` more lines, then half of one, then fails."""
    real_write = os.write
    state = {"left": whole_lines}

    def write(fd, data):
        if os.path.realpath(f"/proc/self/fd/{fd}") != str(path.resolve()):
            return real_write(fd, data)
        if state["left"] == 0:
            state["left"] = -1
            return real_write(fd, bytes(data[: len(data) // 2]))  # a short write, as a filling disk gives
        if state["left"] < 0:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        state["left"] -= 1
        return real_write(fd, data)

    monkeypatch.setattr(results_file.os, "write", write)


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_full_disk_keeps_whole_lines_and_names_the_file(tmp_path, monkeypatch, jobs):
    trials = plan(CONDITIONS, 5, seed=2)
    full = run_trials(draw_trial, trials, tmp_path / "full", progress=False)
    out = tmp_path / "run"
    run_trials(draw_trial, trials[:2], out, progress=False)
    path = out / RESULTS_FILE
    _disk_full_after(monkeypatch, path, whole_lines=4)
    with pytest.raises(OutputError) as error:
        run_trials(draw_trial, trials, out, jobs=jobs, progress=False)
    assert str(error.value) == (f"cannot write {path}: {os.strerror(errno.ENOSPC)} "
                                "(6 of 10 trials kept; run again to resume)")
    assert len(_whole_lines(path)) == 6  # the half line was cut back off
    monkeypatch.undo()
    assert _strip(run_trials(draw_trial, trials, out, jobs=jobs, progress=False)) == _strip(full)


def test_a_real_full_tmpfs_keeps_whole_lines_and_resumes_once_there_is_room(tmpfs, tmp_path):
    disk = tmpfs.mount("disk", size="64k")
    trials = plan({"a": {"scale": 1, "pad": 3000}, "b": {"scale": 2, "pad": 3000}}, 20, seed=6)
    out = disk / "run"
    with pytest.raises(OutputError) as error:
        run_trials(draw_trial, trials, out, progress=False)
    kept = len(_whole_lines(out / RESULTS_FILE))
    assert 0 < kept < len(trials)
    assert str(error.value) == (f"cannot write {out / RESULTS_FILE}: {os.strerror(errno.ENOSPC)} "
                                f"({kept} of {len(trials)} trials kept; run again to resume)")
    tmpfs.remount(disk, "size=1m")
    resumed = run_trials(draw_trial, trials, out, progress=False)
    assert _strip(resumed) == _strip(run_trials(draw_trial, trials, tmp_path / "full", progress=False))


def test_a_read_only_folder_is_one_error_naming_the_manifest(tmp_path, monkeypatch):
    out = tmp_path / "ro"
    out.mkdir()
    real = Path.write_bytes

    def read_only(self, data):  # EROFS as a read-only mount gives it (root ignores chmod)
        if self.parent == out:
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(self))
        return real(self, data)

    monkeypatch.setattr(Path, "write_bytes", read_only)
    with pytest.raises(OutputError) as error:
        run_trials(draw_trial, plan(CONDITIONS, 2, seed=1), out, manifest={"seed": 1}, progress=False)
    assert str(error.value) == (f"cannot write {out / MANIFEST_FILE}: {os.strerror(errno.EROFS)} "
                                "(no trial has run)")
    assert list(out.iterdir()) == []


def test_a_real_read_only_mount_is_one_error(tmpfs):
    out = tmpfs.mount("ro", read_only=True)
    with pytest.raises(OutputError, match=f"cannot write {out / MANIFEST_FILE}: "):
        run_trials(draw_trial, plan(CONDITIONS, 2, seed=1), out, manifest={"seed": 1}, progress=False)
    with pytest.raises(UsageError, match=f"cannot make the results folder {out / 'sub'}: "):
        run_trials(draw_trial, plan(CONDITIONS, 2, seed=1), out / "sub", progress=False)


# -- 3. crashed workers --------------------------------------------------------------------------------

def test_a_worker_killed_once_costs_nothing(tmp_path):
    trials = plan({"a": {"scale": 1}, "b": {"scale": 2, "crash_at": 2, "once": True, "name": "b",
                                            "log": str(tmp_path)}}, 4, seed=3)
    serial = run_trials(draw_trial, trials, tmp_path / "serial", progress=False)
    parallel = run_trials(crashing_trial, trials, tmp_path / "parallel", jobs=2, progress=False)
    assert (tmp_path / "b-2").read_text().count("\n") == 2  # it really was killed, then ran again
    assert _strip(parallel) == _strip(serial)


def test_a_trial_that_kills_its_worker_twice_is_an_error_and_the_run_goes_on(tmp_path):
    trials = plan({"a": {"scale": 1}, "b": {"scale": 2, "crash_at": 1, "name": "b", "log": str(tmp_path)}},
                  4, seed=3)
    serial = {(r["condition_name"], r["trial"]): r
              for r in run_trials(draw_trial, trials, tmp_path / "serial", progress=False)}
    records = run_trials(crashing_trial, trials, tmp_path / "parallel", jobs=2, progress=False)
    failed = [r for r in records if r["status"] != "ok"]
    assert [(r["condition_name"], r["trial"]) for r in failed] == [("b", 1)]
    assert failed[0]["status"] == "error"
    assert "worker process running this trial died twice" in failed[0]["reason"]
    pids = (tmp_path / "b-1").read_text().split()
    assert len(pids) == 2 and pids[0] != pids[1]  # retried once, in a fresh worker
    for r in records:
        if r is not failed[0]:
            assert _strip([r]) == _strip([serial[(r["condition_name"], r["trial"])]])
    assert len(read_results(tmp_path / "parallel" / RESULTS_FILE)) == len(trials)


class _PoolThatBreaks:
    """A stand-in for loky's executor that runs trials at once in this process, except the trial named
    `dies`: its future stays pending, and the next submit finds the pool broken (its worker died after
    another trial finished and before the next was handed over), the race a real pool has."""

    dies: tuple[str, int] | None = None
    pools = 0

    def __init__(self, max_workers, initializer=None, initargs=()):
        type(self).pools += 1
        self.pending = None

    def submit(self, fn, trial_fn, trial):
        from concurrent.futures import Future

        from joblib.externals.loky.process_executor import BrokenProcessPool, TerminatedWorkerError

        if self.pending is not None:  # the worker of the dying trial is gone: the pool is broken
            self.pending.set_exception(TerminatedWorkerError("A worker process was terminated abruptly"))
            self.pending = None
            raise BrokenProcessPool("the pool is broken")
        future = Future()
        if trial.key == self.dies:
            type(self).dies = None  # it dies once
            self.pending = future
        else:
            future.set_result(fn(trial_fn, trial))
        return future

    def shutdown(self, wait=True, kill_workers=False):
        pass


def test_a_pool_that_breaks_between_two_trials_loses_none(tmp_path, monkeypatch):
    from joblib.externals import loky

    from sitrobot.experiments.pool import run_in_processes
    from sitrobot.experiments.trials import Trial

    trials = plan(CONDITIONS, 3, seed=7)
    assert all(isinstance(t, Trial) for t in trials)
    monkeypatch.setattr(loky, "ProcessPoolExecutor", _PoolThatBreaks)
    _PoolThatBreaks.dies, _PoolThatBreaks.pools = trials[0].key, 0
    records = list(run_in_processes(draw_trial, trials, workers=2))
    serial = run_trials(draw_trial, trials, tmp_path / "serial", progress=False)
    key = lambda r: (r["condition_name"], r["trial"])  # noqa: E731
    assert sorted(map(key, records)) == sorted(map(key, serial))  # every trial once, none lost
    assert _strip(sorted(records, key=key)) == _strip(sorted(serial, key=key))
    assert _PoolThatBreaks.pools >= 2  # the broken pool was replaced


def test_a_trial_that_kills_its_dask_worker_twice_is_an_error_and_the_run_goes_on(tmp_path):
    distributed = pytest.importorskip("distributed")
    import dask

    always = {"scale": 3, "crash_at": 1, "name": "always", "log": str(tmp_path)}
    trials = plan({"a": {"scale": 1}, "always": always}, 2, seed=5)
    serial = {(r["condition_name"], r["trial"]): r
              for r in run_trials(draw_trial, trials, tmp_path / "serial", progress=False)}
    # the scheduler runs a trial again once after its worker died (the default is 3 times), and gives
    # each worker no more trials than threads, so that no other trial is on a worker when it dies; two
    # workers, so that the run goes on while the nanny restarts a killed one (slow on a loaded machine)
    settings = {"distributed.scheduler.allowed-failures": 1, "distributed.scheduler.worker-saturation": 1.0}
    with dask.config.set(settings), distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, protocol="tcp", host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        records = run_trials(crashing_trial, trials, tmp_path / "dask", scheduler=cluster.scheduler_address,
                             scheduler_timeout_s=180.0, progress=False)  # a restarted worker: slow here
    by_key = {(r["condition_name"], r["trial"]): r for r in records}
    assert by_key[("always", 1)]["status"] == "error"
    assert "KilledWorker: the Dask workers running this trial kept dying" in by_key[("always", 1)]["reason"]
    assert (tmp_path / "always-1").read_text().count("\n") == 2  # run again once, by the scheduler
    for key, record in by_key.items():
        if key != ("always", 1):
            assert _strip([record]) == _strip([serial[key]])


# -- 4. orphans ----------------------------------------------------------------------------------------

ORPHAN_SCRIPT = """
import os, sys, time
from pathlib import Path
from sitrobot.experiments.runner import plan, run_trials

def busy(config, seed):
    Path(config["dir"], f"worker-{os.getpid()}").touch()
    end = time.time() + 120
    while time.time() < end:
        sum(range(10_000))
    return {}

run_trials(busy, plan({"a": {"dir": sys.argv[1]}}, 2, 0), Path(sys.argv[1]) / "out", jobs=2, progress=False)
"""


def _gone(pid: int) -> bool:
    psutil = pytest.importorskip("psutil")  # comes with distributed

    try:
        return psutil.Process(pid).status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


def test_workers_stop_soon_after_their_parent_is_killed(tmp_path):
    pytest.importorskip("psutil")
    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("needs 2 CPUs for 2 workers")
    parent = subprocess.Popen([sys.executable, "-c", textwrap.dedent(ORPHAN_SCRIPT), str(tmp_path)])
    workers: list[int] = []
    try:
        deadline = time.monotonic() + 60
        while len(workers) < 2 and time.monotonic() < deadline:
            workers = [int(p.name.split("-")[1]) for p in tmp_path.glob("worker-*")]
            time.sleep(0.1)
        assert len(workers) == 2, "the workers did not start"
        parent.kill()
        parent.wait()
        deadline = time.monotonic() + 5  # a few seconds, where they used to compute on for minutes
        while not all(_gone(pid) for pid in workers) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert all(_gone(pid) for pid in workers)
    finally:
        parent.kill()
        for pid in workers:
            if not _gone(pid):
                os.kill(pid, signal.SIGKILL)


# -- 5. Dask without workers, an unreachable scheduler -----------------------------------------------------

def test_a_scheduler_without_workers_says_so_and_gives_up_leaving_no_files(tmp_path, monkeypatch, capsys):
    distributed = pytest.importorskip("distributed")
    monkeypatch.setattr(dask_backend, "NOTICE_S", 0.5)
    with distributed.LocalCluster(n_workers=0, processes=False, protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        started = time.monotonic()
        with pytest.raises(BackendError) as error:
            run_trials(draw_trial, plan(CONDITIONS, 2, seed=1), tmp_path / "out", scheduler=address,
                       scheduler_timeout_s=2.0, manifest={"seed": 1}, progress=False)
        assert time.monotonic() - started < 20
    assert f"no Dask worker at {address} for 2 s (--scheduler-timeout-s)" in str(error.value)
    assert f"waiting for Dask workers at {address}" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_an_unreachable_scheduler_leaves_no_files(tmp_path):
    pytest.importorskip("distributed")
    with pytest.raises(UsageError, match="cannot reach the Dask scheduler at tcp://127.0.0.1:9"):
        run_trials(draw_trial, plan(CONDITIONS, 1, seed=1), tmp_path / "out", scheduler="tcp://127.0.0.1:9",
                   scheduler_timeout_s=1.0, manifest={"seed": 1}, progress=False)
    assert not (tmp_path / "out").exists()
    (tmp_path / "kept").mkdir()  # an existing folder: nothing is written into it either
    with pytest.raises(UsageError, match="cannot reach the Dask scheduler"):
        run_trials(draw_trial, plan(CONDITIONS, 1, seed=1), tmp_path / "kept", scheduler="tcp://127.0.0.1:9",
                   scheduler_timeout_s=1.0, manifest={"seed": 1}, progress=False)
    assert list((tmp_path / "kept").iterdir()) == []
