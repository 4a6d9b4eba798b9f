"""`sitrobot experiment mapping`: a finer f and a partner-aware robot (beyond the paper)."""

from __future__ import annotations

import argparse
import json
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--train", type=int, default=200_000, metavar="N", help="training matrices (200,000)")
    parser.add_argument("--trials", type=int, default=100, metavar="T", help="held-out trials (100)")
    parser.add_argument("--matrices", type=int, default=1000, metavar="M", help="matrices per trial (1000)")
    parser.add_argument("--depths", default="1,2,3,4,6,8", metavar="D,D",
                        help="tree depths to evaluate (1,2,3,4,6,8)")
    parser.add_argument("--min-leaf", type=int, default=200, metavar="N", help="training samples per leaf")
    parser.add_argument("--show-depth", type=int, default=None, metavar="D",
                        help="depth whose f is printed (3, or the deepest of --depths if less)")
    parser.add_argument("--partner-trials", type=int, default=200, metavar="N",
                        help="robot-partner pairs per partner type (200)")
    parser.add_argument("--interactions", type=int, default=50, metavar="K",
                        help="interactions per pair (50)")
    parser.add_argument("--seed", type=int, default=2008, help="random seed (2008)")
    parser.add_argument("--convention", choices=("kelley", "paper"), default="kelley",
                        help="orientation of the analysis")
    parser.add_argument("--out", default="results/mapping", metavar="DIR",
                        help="folder for results.json, mapping.txt, mapping.png")
    parser.add_argument("--json", action="store_true", help="print results.json")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from sitrobot.errors import UsageError
    from sitrobot.experiments.mapping import check_arguments, mapping_experiment, text_report, write
    from sitrobot.specs import option_name

    try:
        depths = [int(d) for d in args.depths.split(",")]
    except ValueError:
        raise UsageError(f"--depths must be integers separated by commas, got {args.depths!r}") from None
    arguments = (args.train, args.trials, args.matrices, depths, args.min_leaf, args.partner_trials,
                 args.interactions, args.show_depth, args.seed, args.convention)
    check_arguments(*arguments, name=option_name)  # named as typed
    results, shown = mapping_experiment(*arguments)
    write(results, shown, Path(args.out))
    if args.json:
        json.dump(results, sys.stdout)
        print()
    else:
        print(text_report(results, shown))
        print(f"files in {args.out}: results.json, mapping.txt, mapping.png")
    return 0
