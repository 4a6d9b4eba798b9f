"""`sitrobot experiment space`: the paper's Figure 9 (situation analysis vs controls, whole space)."""

from __future__ import annotations

import argparse
import json
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=100, metavar="T", help="trials (100)")
    parser.add_argument("--matrices", type=int, default=1000, metavar="M", help="matrices per trial (1000)")
    parser.add_argument("--seed", type=int, default=2008, help="random seed (2008)")
    parser.add_argument("--convention", choices=("kelley", "paper"), default="kelley",
                        help="orientation of the analysis")
    parser.add_argument("--out", default="results/space", metavar="DIR",
                        help="folder for results.json and figure9.png")
    parser.add_argument("--json", action="store_true", help="print results.json")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from sitrobot.experiments.space import check_arguments, space, text_table, write
    from sitrobot.specs import option_name

    check_arguments(args.trials, args.matrices, args.seed, args.convention, option_name)  # named as typed
    results = space(args.trials, args.matrices, args.seed, args.convention)
    write(results, Path(args.out))
    if args.json:
        json.dump(results, sys.stdout)
        print()
    else:
        print(text_table(results))
        print(f"files in {args.out}: results.json, figure9.png")
    return 0
