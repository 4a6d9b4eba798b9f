"""`sitrobot experiment cleanup`: the paper's Figure 8 experiment (4 conditions x N physical trials)."""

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
from sitrobot.errors import UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=30, help="trials per condition (default 30)")
    add_parallel_arguments(parser, scheduler_timeout=True)
    add_results_arguments(parser, out="results/cleanup", seed=2008, seed_help="the experiment's seed")
    add_scene_arguments(parser)
    from sitrobot.console.cli_options import OPERATOR_HELP, add_console_arguments

    parser.add_argument("--operator", default="max_own",
                        help=f"the teleoperated robot's operator: {OPERATOR_HELP}")
    from sitrobot.commands.trial import add_situation_arguments

    add_situation_arguments(parser)  # --situation --posterior --rule --samples (one posterior for all trials)
    add_progress_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    from sitrobot.render.cli_options import add_video_arguments

    add_video_arguments(parser, count=True)  # --videos K --camera --width --height --fps --quality
    add_console_arguments(parser)  # --host --port --operator-timeout --speed


def run(args: argparse.Namespace) -> int:
    import contextlib

    from sitrobot.commands.trial import situation_config
    from sitrobot.console.cli_options import console_from_args
    from sitrobot.experiments.cleanup import format_summary, run_experiment
    from sitrobot.experiments.runner import check_scheduler_timeout
    from sitrobot.experiments.trials import check_seed, check_trial_count
    from sitrobot.render.cli_options import video_settings

    check_seed(args.seed, "--seed")
    check_trial_count(args.trials, "--trials")
    params = dict(
        trials=args.trials,
        seed=args.seed,
        jobs=args.jobs,
        scheduler=args.scheduler,
        scheduler_timeout_s=check_scheduler_timeout(args.scheduler_timeout_s),
        progress=args.progress,
        videos=args.videos,
        video_settings=video_settings(args),
        operator=args.operator,
        **situation_config(args),
        **scene_config(args),
    )
    console = console_from_args(args)  # None unless --operator web / web-drive; validates its options
    if console is not None and (args.jobs != 1 or args.scheduler):
        raise UsageError("a person runs the trials one at a time: --operator web needs --jobs 1 and no "
                         "--scheduler")
    with console if console is not None else contextlib.nullcontext():
        summary = run_experiment(Path(args.out), console=console, **params)
    print_summary(summary, args.json, format_summary)
    if summary.get("video_errors"):
        import sys

        from sitrobot.render.trial_videos import videos_failed

        sys.stdout.flush()  # the summary first, then the one line on stderr
        raise videos_failed(summary["video_errors"], summary["files"]["results.jsonl"])
    return 0
