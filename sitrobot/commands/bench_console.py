"""`sitrobot bench console`: frames per second of the operator's console stream (sitrobot.console.bench).

Target: >= 10 frames/s received at 640x480 on a 2-core CPU without a GPU, in real time.
"""

from __future__ import annotations

import argparse
import math

from sitrobot.commands.formatting import print_summary
from sitrobot.errors import UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seconds", type=float, default=8.0, metavar="S",
                        help="simulated seconds of trial per run (default 8)")
    parser.add_argument("--fps", type=float, default=15.0, help="the console's frame rate (default 15)")
    parser.add_argument("--seed", type=int, default=0, help="the trial's seed (default 0)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.console.bench import bench_console, format_figures
    from sitrobot.experiments.trials import check_seed

    if not (0.5 <= args.seconds <= 600 and math.isfinite(args.seconds)):
        raise UsageError(f"--seconds must lie in [0.5, 600], got {args.seconds}")
    if not (0 < args.fps <= 120):
        raise UsageError(f"--fps must lie in (0, 120], got {args.fps}")
    check_seed(args.seed, "--seed")
    figures = bench_console(args.seconds, args.fps, seed=args.seed)
    print_summary(figures, args.json, format_figures)
    return 0
