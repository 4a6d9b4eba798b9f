"""`sitrobot bench figure8`: the Figure 8 experiment's wall time, CPU time and throughput per backend.

Each backend runs the whole experiment (`sitrobot experiment cleanup`, 4 conditions x `trials`) in a
fresh child process into a fresh results folder, as a user would run it, so the figures include
starting Python, importing MuJoCo and dm_control, starting the workers and each worker's first
build of its environments:

    "1"     --jobs 1: every trial in the one process
    "2"     --jobs 2: two joblib (loky) worker processes
    "dask"  a Dask LocalCluster of two worker processes (one thread each) started by the child,
            the trials sent to it with --scheduler

`wall_s` is the child's wall time; `cpu_s` the CPU time of the child and every process under it
(`resource.getrusage(RUSAGE_CHILDREN)`: workers are waited for when they exit); `sim_s` the simulated
seconds of all trials (summary.json); `cpu_per_sim_s` = cpu_s / sim_s, `throughput` = sim_s /
wall_s [simulated s per wall s], and `speedup_<backend>` the throughput over that of "1". The
results themselves must not depend on the backend (seeds per trial): `same_results` compares the
physical results of every backend with those of the first.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from sitrobot.errors import UsageError

BACKENDS = ("1", "2", "dask")

# Run in the child: the experiment's own CLI, on a local Dask cluster when asked.
_CHILD = """
import sys
from sitrobot.cli import main
argv = sys.argv[1:]
if argv[0] == "dask":
    import distributed
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        code = main([*argv[1:], "--scheduler", cluster.scheduler_address])
else:
    code = main([*argv[1:], "--jobs", argv[0]])
sys.exit(code)
"""

# what may differ between backends: timings and the runner's bookkeeping
_NOT_PHYSICS = ("wall_time_s",)


def parse_backends(text: str) -> list[str]:
    """'1,2,dask' -> ['1', '2', 'dask']; UsageError naming the known backends."""
    backends = [part.strip() for part in text.split(",") if part.strip()]
    unknown = [b for b in backends if b not in BACKENDS]
    if not backends or unknown:
        raise UsageError(f"--backends must list some of {', '.join(BACKENDS)}, got {text!r}")
    return backends


def run_backend(backend: str, out: Path, trials: int, extra: list[str]) -> dict[str, Any]:
    """Run the experiment once with `backend` into `out`; its figures."""
    argv = [sys.executable, "-c", _CHILD, backend, "experiment", "cleanup", "--trials", str(trials),
            "--out", str(out), "--no-progress", "--json", *extra]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(argv, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise UsageError(f"the experiment with backend {backend} failed: {last}")
    summary = json.loads((out / "summary.json").read_text())
    sim = sum(float(c["sim_time_s"]) for c in summary["conditions"].values())
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    failed = sum(c["failed_trials"] for c in summary["conditions"].values())
    return {"wall_s": wall, "cpu_s": cpu, "sim_s": sim, "cpu_per_sim_s": cpu / sim if sim else None,
            "throughput": sim / wall, "failed_trials": failed}


def physical_results(out: Path) -> list[dict[str, Any]]:
    """The trials' results without timings, in (condition, trial) order."""
    from sitrobot.experiments.runner import RESULTS_FILE, read_results

    rows = [{k: v for k, v in r.items() if k not in _NOT_PHYSICS} for r in read_results(out / RESULTS_FILE)]
    return sorted(rows, key=lambda r: (str(r["condition_name"]), int(r["trial"])))


def run_benchmark(trials: int, backends: list[str], extra: list[str] | None = None) -> dict[str, Any]:
    """Figures per backend (keys `<figure>_<backend>`), speed-ups over "1" and `same_results`."""
    figures: dict[str, Any] = {"trials_per_condition": trials}
    results = []
    with tempfile.TemporaryDirectory(prefix="sitrobot-figure8-") as folder:
        for backend in backends:
            out = Path(folder) / f"jobs-{backend}"
            for key, value in run_backend(backend, out, trials, list(extra or [])).items():
                figures[f"{key}_{backend}"] = value
            results.append(physical_results(out))
    if "1" in backends:
        for backend in backends:
            if backend != "1":
                figures[f"speedup_{backend}"] = figures[f"throughput_{backend}"] / figures["throughput_1"]
    figures["same_results"] = all(r == results[0] for r in results[1:])
    return figures
