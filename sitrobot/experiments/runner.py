"""Run the trials of an experiment: per-trial seeds, parallel or distributed workers, streamed results.

An experiment is a set of named conditions, each a picklable configuration, times a number of trials
(`sitrobot.experiments.trials`: seeds and records). Results stream into ``out/results.jsonl``: one JSON
line per finished trial, written whole and fsynced by the process that holds the file (this one) as
each trial finishes (`sitrobot.experiments.results_file`), so a killed run loses no finished trial and
running again with the same ``out`` resumes where it stopped. A trial whose function raises, or whose
worker process dies twice, is recorded with ``status = "error"`` and its reason, and the run goes on.

Backends: in-process (jobs = 1), local worker processes (jobs > 1, `sitrobot.experiments.pool`; each
worker builds its own environment, composer environments cannot be pickled) and Dask distributed
(``scheduler`` = a scheduler address, `sitrobot.experiments.dask_backend`; needs the ``dask`` extra).
Every backend gives the same records.

Faults: a file that cannot be written (full disk, read-only folder) ends the run with an OutputError
naming it, the cause and how many trials are kept; a scheduler that cannot be reached, or has no
workers, is refused before any file is written.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Generator, Iterable
from contextlib import closing
from pathlib import Path
from typing import Any

from sitrobot.errors import BackendError, UsageError
from sitrobot.experiments.results_file import RESULTS_FILE, ResultsFile, read_results, repair
from sitrobot.experiments.trials import (  # noqa: F401  (the runner's public names)
    KEY,
    MAX_TRIALS,
    Trial,
    TrialFunction,
    execute,
    plan,
    seed_record,
)
from sitrobot.files import cannot_write, cause, write_text

__all__ = ["KEY", "MANIFEST_FILE", "RESULTS_FILE", "Trial", "check_scheduler", "check_scheduler_timeout",
           "execute", "plan", "read_results", "pending", "run_trials", "seed_record", "worker_count"]

MANIFEST_FILE = "manifest.json"
VERSION_KEY = "sitrobot_version"  # every manifest names the version of sitrobot that ran its trials
SCHEDULER_TIMEOUT_S = 60.0  # default wait for a Dask scheduler to answer and a worker to join, in [s]


def _manifest_text(manifest: dict[str, Any]) -> str:
    return json.dumps(manifest, indent=2, sort_keys=True, default=str) + "\n"


def _stamped(manifest: dict[str, Any]) -> dict[str, Any]:
    import sitrobot

    return {**manifest, VERSION_KEY: sitrobot.__version__}


def _read_manifest(path: Path) -> dict[str, Any]:
    try:
        old = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError):
        old = None
    if not isinstance(old, dict):
        raise UsageError(f"{path} is not a run's manifest (not a JSON object); remove the folder")
    return old


def compare_manifest(out: Path, manifest: dict[str, Any]) -> bool:
    """Whether `out` already holds this experiment's manifest; UsageError if it holds another's, or one
    written by another version of sitrobot (its trials and the new ones would not be one experiment).
    A manifest written before manifests named the version matches on the other keys."""
    path = out / MANIFEST_FILE
    if not path.exists():
        return False
    old = _read_manifest(path)
    new = json.loads(_manifest_text(_stamped(manifest)))
    if VERSION_KEY not in old:
        new.pop(VERSION_KEY)
    differing = sorted(key for key in set(old) | set(new) if old.get(key) != new.get(key))
    if differing:
        versions = (f" (sitrobot {old.get(VERSION_KEY)} there, {new.get(VERSION_KEY)} here)"
                    if VERSION_KEY in differing else "")
        raise UsageError(
            f"{out} holds a run with different {', '.join(differing)}{versions}; "
            "choose another --out folder or remove it"
        )
    return True


def check_manifest(out: Path, manifest: dict[str, Any]) -> None:
    """Write the run's manifest (with the version of sitrobot), or refuse to resume a folder that holds a
    different experiment."""
    if not compare_manifest(out, manifest):
        write_text(out / MANIFEST_FILE, _manifest_text(_stamped(manifest)), "no trial has run")


def worker_count(jobs: int) -> int:
    """The worker processes to start for `--jobs`: at least 1 (else UsageError), at most the CPUs this
    process may use (each worker holds its own MuJoCo scene; more than the CPUs only adds memory and
    switching), which is said in one line on stderr when it caps the request."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {jobs}")
    available = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if jobs > available:
        print(f"sitrobot: --jobs {jobs} is more than the {available} CPUs here: running {available} workers",
              file=sys.stderr)
        return available
    return jobs


def check_scheduler(value: Any, what: str = "scheduler") -> str | None:
    """A Dask scheduler's address (a string) or None (the trials run here), else UsageError naming `what`."""
    if value is not None and not isinstance(value, str):
        raise UsageError(f"{what} must be an address string, got {value!r}")
    return value


def check_scheduler_timeout(value: Any, what: str = "--scheduler-timeout-s") -> float:
    """A positive finite number of seconds, else UsageError naming `what`."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 < value < float("inf"):
        raise UsageError(f"{what} must be a positive number of seconds, got {value!r}")
    return float(value)


def _make_folder(out: Path) -> None:
    try:
        out.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise UsageError(f"cannot make the results folder {out}: it exists and is not a folder") from None
    except OSError as error:
        raise UsageError(f"cannot make the results folder {out}: {cause(error)}") from None


def run_trials(
    trial_fn: TrialFunction,
    trials: list[Trial],
    out: Path,
    *,
    manifest: dict[str, Any] | None = None,
    jobs: int = 1,
    scheduler: str | None = None,
    scheduler_timeout_s: float = SCHEDULER_TIMEOUT_S,
    progress: bool | None = None,
    description: str = "trials",
) -> list[dict[str, Any]]:
    """Run every trial not yet in ``out/results.jsonl``; return all records sorted by (condition, trial).

    jobs: parallel worker processes when no scheduler is given.
    scheduler: the address of a Dask distributed scheduler ("tcp://host:8786"); workers there run the
        trials, this process streams their results to the file.
    scheduler_timeout_s: how long to wait for the scheduler to answer and for a worker to be there [s].
    progress: show a progress bar on stderr; None: only when stderr is a terminal.
    Raises UsageError (bad arguments, a folder of another experiment), OutputError (a file that cannot be
    written: the trials finished so far are kept) and BackendError (the workers went away).
    """
    out = Path(out)
    if scheduler is None:
        jobs = worker_count(jobs)
    elif isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {jobs}")
    scheduler_timeout_s = check_scheduler_timeout(scheduler_timeout_s)
    if out.exists() and not out.is_dir():
        raise UsageError(f"cannot make the results folder {out}: it exists and is not a folder")
    # What is done, read without writing anything, so that a refused run changes nothing in `out`.
    if manifest is not None and out.is_dir():
        compare_manifest(out, manifest)
    path = out / RESULTS_FILE
    wanted = {trial.key for trial in trials}
    todo = pending(trials, out)

    dask = None
    if todo and scheduler is not None:
        from sitrobot.experiments.dask_backend import DaskTrials

        dask = DaskTrials(scheduler, scheduler_timeout_s)  # connected, with a worker: or nothing written
    try:
        _make_folder(out)
        if manifest is not None:
            check_manifest(out, manifest)
        records = _unique(r for r in repair(path) if (r.get(KEY), r.get("trial")) in wanted)
        todo = [trial for trial in trials if trial.key not in {(r[KEY], r["trial"]) for r in records}]
        _stream(_backend(trial_fn, todo, jobs, dask), path, records, len(trials), progress, description)
    finally:
        if dask is not None:
            dask.close()
    return sorted(records, key=lambda r: (str(r[KEY]), int(r["trial"])))


def pending(trials: list[Trial], out: Path) -> list[Trial]:
    """The trials of `trials` that ``out/results.jsonl`` does not hold yet, in their order (reads only)."""
    wanted = {trial.key for trial in trials}
    done = {(r.get(KEY), r.get("trial")) for r in read_results(Path(out) / RESULTS_FILE)} & wanted
    return [trial for trial in trials if trial.key not in done]


def _unique(records: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """The first record of each trial (a file concatenated by hand may hold one twice)."""
    seen: dict[tuple[Any, Any], dict[str, Any]] = {}
    for record in records:
        seen.setdefault((record[KEY], record["trial"]), record)
    return list(seen.values())


def _stream(source: Generator[dict[str, Any], None, None], path: Path, records: list[dict[str, Any]],
            total: int, progress: bool | None, description: str) -> None:
    """Write each record of `source` to `path` as it comes, appending it to `records`."""
    from tqdm import tqdm

    def kept() -> str:
        return f"{len(records)} of {total} trials kept; run again to resume"

    if progress is None:
        progress = sys.stderr.isatty()
    failures = sum(1 for r in records if r.get("status") != "ok")
    bar = tqdm(total=total, initial=len(records), desc=description, unit="trial", disable=not progress,
               dynamic_ncols=True)
    bar.set_postfix(failures=failures)
    try:
        with closing(source):
            try:
                results = ResultsFile(path)
            except OSError as error:
                raise cannot_write(path, error, kept()) from None
            with results:
                for record in source:
                    try:
                        results.write(record)
                    except OSError as error:
                        raise cannot_write(path, error, kept()) from None
                    records.append(record)
                    failures += record.get("status") != "ok"
                    bar.set_postfix(failures=failures)
                    bar.update(1)
    except BackendError as error:
        raise BackendError(f"{error} ({kept()})") from None
    finally:
        bar.close()


def _backend(
    trial_fn: TrialFunction, todo: list[Trial], jobs: int, dask: Any
) -> Generator[dict[str, Any], None, None]:
    """The records of `todo` as they finish (a generator: closing it stops the workers)."""
    if not todo:
        return
    if dask is not None:
        yield from dask.run(trial_fn, todo)
    elif jobs == 1 or len(todo) == 1:
        yield from (execute(trial_fn, trial) for trial in todo)
    else:
        from sitrobot.experiments.pool import run_in_processes

        yield from run_in_processes(trial_fn, todo, min(jobs, len(todo)))
