"""`sitrobot experiment partners`: repeated physical interaction, strategy x operator type x condition."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from sitrobot.commands.formatting import add_progress_argument


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sitrobot.experiments.partners import OPERATORS, STRATEGIES

    parser.add_argument("--trials", type=int, default=30, help="trials per cell (default 30)")
    parser.add_argument("--rounds", type=int, default=6, help="rounds per trial at most (default 6)")
    parser.add_argument("--jobs", type=int, default=1, metavar="N", help="parallel worker processes")
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help="run the trials on a Dask distributed scheduler (tcp://host:8786)"
    )
    parser.add_argument("--seed", type=int, default=2008, help="the experiment's seed (default 2008)")
    parser.add_argument(
        "--out", default="results/partners", metavar="DIR", help="results folder; an existing one is resumed"
    )
    parser.add_argument("--strategies", nargs="+", default=list(STRATEGIES), metavar="NAME",
                        help=f"robot strategies (default {' '.join(STRATEGIES)})")
    parser.add_argument("--operators", nargs="+", default=list(OPERATORS), metavar="TYPE",
                        help=f"operator types (default {' '.join(OPERATORS)})")
    parser.add_argument("--conditions", nargs="+", default=["independent", "dependent"], metavar="NAME",
                        help="independent and/or dependent (default both)")
    for kind in ("victims", "hazards"):
        parser.add_argument(
            f"--{kind}", default="1..6", metavar="N|LO..HI", help=f"{kind} per trial (default 1..6)"
        )
    parser.add_argument("--perception", default="state", help="state | camera (default state)")
    parser.add_argument(
        "--time-limit-s", "--time-limit", dest="time_limit_s", type=float, default=None, metavar="S",
        help="simulated seconds per round (default 180)",
    )
    add_progress_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.experiments.partners import format_summary, run_experiment
    from sitrobot.tasks.cleanup_rescue.trial_config import check_seed, check_time_limit, parse_count_range

    check_seed(args.seed, "--seed")
    extra = {}
    if args.time_limit_s is not None:
        extra["time_limit_s"] = check_time_limit(args.time_limit_s, "--time-limit-s")
    summary = run_experiment(
        Path(args.out), trials=args.trials, rounds=args.rounds, seed=args.seed, jobs=args.jobs,
        scheduler=args.scheduler, progress=args.progress, strategies=tuple(args.strategies),
        operators=tuple(args.operators), conditions=tuple(args.conditions),
        victims=parse_count_range(args.victims, "--victims"),
        hazards=parse_count_range(args.hazards, "--hazards"), perception=args.perception, **extra,
    )
    if args.json:
        json.dump(summary, sys.stdout, indent=2)
        print()
    else:
        print(format_summary(summary))
    return 0
