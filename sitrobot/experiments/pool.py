"""Trials in local worker processes: records in finish order, crashed workers survived, no orphans.

The workers are loky processes (joblib's process backend, used directly through its executor so that a
dead worker is one trial's problem, not the run's). Each worker builds its own environment from the
trial's config (composer environments cannot be pickled).

A crashed worker. A trial that kills its worker process (the out-of-memory killer's SIGKILL, a crash in
native code) breaks the whole pool: every trial in flight then fails with TerminatedWorkerError, and
which one killed the worker is unknown. So at most `workers` trials are in flight, and after a crash
those that were in flight run again one at a time in a fresh pool, where a crash can only be the
trial's own. A trial that crashed twice, the second time alone, is recorded with status "error" and
the reason; the run goes on. Trials that crashed only beside another one give exactly the record an
uninterrupted run gives, since each trial's result depends on its seed alone.

Orphans. Each worker watches its parent (`PARENT_POLL_S`) and ends itself when the parent is gone, so a
killed ``sitrobot`` leaves no worker computing on.
"""

from __future__ import annotations

import os
import re
import threading
import time
from collections import Counter, deque
from collections.abc import Iterator
from typing import Any

from sitrobot.experiments.trials import Trial, TrialFunction, error_record, execute

PARENT_POLL_S = 0.5  # how often a worker checks that its parent lives, in [s]
CRASHES_ALLOWED = 1  # worker deaths a trial may cause and still be run again


def watch_parent(parent: int, poll_s: float = PARENT_POLL_S) -> None:
    """Worker initializer: a daemon thread that ends this process once `parent` is no longer its parent.

    A process whose parent dies is handed to another (init, or a subreaper), so its parent id changes.
    A thread polling os.getppid() works on every POSIX system and, unlike Linux's PR_SET_PDEATHSIG, does
    not fire when merely the parent's thread that started the worker ends.
    """

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(poll_s)
        os._exit(1)  # the results have nobody to go to: stop now, whatever the trial is doing

    threading.Thread(target=watch, name="sitrobot-parent-watch", daemon=True).start()


def _crash_reason(error: BaseException) -> str:
    codes = re.search(r"exit codes of the workers are (\{[^}]*\})", " ".join(str(error).split()))
    detail = f" (exit codes {codes.group(1)})" if codes else ""
    return (f"{type(error).__name__}: the worker process running this trial died twice{detail}: "
            "killed (the out-of-memory killer?) or crashed in native code")


def run_in_processes(trial_fn: TrialFunction, todo: list[Trial], workers: int) -> Iterator[dict[str, Any]]:
    """Yield each trial's record as it finishes, on `workers` processes (see the module doc).

    Closing the generator (or an exception in the consumer) kills the workers at once.
    """
    from joblib.externals.loky import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from joblib.externals.loky.process_executor import BrokenProcessPool

    waiting = deque(todo)  # not started yet
    alone: deque[Trial] = deque()  # in flight at a crash: run again one at a time
    crashes: Counter[tuple[str, int]] = Counter()
    executor = None
    in_flight: dict[Any, Trial] = {}  # future -> trial
    try:
        while waiting or alone:
            if executor is None:
                executor = ProcessPoolExecutor(
                    max_workers=workers, initializer=watch_parent, initargs=(os.getpid(),)
                )
            isolated = bool(alone)
            batch = [alone.popleft()] if isolated else [waiting.popleft()
                                                        for _ in range(min(workers, len(waiting)))]
            try:
                in_flight.update({executor.submit(execute, trial_fn, trial): trial for trial in batch})
            except BrokenProcessPool:  # a worker died with no trial of ours in it: take fresh workers
                (alone if isolated else waiting).extendleft(reversed(batch))
                executor.shutdown(wait=True)
                executor = None
                continue
            lost: list[tuple[Trial, BaseException]] = []
            broken = False  # the pool refused a trial: a worker died, its trials report it
            while in_flight:
                done, _ = wait(list(in_flight), return_when=FIRST_COMPLETED)
                for future in done:
                    trial = in_flight.pop(future)
                    try:
                        record = future.result()
                    except BrokenProcessPool as error:
                        lost.append((trial, error))
                        continue
                    yield record
                    # keep `workers` trials in flight, unless a crash is being traced or one was seen
                    if not isolated and not lost and not broken and waiting:
                        try:
                            in_flight[executor.submit(execute, trial_fn, waiting[0])] = waiting[0]
                            waiting.popleft()
                        except BrokenProcessPool:
                            broken = True  # a worker died since this trial finished
            if not lost and not broken:
                continue
            executor.shutdown(wait=True)  # broken: its workers are gone or going
            executor = None  # a broken pool takes no more work: the next trials get fresh workers
            for trial, crash in lost:
                crashes[trial.key] += 1
                if isolated and crashes[trial.key] > CRASHES_ALLOWED:
                    yield error_record(trial, _crash_reason(crash))
                else:
                    alone.append(trial)
    finally:
        if executor is not None:
            _kill(executor, in_flight)


def _kill(executor: Any, futures: Any) -> None:
    """Shut the pool down now, killing its workers mid-trial.

    loky's shutdown(kill_workers=True) drops the work items not yet handed to a worker while a work id
    may still wait in its queue, which then fails in its manager thread (a KeyError traceback). Every
    future is handed over (running or done) within milliseconds of its submission: wait for that first.
    """
    deadline = time.monotonic() + 2.0
    while not all(f.running() or f.done() for f in futures) and time.monotonic() < deadline:
        time.sleep(0.005)
    executor.shutdown(wait=True, kill_workers=True)
