"""`sitrobot experiment partners`: repeated physical interaction, strategy x operator type x condition."""

from __future__ import annotations

import argparse
from pathlib import Path

from sitrobot.commands.experiment_options import (
    add_parallel_arguments,
    add_results_arguments,
    add_scene_arguments,
    scene_config,
)
from sitrobot.commands.formatting import add_progress_argument, print_summary


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sitrobot.experiments.partners import OPERATORS, STRATEGIES

    parser.add_argument("--trials", type=int, default=30, help="trials per cell (default 30)")
    parser.add_argument("--rounds", type=int, default=6, help="rounds per trial at most (default 6)")
    add_parallel_arguments(parser)
    add_results_arguments(parser, out="results/partners", seed=2008, seed_help="the experiment's seed")
    parser.add_argument("--strategies", nargs="+", default=list(STRATEGIES), metavar="NAME",
                        help=f"robot strategies (default {' '.join(STRATEGIES)})")
    parser.add_argument("--operators", nargs="+", default=list(OPERATORS), metavar="TYPE",
                        help=f"operator types (default {' '.join(OPERATORS)})")
    parser.add_argument("--conditions", nargs="+", default=["independent", "dependent"], metavar="NAME",
                        help="independent and/or dependent (default both)")
    add_scene_arguments(parser, per="round")
    add_progress_argument(parser)
    parser.add_argument("--carry-belief", action="store_true",
                        help="partner_model carries its belief about the operator from trial to trial of a "
                             "cell (trials then run in waves of one index)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.experiments.partners import format_summary, run_experiment
    from sitrobot.experiments.trials import check_seed

    check_seed(args.seed, "--seed")
    summary = run_experiment(
        Path(args.out), trials=args.trials, rounds=args.rounds, seed=args.seed, jobs=args.jobs,
        scheduler=args.scheduler, progress=args.progress, strategies=tuple(args.strategies),
        operators=tuple(args.operators), conditions=tuple(args.conditions), carry_belief=args.carry_belief,
        **scene_config(args),
    )
    print_summary(summary, args.json, format_summary)
    return 0
