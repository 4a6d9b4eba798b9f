"""The options the physical commands share: the scene, the parallel backend, the results folder.

`sitrobot trial` and the experiments (`cleanup`, `partners`, `learn`) spawn scenes the same way and run
their trials on the same backends, so each option is defined once here, with its help and its checks.
"""

from __future__ import annotations

import argparse
from typing import Any

SCHEDULER_TIMEOUT_S = 60.0  # sitrobot.experiments.runner's default (not imported: it loads numpy)
DEFAULT_TIME_LIMIT_S = 180.0  # sitrobot.tasks.cleanup_rescue.trial_config's default, for the help


def add_scene_arguments(parser: argparse.ArgumentParser, *, per: str = "trial") -> None:
    """--victims, --hazards (a count or an inclusive range LO..HI), --perception, --robot, --behaviour
    and --time-limit-s.

    per: what one time limit and one spawn cover ("trial" or "round"), for the help text.
    """
    for kind in ("victims", "hazards"):
        parser.add_argument(
            f"--{kind}", default="1..6", metavar="N|LO..HI", help=f"{kind} spawned per trial (default 1..6)"
        )
    parser.add_argument("--perception", default="state", help="state | camera (default state)")
    parser.add_argument(
        "--robot", "--robots", dest="robot", action="append", metavar="NAME|ROLE=NAME",
        help="the robots (sitrobot.world.robots, e.g. long_arm): NAME for both, or ROLE=NAME "
             "(robot=..., operator=...), repeatable (default wheeled_manipulator)",
    )
    parser.add_argument(
        "--behaviour", "--behaviours", dest="behaviour", action="append", metavar="NAME|ROLE=NAME",
        help="how a role carries out its action (sitrobot.behaviours.registry, e.g. push): NAME for both, "
             "or ROLE=NAME, repeatable (default auto: pick-carry, or a joint carry of a heavy prop)",
    )
    parser.add_argument(
        "--time-limit-s", "--time-limit", dest="time_limit_s", type=float, default=None, metavar="S",
        help=f"simulated seconds per {per} (default {DEFAULT_TIME_LIMIT_S:g})",
    )


def scene_config(args: argparse.Namespace) -> dict[str, Any]:
    """The checked keywords of the scene options: victims, hazards, perception and, where given,
    time_limit_s (left out otherwise, so that the configuration's default applies)."""
    from sitrobot.experiments.trials import check_time_limit
    from sitrobot.tasks.cleanup_rescue.trial_config import parse_count_range, parse_robots

    config: dict[str, Any] = {
        "victims": parse_count_range(args.victims, "--victims"),
        "hazards": parse_count_range(args.hazards, "--hazards"),
        "perception": args.perception,
    }
    if args.time_limit_s is not None:
        config["time_limit_s"] = check_time_limit(args.time_limit_s, "--time-limit-s")
    robots = parse_robots(getattr(args, "robot", None))
    if robots is not None:
        config["robots"] = robots
    behaviours = parse_robots(getattr(args, "behaviour", None), "--behaviour", "auto")
    if behaviours is not None:
        config["behaviours"] = behaviours
    return config


def add_parallel_arguments(parser: argparse.ArgumentParser, *, scheduler_timeout: bool = False) -> None:
    """--jobs N (local worker processes) and --scheduler ADDRESS (a Dask distributed scheduler);
    with scheduler_timeout, also --scheduler-timeout-s."""
    parser.add_argument("--jobs", type=int, default=1, metavar="N", help="parallel worker processes")
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help="run the trials on a Dask distributed scheduler (tcp://host:8786)"
    )
    if scheduler_timeout:
        parser.add_argument(
            "--scheduler-timeout-s", "--scheduler-timeout", dest="scheduler_timeout_s", type=float,
            default=SCHEDULER_TIMEOUT_S, metavar="S",
            help=f"seconds to wait for the scheduler to answer and for a worker to be there "
                 f"(default {SCHEDULER_TIMEOUT_S:g})",
        )


def add_results_arguments(parser: argparse.ArgumentParser, *, out: str, seed: int, seed_help: str) -> None:
    """--seed (the experiment's) and --out DIR (the results folder; an existing one is resumed)."""
    parser.add_argument("--seed", type=int, default=seed, help=f"{seed_help} (default {seed})")
    parser.add_argument("--out", default=out, metavar="DIR",
                        help="results folder; an existing one is resumed")
