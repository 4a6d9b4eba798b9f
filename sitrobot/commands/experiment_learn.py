"""`sitrobot experiment learn`: outcome matrices learned from physical trials, and learning curves."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from sitrobot.commands.formatting import add_progress_argument


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=40, metavar="K",
                        help="learning trials per condition (default 40)")
    parser.add_argument("--eval-trials", type=int, default=30, metavar="M",
                        help="evaluation scenes per condition, each run with both robot actions (default 30)")
    parser.add_argument("--jobs", type=int, default=1, metavar="N", help="parallel worker processes")
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help="run the trials on a Dask distributed scheduler (tcp://host:8786)"
    )
    parser.add_argument("--seed", type=int, default=2026, help="the learning trials' seed (default 2026)")
    parser.add_argument("--eval-seed", type=int, default=2008,
                        help="the evaluation scenes' seed (default 2008, Figure 8's)")
    parser.add_argument("--priors", default="uniform,jeffreys", metavar="P,P",
                        help="Beta priors to learn from (uniform = Beta(1,1), jeffreys = Beta(1/2,1/2))")
    parser.add_argument("--samples", type=int, default=1000,
                        help="posterior samples of each learned decision (default 1000, as a trial's)")
    parser.add_argument("--area-samples", type=int, default=2000,
                        help="posterior samples per k for the area agreement (default 2000)")
    parser.add_argument(
        "--out", default="results/learn", metavar="DIR", help="results folder; an existing one is resumed"
    )
    for kind in ("victims", "hazards"):
        parser.add_argument(
            f"--{kind}", default="1..6", metavar="N|LO..HI", help=f"{kind} per trial (default 1..6)"
        )
    parser.add_argument("--perception", default="state", help="state | camera (default state)")
    parser.add_argument(
        "--time-limit-s", "--time-limit", dest="time_limit_s", type=float, default=None, metavar="S",
        help="simulated seconds per trial (default 180)",
    )
    add_progress_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.experiments.learn import format_summary, run_experiment
    from sitrobot.tasks.cleanup_rescue.trial_config import check_seed, check_time_limit, parse_count_range

    check_seed(args.seed, "--seed")
    check_seed(args.eval_seed, "--eval-seed")
    extra = {}
    if args.time_limit_s is not None:
        extra["time_limit_s"] = check_time_limit(args.time_limit_s, "--time-limit-s")
    summary = run_experiment(
        Path(args.out),
        trials=args.trials,
        eval_trials=args.eval_trials,
        seed=args.seed,
        eval_seed=args.eval_seed,
        priors=tuple(p.strip() for p in args.priors.split(",") if p.strip()),
        samples=args.samples,
        area_samples=args.area_samples,
        jobs=args.jobs,
        scheduler=args.scheduler,
        progress=args.progress,
        victims=parse_count_range(args.victims, "--victims"),
        hazards=parse_count_range(args.hazards, "--hazards"),
        perception=args.perception,
        **extra,
    )
    if args.json:
        json.dump(summary, sys.stdout, indent=1)
        print()
    else:
        print(format_summary(summary))
    return 0
