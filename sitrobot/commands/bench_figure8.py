"""`sitrobot bench figure8`: Figure 8's wall time, CPU per simulated second and speed-up per backend
(sitrobot.bench.figure8). The issue's targets: --jobs 2 at least 1.8x the throughput of --jobs 1, a
Dask cluster of two workers the same as --jobs 2, 30 trials per condition in <= 90 s on two quiet cores.
"""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=30, metavar="N", help="trials per condition (30)")
    parser.add_argument("--backends", default="1,2,dask", metavar="LIST",
                        help="comma-separated: 1 (--jobs 1), 2 (--jobs 2), dask (two local workers); "
                             "default 1,2,dask")
    parser.add_argument("--time-limit", type=float, default=None, metavar="S",
                        help="simulated seconds per trial (default: the experiment's)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.bench.figure8 import parse_backends, run_benchmark
    from sitrobot.errors import UsageError
    from sitrobot.experiments.trials import check_time_limit

    if args.trials < 1:
        raise UsageError(f"--trials must be >= 1, got {args.trials}")
    backends = parse_backends(args.backends)
    extra = []
    if args.time_limit is not None:
        extra = ["--time-limit", str(check_time_limit(args.time_limit, "--time-limit"))]
    figures = run_benchmark(args.trials, backends, extra)
    from sitrobot.commands.formatting import print_figures

    print_figures(figures, args.json)
    return 0
