"""`sitrobot bench push`: how often the `push` behaviour brings a light prop into its zone (one robot, one
prop placed by each seed; sitrobot.bench.push)."""

from __future__ import annotations

import argparse
import json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--kind", default="hazard_light", choices=("hazard_light", "victim_light"),
                        help="the prop pushed (default hazard_light: a drum into disposal)")
    parser.add_argument("--seeds", type=int, default=10, metavar="N", help="seeds 1..N (default 10)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.bench.push import push_benchmark
    from sitrobot.errors import UsageError

    if args.seeds < 1:
        raise UsageError(f"--seeds must be >= 1, got {args.seeds}")
    result = push_benchmark(args.kind, list(range(1, args.seeds + 1)))
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"push {result['kind']}: {result['delivered']} of {result['trials']} delivered "
          f"(the behaviour's own success {result['behaviour_success']}), mean {result['mean_sim_time_s']} s "
          f"simulated, {result['warnings']} MuJoCo warnings")
    for failure in result["failures"]:
        print(f"  failed: {failure}")
    return 0
