"""Trials on a Dask distributed cluster: connect, wait for workers (saying so), survive lost workers.

`DaskTrials(address, timeout_s)` connects to the scheduler and waits until at least one worker has
joined, before the run writes any file; it says ``waiting for Dask workers at ADDRESS`` on stderr after
`NOTICE_S` and gives up (BackendError) after `timeout_s`, also when every worker leaves during the run.
A worker that dies while running a trial is Dask's to handle: the scheduler runs the trial again in
another (or a restarted) worker, up to its ``distributed.scheduler.allowed-failures`` setting (3 by
default), then fails it with KilledWorker; the trial is then recorded with status "error" and the
reason, and the run goes on. (Submitting it again from here would count its new deaths against the
trials that happened to share the dying workers.)
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from typing import Any

from sitrobot.errors import BackendError, UsageError
from sitrobot.experiments.trials import Trial, TrialFunction, error_record, execute

NOTICE_S = 5.0  # without a worker this long, say what the run is waiting for, in [s]
POLL_S = 0.5  # how often the worker count is checked while nothing finishes, in [s]


def check_address(scheduler: str) -> None:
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


class DaskTrials:
    """A connection to a Dask scheduler that has workers (see the module doc); close() it when done."""

    def __init__(self, address: str, timeout_s: float):
        try:
            from distributed import Client
        except ImportError:
            raise UsageError("--scheduler needs Dask distributed: pip install 'sitrobot[dask]'") from None
        check_address(address)
        self.address, self.timeout_s = address, timeout_s
        try:
            self.client = Client(address, timeout=timeout_s, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as error:
            raise UsageError(f"cannot reach the Dask scheduler at {address} within {timeout_s:g} s "
                             f"(--scheduler-timeout-s): {error}") from None
        try:
            self._wait_for_workers(time.monotonic())
        except BaseException:
            self.close()
            raise

    def _workers(self) -> int:
        try:
            return len(self.client.scheduler_info().get("workers", {}))
        except Exception as error:  # the connection broke: distributed raises OSError or its own errors
            raise BackendError(f"lost the Dask scheduler at {self.address}: "
                               f"{type(error).__name__}: {error}") from None

    def _wait_for_workers(self, since: float) -> None:
        """Return once a worker is there; say so after NOTICE_S, BackendError after timeout_s."""
        noticed = False
        while self._workers() == 0:
            waited = time.monotonic() - since
            if waited >= self.timeout_s:
                raise BackendError(f"no Dask worker at {self.address} for {self.timeout_s:g} s "
                                   "(--scheduler-timeout-s); start workers with `dask worker "
                                   f"{self.address}`")
            if waited >= NOTICE_S and not noticed:
                print(f"sitrobot: waiting for Dask workers at {self.address} (none connected; giving up "
                      f"after {self.timeout_s:g} s, --scheduler-timeout-s)", file=sys.stderr, flush=True)
                noticed = True
            time.sleep(min(POLL_S, self.timeout_s))

    def run(self, trial_fn: TrialFunction, todo: list[Trial]) -> Iterator[dict[str, Any]]:
        """Yield each trial's record as it finishes; closing the generator cancels what is left."""
        from distributed import wait
        from distributed.scheduler import KilledWorker

        pending = {self.client.submit(execute, trial_fn, trial, pure=False): trial for trial in todo}
        try:
            while pending:
                try:
                    with self.client.as_current():  # wait() works on the current client, not this one
                        done, _ = wait(list(pending), timeout=POLL_S, return_when="FIRST_COMPLETED")
                except TimeoutError:
                    if self._workers() == 0:
                        self._wait_for_workers(time.monotonic())
                    continue
                except Exception as error:  # cancelled futures: the scheduler restarted or went away
                    raise BackendError(f"lost the Dask scheduler at {self.address}: "
                                       f"{type(error).__name__}: {error}") from None
                if not any(future.status in ("finished", "error") for future in done):
                    time.sleep(POLL_S)  # results lost with their worker ("lost"), being computed again
                for future in done:
                    if future.status == "finished":
                        try:
                            # its result lives on a worker: if that worker died meanwhile, the scheduler
                            # computes it again, so wait a while and then look at the other trials
                            record = future.result(timeout=POLL_S)
                        except TimeoutError:
                            continue
                        pending.pop(future)
                        yield record
                        continue
                    if future.status != "error":
                        continue
                    trial = pending.pop(future)
                    failure = future.exception()
                    what = ("the Dask workers running this trial kept dying (killed, out of memory, or a "
                            "crash in native code)" if isinstance(failure, KilledWorker)
                            else "Dask could not run this trial")
                    yield error_record(trial, f"{type(failure).__name__}: {what}: {failure}")
        finally:
            if pending:
                self.client.cancel(list(pending))

    def close(self) -> None:
        self.client.close()
