"""`sitrobot experiment unequal`: unequal robots in physics, strategy x operator type, platform layout."""

from __future__ import annotations

import argparse
from pathlib import Path

from sitrobot.commands.experiment_options import add_parallel_arguments, add_results_arguments
from sitrobot.commands.formatting import add_progress_argument, print_summary


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sitrobot.experiments.unequal import OPERATORS, ROBOTS, STRATEGIES

    parser.add_argument("--trials", type=int, default=30, help="trials per cell (default 30)")
    parser.add_argument("--learn-trials", type=int, default=40,
                        help="learning trials for the learned matrices (default 40; 0: none)")
    add_parallel_arguments(parser)
    add_results_arguments(parser, out="results/unequal", seed=2008, seed_help="the experiment's seed")
    parser.add_argument("--learn-seed", type=int, default=2026,
                        help="the learning trials' seed (default 2026)")
    parser.add_argument("--strategies", nargs="+", default=list(STRATEGIES), metavar="NAME",
                        help=f"robot strategies (default {' '.join(STRATEGIES)})")
    parser.add_argument("--operators", nargs="+", default=list(OPERATORS), metavar="TYPE",
                        help=f"operator types (default {' '.join(OPERATORS)})")
    parser.add_argument("--robots", nargs=2, default=list(ROBOTS), metavar=("ROBOT", "OPERATOR"),
                        help=f"the autonomous robot's and the operator's robot (default {' '.join(ROBOTS)})")
    parser.add_argument("--perception", default="state", help="state | camera (default state)")
    add_progress_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.experiments.trials import check_seed
    from sitrobot.experiments.unequal import run_experiment
    from sitrobot.experiments.unequal_stats import format_summary

    check_seed(args.seed, "--seed")
    check_seed(args.learn_seed, "--learn-seed")
    summary = run_experiment(
        Path(args.out), trials=args.trials, learn_trials=args.learn_trials, seed=args.seed,
        learn_seed=args.learn_seed, jobs=args.jobs, scheduler=args.scheduler, progress=args.progress,
        strategies=tuple(args.strategies), operators=tuple(args.operators), robots=tuple(args.robots),
        perception=args.perception,
    )
    print_summary(summary, args.json, format_summary)
    return 0
