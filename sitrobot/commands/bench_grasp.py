"""`sitrobot bench grasp`: success rates, slip and time of the behaviours' friction grasps and carries.

Full physical trials (sitrobot.bench.grasp): `--trials` pickup trials (two light props carried
at once by the two robots, so two pickups per trial), `--trials` joint carries of a heavy prop and
`--trials` lone robots trying a heavy prop. Targets: pickup >= 98 %, joint carry >= 95 %,
lone heavy lift 0 %, carry slip < 1 cm.
"""

from __future__ import annotations

import argparse
import json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=20, metavar="N", help="trials of each kind (20)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="root seed (default 0)")
    parser.add_argument("--jobs", type=int, default=1, metavar="J", help="parallel processes (default 1)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.bench.grasp import run_benchmark
    from sitrobot.errors import UsageError

    if args.trials < 1:
        raise UsageError(f"--trials must be >= 1, got {args.trials}")
    from sitrobot.experiments.runner import worker_count

    args.jobs = worker_count(args.jobs)
    result = run_benchmark(args.trials, args.seed, args.jobs)
    if args.json:
        print(json.dumps(result))
        return 0
    times = result["mean_sim_time_s"]
    print(f"grasp mode                  {result['grasp_mode']}")
    pickup, joint = result["pickup_success_rate"], result["joint_carry_success_rate"]
    print(f"pickup success              {pickup:.1%} of {result['pickups']} (target >= 98%)")
    print(f"joint carry success         {joint:.1%} of {args.trials} (target >= 95%)")
    print(f"lone robot lifts heavy prop {result['solo_heavy_lift_success_rate']:.1%} (must be 0%); "
          f"gave up and returned {result['solo_heavy_gave_up_rate']:.1%}")
    print(f"max carry slip              {result['max_carry_slip_m'] * 1000:.1f} mm (target < 10 mm)")
    print(f"mean sim time per behaviour pickup {times['pickup']} s, joint carry {times['joint_carry']} s, "
          f"lone heavy {times['solo_heavy']} s")
    print(f"MuJoCo warnings             {result['warnings']}")
    print(f"wall time                   {result['wall_time_s']} s with {args.jobs} job(s), "
          f"{result['mean_wall_time_per_trial_s']} s per trial")
    for failure in result["failures"]:
        print(f"  failed: {failure}")
    return 0
