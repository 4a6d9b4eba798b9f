"""`sitrobot bench grasp`: success rates, slip, grasp forces and time of the behaviours' friction grasps
and carries.

Full physical trials (sitrobot.bench.grasp): `--trials` pickup trials (two light props carried
at once by the two robots, so two pickups per trial), `--trials` joint carries of a heavy prop and
`--trials` lone robots trying a heavy prop, for one root seed (`--seed`) or several (`--seeds 0,1,2`:
the figures per seed and pooled). Targets (pooled over seeds 0, 1, 2): pickup >= 99.5 %, joint carry
100 %, lone heavy lift 0 %, carry slip < 10 mm, no MuJoCo warnings, peak pad force below its bound.
"""

from __future__ import annotations

import argparse
import json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=20, metavar="N", help="trials of each kind (20)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="root seed (default 0)")
    parser.add_argument("--seeds", default=None, metavar="S,S,...",
                        help="root seeds, comma-separated: figures per seed and pooled (overrides --seed)")
    parser.add_argument("--jobs", type=int, default=1, metavar="J", help="parallel processes (default 1)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def parse_seeds(text: str) -> list[int]:
    """'0,1,2' -> [0, 1, 2]; UsageError naming the bad part."""
    from sitrobot.errors import UsageError

    seeds = []
    for part in text.split(","):
        try:
            seed = int(part.strip())
        except ValueError:
            message = f"--seeds must be whole numbers separated by commas, got {part.strip()!r}"
            raise UsageError(message) from None
        if seed < 0:
            raise UsageError(f"--seeds must be >= 0, got {seed}")
        seeds.append(seed)
    if len(set(seeds)) != len(seeds):
        raise UsageError(f"--seeds must be distinct, got {text}")
    return seeds


def _print_figures(result: dict) -> None:
    times = result["mean_sim_time_s"]
    pickup, joint = result["pickup_success_rate"], result["joint_carry_success_rate"]
    print(f"  pickup success              {pickup:.1%} of {result['pickups']} (target >= 99.5%)")
    print(f"  joint carry success         {joint:.1%} of {result['joint_carries']} (target 100%)")
    print(f"  lone robot lifts heavy prop {result['solo_heavy_lift_success_rate']:.1%} (must be 0%); "
          f"gave up and returned {result['solo_heavy_gave_up_rate']:.1%}")
    print(f"  max carry slip              {result['max_carry_slip_m'] * 1000:.1f} mm (target < 10 mm)")
    print(f"  peak grasp contact force    {result['peak_grasp_force_n']:.1f} N on one pad "
          f"(bound {result['grasp_force_bound_n']:.0f} N)")
    print(f"  mean sim time per behaviour pickup {times['pickup']} s, joint carry {times['joint_carry']} s, "
          f"lone heavy {times['solo_heavy']} s")
    print(f"  MuJoCo warnings             {result['warnings']}")
    for failure in result["failures"]:
        print(f"    failed: {failure}")


def run(args: argparse.Namespace) -> int:
    from sitrobot.bench.grasp import run_benchmark, run_seeds
    from sitrobot.errors import UsageError
    from sitrobot.experiments.runner import worker_count

    if args.trials < 1:
        raise UsageError(f"--trials must be >= 1, got {args.trials}")
    seeds = parse_seeds(args.seeds) if args.seeds is not None else None
    args.jobs = worker_count(args.jobs)
    if seeds:
        result = run_seeds(args.trials, seeds, args.jobs)
    else:
        result = run_benchmark(args.trials, args.seed, args.jobs)
    if args.json:
        print(json.dumps(result))
        return 0
    print("grasp mode                    friction")
    if seeds:
        for seed, figures in result["per_seed"].items():
            print(f"seed {seed}")
            _print_figures(figures)
        print(f"pooled over seeds {','.join(map(str, seeds))}")
        _print_figures(result["pooled"])
    else:
        print(f"seed {args.seed}")
        _print_figures(result)
    print(f"wall time                     {result['wall_time_s']} s with {args.jobs} job(s)")
    return 0
