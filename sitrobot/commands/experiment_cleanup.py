"""`sitrobot experiment cleanup`: the paper's Figure 8 experiment (4 conditions x N physical trials)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from sitrobot.commands.formatting import add_progress_argument
from sitrobot.errors import UsageError

SCHEDULER_TIMEOUT_S = 60.0  # sitrobot.experiments.runner's default (not imported: it loads numpy)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=30, help="trials per condition (default 30)")
    parser.add_argument("--jobs", type=int, default=1, metavar="N", help="parallel worker processes")
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help="run the trials on a Dask distributed scheduler (tcp://host:8786)"
    )
    parser.add_argument(
        "--scheduler-timeout-s", "--scheduler-timeout", dest="scheduler_timeout_s", type=float,
        default=SCHEDULER_TIMEOUT_S, metavar="S",
        help=f"seconds to wait for the scheduler to answer and for a worker to be there "
             f"(default {SCHEDULER_TIMEOUT_S:g})",
    )
    parser.add_argument("--seed", type=int, default=2008, help="the experiment's seed (default 2008)")
    parser.add_argument(
        "--out", default="results/cleanup", metavar="DIR", help="results folder; an existing one is resumed"
    )
    for kind in ("victims", "hazards"):
        parser.add_argument(
            f"--{kind}", default="1..6", metavar="N|LO..HI", help=f"{kind} per trial (default 1..6)"
        )
    parser.add_argument("--perception", default="state", help="state | camera (default state)")
    from sitrobot.console.cli_options import OPERATOR_HELP, add_console_arguments

    parser.add_argument("--operator", default="max_own",
                        help=f"the teleoperated robot's operator: {OPERATOR_HELP}")
    parser.add_argument(
        "--time-limit-s", "--time-limit", dest="time_limit_s", type=float, default=None, metavar="S",
        help="simulated seconds per trial (default 180)",
    )
    add_progress_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    from sitrobot.render.cli_options import add_video_arguments

    add_video_arguments(parser, count=True)  # --videos K --camera --width --height --fps --quality
    add_console_arguments(parser)  # --host --port --operator-timeout --speed


def run(args: argparse.Namespace) -> int:
    import contextlib

    from sitrobot.console.cli_options import console_from_args
    from sitrobot.experiments.cleanup import format_summary, run_experiment
    from sitrobot.experiments.runner import check_scheduler_timeout
    from sitrobot.experiments.trials import check_trial_count
    from sitrobot.render.cli_options import video_settings
    from sitrobot.tasks.cleanup_rescue.trial_config import check_seed, check_time_limit, parse_count_range

    check_seed(args.seed, "--seed")
    check_trial_count(args.trials, "--trials")
    extra = {}
    if args.time_limit_s is not None:
        extra["time_limit_s"] = check_time_limit(args.time_limit_s, "--time-limit-s")
    params = dict(
        trials=args.trials,
        seed=args.seed,
        jobs=args.jobs,
        scheduler=args.scheduler,
        scheduler_timeout_s=check_scheduler_timeout(args.scheduler_timeout_s),
        progress=args.progress,
        victims=parse_count_range(args.victims, "--victims"),
        hazards=parse_count_range(args.hazards, "--hazards"),
        perception=args.perception,
        videos=args.videos,
        video_settings=video_settings(args),
        operator=args.operator,
        **extra,
    )
    console = console_from_args(args)  # None unless --operator web / web-drive; validates its options
    if console is not None and (args.jobs != 1 or args.scheduler):
        raise UsageError("a person runs the trials one at a time: --operator web needs --jobs 1 and no "
                         "--scheduler")
    with console if console is not None else contextlib.nullcontext():
        summary = run_experiment(Path(args.out), console=console, **params)
    if args.json:
        json.dump(summary, sys.stdout, indent=2)
        print()
    else:
        print(format_summary(summary))
    return 0
