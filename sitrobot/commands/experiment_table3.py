"""`sitrobot experiment table3`: the paper's Table 3 (best transformation per area)."""

from __future__ import annotations

import argparse
import json
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--per-area", type=int, default=1000, metavar="N", help="matrices per area (1000)")
    parser.add_argument("--seed", type=int, default=2008, help="random seed (2008)")
    parser.add_argument("--convention", choices=("kelley", "paper"), default="kelley",
                        help="orientation of the analysis; paper reproduces the published table")
    parser.add_argument("--out", default="results/table3", metavar="DIR",
                        help="folder for results.json, table3.md, table3.png")
    parser.add_argument("--json", action="store_true", help="print results.json")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from sitrobot.experiments.table3 import check_arguments, table3, text_table, write
    from sitrobot.specs import option_name

    check_arguments(args.per_area, args.seed, args.convention, option_name)  # named as typed
    results = table3(args.per_area, args.seed, args.convention)
    write(results, Path(args.out))
    if args.json:
        json.dump(results, sys.stdout, indent=2)
        print()
    else:
        print(text_table(results))
        print(f"files in {args.out}: results.json, table3.md, table3.png")
    return 0
