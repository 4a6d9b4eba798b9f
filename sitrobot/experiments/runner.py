"""Run the trials of an experiment: per-trial seeds, parallel or distributed workers, streamed results.

An experiment is a set of named conditions, each a picklable configuration, times a number of trials.
Trial k of every condition gets the seed ``SeedSequence(seed).spawn(n)[k]`` (a child's seed depends only
on k, never on n or on the worker that runs it), so any ``jobs`` and any backend give the same results and
all conditions see the same random scenes (a paired design, as in the paper, where one matrix was tested
with both situation analysis and the control strategy).

Results stream into ``out/results.jsonl``: one JSON line per finished trial, written and flushed by the
process that holds the file (this one) as each trial finishes, so a killed run loses no finished trial and
running again with the same ``out`` resumes where it stopped. A trial whose function raises is recorded with
``status = "error"`` and its reason, and the run goes on.

Backends: in-process (jobs = 1), joblib processes (jobs > 1; each worker builds its own environment,
composer environments cannot be pickled) and Dask distributed (``scheduler`` = a scheduler address;
needs the ``dask`` extra).
"""

from __future__ import annotations

import json
import os
import sys
import time
import traceback
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.errors import UsageError

TrialFunction = Callable[[Any, np.random.SeedSequence], dict[str, Any]]

RESULTS_FILE = "results.jsonl"
MANIFEST_FILE = "manifest.json"
KEY = "condition_name"  # the record key naming the experiment's condition (trial results may use "condition")
MAX_TRIALS = 100_000  # per condition: more only exhausts memory spawning seeds (1e10 hung the command)
SCHEDULER_TIMEOUT_S = 10.0  # how long to wait for a Dask scheduler to answer, in [s]


@dataclass(frozen=True)
class Trial:
    """One trial to run: which condition, its index k within the condition, its config and seed."""

    condition: str
    index: int
    config: Any
    seed: np.random.SeedSequence


def plan(conditions: Mapping[str, Any], n_trials: int, seed: int) -> list[Trial]:
    """All trials, interleaved by index (k=0 of every condition first) so a partial run stays balanced."""
    if not 1 <= n_trials <= MAX_TRIALS:
        raise UsageError(f"the number of trials must lie within 1..{MAX_TRIALS}, got {n_trials}")
    if not conditions:
        raise UsageError("an experiment needs at least one condition")
    children = np.random.SeedSequence(seed).spawn(n_trials)
    # a fresh SeedSequence object per trial: spawning from a shared one would advance its counter and make
    # one condition's draws depend on whether another condition ran first in the same process
    return [
        Trial(name, k, config, np.random.SeedSequence(children[k].entropy, spawn_key=children[k].spawn_key))
        for k in range(n_trials)
        for name, config in conditions.items()
    ]


def seed_record(seed: np.random.SeedSequence) -> dict[str, Any]:
    """The seed as JSON: entropy and spawn key reproduce it with SeedSequence(entropy, spawn_key=...)."""
    entropy = seed.entropy
    assert isinstance(entropy, int)  # a trial's seed descends from one integer
    return {"entropy": entropy, "spawn_key": [int(k) for k in seed.spawn_key]}


def execute(trial_fn: TrialFunction, trial: Trial) -> dict[str, Any]:
    """Run one trial in whatever process holds it; its JSON record (never raises Exception).

    The record is the trial's result plus ``condition_name``, ``trial``, ``status`` ("ok" unless the trial
    says otherwise, "error" when it raised), ``wall_time_s`` and ``seed_sequence``.
    """
    record: dict[str, Any] = {}
    start = time.perf_counter()
    try:
        result = trial_fn(trial.config, trial.seed)
    except Exception as error:  # a failed trial is data: record why and let the run go on
        frame = traceback.extract_tb(error.__traceback__)[-1]
        record.update(
            status="error",
            reason=f"{type(error).__name__}: {error} (at {Path(frame.filename).name}:{frame.lineno})",
            wall_time_s=time.perf_counter() - start,
        )
    else:
        record.update(result)
        record.setdefault("status", "ok")
        record.setdefault("wall_time_s", time.perf_counter() - start)
    # the runner's keys (which condition of the experiment, which trial) win over the trial's own
    record.update({KEY: trial.condition, "trial": trial.index, "seed_sequence": seed_record(trial.seed)})
    return record


class ResultsFile:
    """``results.jsonl`` opened for appending: each record is one line, flushed to disk when written."""

    def __init__(self, path: Path):
        self.path = path
        _drop_partial_line(path)
        self._file = path.open("a", encoding="utf-8")

    def write(self, record: dict[str, Any]) -> None:
        self._file.write(json.dumps(record, sort_keys=True) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())  # a finished trial survives even a crash of the machine

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> ResultsFile:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _drop_partial_line(path: Path) -> None:
    """Cut a last line left half-written by a killed run, so that appending starts on a fresh line."""
    if not path.exists():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        with path.open("r+b") as handle:
            handle.truncate(data.rfind(b"\n") + 1)


def read_results(path: Path) -> list[dict[str, Any]]:
    """The complete records of a results file (a half-written last line is ignored)."""
    if not path.exists():
        return []
    records = []
    lines = path.read_text(encoding="utf-8").splitlines()
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            if number == len(lines):
                break  # the last line of a killed run
            raise UsageError(f"{path}: line {number} is not valid JSON") from None
        if not isinstance(record, dict):
            raise UsageError(f"{path}: line {number} is not a trial's record (a JSON object)")
        records.append(record)
    return records


def check_manifest(out: Path, manifest: dict[str, Any]) -> None:
    """Write the run's manifest, or refuse to resume a folder that holds a different experiment."""
    path = out / MANIFEST_FILE
    text = json.dumps(manifest, indent=2, sort_keys=True, default=str)
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError):
            old = None
        if not isinstance(old, dict):
            raise UsageError(f"{path} is not a run's manifest (not a JSON object); remove the folder")
        new = json.loads(text)
        differing = sorted(key for key in set(old) | set(new) if old.get(key) != new.get(key))
        if differing:
            raise UsageError(
                f"{out} holds a run with different {', '.join(differing)}; "
                "choose another --out folder or remove it"
            )
        return
    path.write_text(text + "\n")


def worker_count(jobs: int) -> int:
    """The worker processes to start for `--jobs`: at least 1 (else UsageError), at most the CPUs this
    process may use (each worker holds its own MuJoCo scene; more than the CPUs only adds memory and
    switching), which is said in one line on stderr when it caps the request."""
    if jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {jobs}")
    available = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if jobs > available:
        print(f"sitrobot: --jobs {jobs} is more than the {available} CPUs here: running {available} workers",
              file=sys.stderr)
        return available
    return jobs


def run_trials(
    trial_fn: TrialFunction,
    trials: list[Trial],
    out: Path,
    *,
    manifest: dict[str, Any] | None = None,
    jobs: int = 1,
    scheduler: str | None = None,
    progress: bool = True,
    description: str = "trials",
) -> list[dict[str, Any]]:
    """Run every trial not yet in ``out/results.jsonl``; return all records sorted by (condition, trial).

    jobs: parallel worker processes (joblib) when no scheduler is given.
    scheduler: the address of a Dask distributed scheduler ("tcp://host:8786"); workers there run the
        trials, this process streams their results to the file.
    """
    if scheduler is None:
        jobs = worker_count(jobs)
    elif jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {jobs}")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:  # e.g. --out names an existing file
        raise UsageError(f"cannot make the results folder {out}: {error.strerror or error}") from None
    if manifest is not None:
        check_manifest(out, manifest)
    path = out / RESULTS_FILE
    _drop_partial_line(path)
    previous = _previous(trials, path)
    done = {(r[KEY], r["trial"]) for r in previous}
    todo = [trial for trial in trials if (trial.condition, trial.index) not in done]
    records = list(previous)
    failures = sum(1 for r in previous if r.get("status") != "ok")

    from tqdm import tqdm

    bar = tqdm(
        total=len(trials), initial=len(trials) - len(todo), desc=description, unit="trial",
        disable=not progress, dynamic_ncols=True,
    )
    bar.set_postfix(failures=failures)
    try:
        with ResultsFile(path) as results:
            for record in _backend(trial_fn, todo, jobs, scheduler):
                results.write(record)
                records.append(record)
                failures += record.get("status") != "ok"
                bar.set_postfix(failures=failures)
                bar.update(1)
    finally:
        bar.close()
    return sorted(records, key=lambda r: (str(r[KEY]), int(r["trial"])))


def _previous(trials: list[Trial], path: Path) -> list[dict[str, Any]]:
    """The records in the results file `path` of trials among `trials`."""
    known = {(trial.condition, trial.index) for trial in trials}
    return [r for r in read_results(path) if (r.get(KEY), r.get("trial")) in known]


def pending(trials: list[Trial], out: Path) -> list[Trial]:
    """The trials of `trials` that ``out/results.jsonl`` does not hold yet, in their order."""
    done = {(r[KEY], r["trial"]) for r in _previous(trials, out / RESULTS_FILE)}
    return [trial for trial in trials if (trial.condition, trial.index) not in done]


def _backend(
    trial_fn: TrialFunction, todo: list[Trial], jobs: int, scheduler: str | None
) -> Iterator[dict[str, Any]]:
    if not todo:
        return iter(())
    if scheduler is not None:
        return _dask(trial_fn, todo, scheduler)
    if jobs == 1 or len(todo) == 1:
        return (execute(trial_fn, trial) for trial in todo)
    return _joblib(trial_fn, todo, jobs)


def _joblib(trial_fn: TrialFunction, todo: list[Trial], jobs: int) -> Iterator[dict[str, Any]]:
    from joblib import Parallel, delayed

    # batch_size=1: a trial is seconds of work, so finish-order streaming matters more than dispatch cost.
    parallel = Parallel(
        n_jobs=min(jobs, len(todo)), backend="loky", return_as="generator_unordered", batch_size=1
    )
    yield from parallel(delayed(execute)(trial_fn, trial) for trial in todo)


def _dask(trial_fn: TrialFunction, todo: list[Trial], scheduler: str) -> Iterator[dict[str, Any]]:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise UsageError(
            "--scheduler needs Dask distributed: pip install 'sitrobot[dask]'"
        ) from None
    _check_address(scheduler)
    try:
        client = Client(scheduler, timeout=SCHEDULER_TIMEOUT_S, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as error:
        raise UsageError(f"cannot reach the Dask scheduler at {scheduler}: {error}") from None
    try:
        futures = [client.submit(execute, trial_fn, trial, pure=False) for trial in todo]
        for future in as_completed(futures, loop=client.loop):
            yield future.result()
    finally:
        client.close()


def _check_address(scheduler: str) -> None:
    """Refuse a malformed --scheduler before a Client is made (a half-made Client prints a traceback)."""
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, location = parse_address(scheduler)
        if scheme in ("tcp", "tls", "ws", "wss"):
            parse_host_port(location)
    except (ValueError, TypeError) as error:
        raise UsageError(
            f"--scheduler {scheduler!r} is not a scheduler address like tcp://host:8786: {error}"
        ) from None
