"""`sitrobot bench analysis`: matrices per second of situation analysis, one core.

batch_2x2_per_s   the batched path (compiled kernel) on random 2x2 matrices: full location tuple + area
numpy_2x2_per_s   the same batched path with backend="numpy" (vectorised numpy, cache-sized chunks)
batch_3x3_per_s   the batched n x m path (general sums of squares) on random 3x3 matrices
scalar_per_s      the single-matrix path: analyze() + area of one OutcomeMatrix at a time
Each figure is the best of --repeat timed runs on the same input; compilation is excluded.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import Any


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--matrices", type=int, default=4_000_000, metavar="N",
                        help="2x2 matrices per timed batch (default 4,000,000)")
    parser.add_argument("--repeat", type=int, default=3, metavar="K", help="timed runs; the best counts")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random matrices")
    parser.add_argument("--json", action="store_true", help="print the figures as one JSON object")


def _best(function, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def run(args: argparse.Namespace) -> int:
    from sitrobot.errors import UsageError

    if not 1000 <= args.matrices <= 20_000_000:  # 20 M: ~2.6 GB of inputs, what memory here allows
        raise UsageError(f"--matrices must be between 1,000 and 20,000,000, got {args.matrices:,}")
    if args.repeat < 1:
        raise UsageError(f"--repeat must be at least 1, got {args.repeat}")
    if args.seed < 0:
        raise UsageError(f"--seed must be a non-negative integer, got {args.seed}")
    import numpy as np

    from sitrobot.situation import DEFAULT_MAPPING, OutcomeMatrix, analyze, analyze_batch
    from sitrobot.situation.batch import numba_available

    rng = np.random.default_rng(np.random.SeedSequence(args.seed))
    n = args.matrices
    robot = rng.integers(0, 24, size=(n, 2, 2)).astype(np.float64)
    human = rng.integers(0, 24, size=(n, 2, 2)).astype(np.float64)
    backend = "numba" if numba_available() else "numpy"
    analyze_batch(robot[:1000], human[:1000], backend=backend)  # compile (or load the cache) first
    figures: dict[str, Any] = {"backend": backend, "matrices": n, "repeat": args.repeat,
                                  "cpus_visible": os.cpu_count()}
    figures["batch_2x2_per_s"] = n / _best(lambda: analyze_batch(robot, human, backend=backend), args.repeat)
    small = min(n, 1_000_000)
    figures["numpy_2x2_per_s"] = small / _best(
        lambda: analyze_batch(robot[:small], human[:small], backend="numpy"), args.repeat)
    n3 = min(n, 200_000)
    r3 = rng.integers(0, 24, size=(n3, 3, 3)).astype(np.float64)
    h3 = rng.integers(0, 24, size=(n3, 3, 3)).astype(np.float64)
    figures["batch_3x3_per_s"] = n3 / _best(lambda: analyze_batch(r3, h3), args.repeat)
    matrices = [OutcomeMatrix(robot[k], human[k]) for k in range(2000)]

    def scalar() -> None:
        for m in matrices:
            DEFAULT_MAPPING.area(analyze(m)[1])

    figures["scalar_per_s"] = len(matrices) / _best(scalar, args.repeat)
    figures["target_batch_2x2_per_s"] = 25_000_000
    if args.json:
        json.dump(figures, sys.stdout)
        print()
    else:
        print(f"situation analysis, one core, {n:,} random 2x2 matrices (best of {args.repeat}):")
        for key in ("batch_2x2_per_s", "numpy_2x2_per_s", "batch_3x3_per_s", "scalar_per_s"):
            print(f"  {key:16s} {figures[key] / 1e6:10.3f} M/s")
        print(f"  (batched backend: {backend}; target batch_2x2_per_s >= 25 M/s)")
    return 0
