"""`sitrobot experiment symmetry`: Table 3 with a symmetry axis, and f_delta against the paper's f."""

from __future__ import annotations

import argparse
import json
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--per-cell", type=int, default=5000, metavar="N",
                        help="matrices per (area, delta bin) cell (5000)")
    parser.add_argument("--bins", type=int, default=8, metavar="B",
                        help="equal delta bins over [-1, 1] (8; an even number keeps the signs apart)")
    parser.add_argument("--trials", type=int, default=100, metavar="T", help="held-out trials (100)")
    parser.add_argument("--matrices", type=int, default=1000, metavar="M", help="matrices per trial (1000)")
    parser.add_argument("--seed", type=int, default=2008, help="random seed (2008)")
    parser.add_argument("--convention", choices=("kelley", "paper"), default="kelley",
                        help="orientation of the analysis")
    parser.add_argument("--out", default="results/symmetry", metavar="DIR",
                        help="folder for summary.json, table.md, table.csv, f_delta.json and the figures")
    parser.add_argument("--json", action="store_true", help="print summary.json")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from sitrobot.experiments.numerical import output_folder
    from sitrobot.experiments.symmetry import check_arguments, symmetry, text_report, write
    from sitrobot.specs import option_name

    arguments = (args.per_cell, args.bins, args.trials, args.matrices, args.seed, args.convention)
    check_arguments(*arguments, name=option_name)  # named as typed
    output_folder(Path(args.out))  # a bad folder is refused before the run, not after it
    summary, _ = symmetry(*arguments)
    files = write(summary, Path(args.out))
    if args.json:
        json.dump(summary, sys.stdout)
        print()
    else:
        print(text_report(summary))
        print(f"files in {args.out}: {', '.join(files)}")
    return 0
