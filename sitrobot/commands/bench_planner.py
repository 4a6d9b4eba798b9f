"""`sitrobot bench planner`: the lattice planner's compiled search against its pure-Python reference on
the planning queries of Figure 8's costliest trial (sitrobot.bench.planner): CPU per plan, speed-up,
and whether the two found the same paths."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--queries", type=Path, default=None, metavar="FILE",
                        help="recorded lattice queries (JSON), not those of Figure 8's costliest trial")
    parser.add_argument("--save", type=Path, default=None, metavar="FILE",
                        help="write the queries recorded from the trial to FILE")
    parser.add_argument("--repeats", type=int, default=3, metavar="N",
                        help="timed rounds of each search (default 3)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.bench.planner import planner_figures
    from sitrobot.errors import UsageError

    if args.repeats < 1:
        raise UsageError(f"--repeats must be at least 1, got {args.repeats}")
    if args.queries is not None and args.save is not None:
        raise UsageError("--save writes recorded queries: it does not go with --queries")
    figures = planner_figures(args.queries, args.repeats, args.save)
    from sitrobot.commands.formatting import print_figures

    print_figures(figures, args.json)
    return 0
