"""`sitrobot experiment learn`: outcome matrices learned from physical trials, and learning curves."""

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
    parser.add_argument("--trials", type=int, default=40, metavar="K",
                        help="learning trials per condition (default 40)")
    parser.add_argument("--eval-trials", type=int, default=30, metavar="M",
                        help="evaluation scenes per condition, each run with both robot actions (default 30)")
    add_parallel_arguments(parser)
    add_results_arguments(parser, out="results/learn", seed=2026, seed_help="the learning trials' seed")
    parser.add_argument("--eval-seed", type=int, default=2008,
                        help="the evaluation scenes' seed (default 2008, Figure 8's)")
    parser.add_argument("--priors", metavar="P,P",
                        help="Beta priors to learn from, all from the same trials (jeffreys = Beta(1/2,1/2), "
                             "the robot's prior; uniform = Beta(1,1)); default jeffreys,uniform")
    parser.add_argument("--samples", type=int, default=1000,
                        help="posterior samples of each learned decision (default 1000, as a trial's)")
    parser.add_argument("--area-samples", type=int, default=2000,
                        help="posterior samples per k for the area agreement (default 2000)")
    add_scene_arguments(parser)
    add_progress_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.experiments.learn import DEFAULT_PRIORS, format_summary, run_experiment
    from sitrobot.experiments.trials import check_seed

    check_seed(args.seed, "--seed")
    check_seed(args.eval_seed, "--eval-seed")
    summary = run_experiment(
        Path(args.out),
        trials=args.trials,
        eval_trials=args.eval_trials,
        seed=args.seed,
        eval_seed=args.eval_seed,
        priors=(DEFAULT_PRIORS if args.priors is None
                else tuple(p.strip() for p in args.priors.split(",") if p.strip())),
        samples=args.samples,
        area_samples=args.area_samples,
        jobs=args.jobs,
        scheduler=args.scheduler,
        progress=args.progress,
        **scene_config(args),
    )
    print_summary(summary, args.json, format_summary, indent=1)
    return 0
