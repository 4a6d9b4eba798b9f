"""`sitrobot bench lift`: a robot's lift capacity and tipping margin (sitrobot.bench.lift).

Two robots of the named kind lift a heavy drum re-weighted to twice each load of a sweep (per gripper,
`--from` to `--to` in `--step` kg), grasped `--reach` m ahead of their bases, raised 0.3 m and held; the
figures are the largest load below which every load held (`held_up_to_kg`), the smallest from which
every load slipped out (`dropped_from_kg`), the largest base pitch of a held lift, and the static
moments about the front caster of one robot holding `held_up_to_kg` there (`tipping`).
"""

from __future__ import annotations

import argparse
import json
import math


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", default="wheeled_manipulator",
                        help="the robot that lifts, by its registered name (default wheeled_manipulator)")
    parser.add_argument("--reach", type=float, default=0.55, metavar="M",
                        help="grasp point ahead of the base origin [m] (default 0.55, as LIFT_CAPACITY_KG's)")
    parser.add_argument("--from", dest="low", type=float, default=5.0, metavar="KG",
                        help="lightest load per gripper of the sweep [kg] (default 5.0)")
    parser.add_argument("--to", dest="high", type=float, default=7.0, metavar="KG",
                        help="heaviest load per gripper [kg] (default 7.0)")
    parser.add_argument("--step", type=float, default=0.05, metavar="KG", help="the sweep's step [kg] (0.05)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def run(args: argparse.Namespace) -> int:
    from sitrobot.bench.lift import lift_trial, tipping
    from sitrobot.errors import SitrobotError, UsageError
    from sitrobot.world.robots import robot_spec

    try:
        robot_spec(args.robot)
    except SitrobotError as error:
        raise UsageError(f"--robot: {error}") from None
    if not (math.isfinite(args.reach) and 0.2 <= args.reach <= 1.0):
        raise UsageError(f"--reach must lie within 0.2..1.0 m, got {args.reach}")
    if not (math.isfinite(args.step) and 0.01 <= args.step <= 1.0):
        raise UsageError(f"--step must lie within 0.01..1.0 kg, got {args.step}")
    if not (math.isfinite(args.low) and math.isfinite(args.high) and 0.1 <= args.low <= args.high <= 20.0):
        raise UsageError(f"--from and --to must satisfy 0.1 <= from <= to <= 20 kg, "
                         f"got {args.low}, {args.high}")
    count = int(round((args.high - args.low) / args.step)) + 1
    loads = [round(args.low + k * args.step, 6) for k in range(count)]
    try:
        trials = [(load, lift_trial("hazard_heavy", n_robots=2, mass_kg=2.0 * load, lift_m=0.3,
                                    robot=args.robot, reach_m=args.reach)) for load in loads]
    except SitrobotError as error:  # a grasp point out of the arm's reach
        raise UsageError(str(error)) from None
    held_up_to = dropped_from = None
    for load, trial in trials:  # the lightest loads up, while every one holds
        if not trial.lifted:
            break
        held_up_to = load
    for load, trial in reversed(trials):  # the heaviest loads down, while every one slips out
        if trial.lifted:
            break
        dropped_from = load
    low = -math.inf if held_up_to is None else held_up_to
    high = math.inf if dropped_from is None else dropped_from
    figures = {
        "robot": args.robot, "reach_m": args.reach, "loads_kg": [loads[0], loads[-1], args.step],
        "held_up_to_kg": held_up_to, "dropped_from_kg": dropped_from,
        "either_way_kg": [load for load in loads if low < load < high],
        "held_base_pitch_rad": max((t.base_pitch_rad for _, t in trials if t.lifted), default=None),
        "warnings": sum(t.warnings for _, t in trials),
    }
    if held_up_to is not None:
        figures["tipping"] = tipping(held_up_to, args.robot, args.reach)
    if args.json:
        print(json.dumps(figures, indent=2))
        return 0
    print(f"{args.robot}, grasp {args.reach:g} m ahead, loads {loads[0]:g}-{loads[-1]:g} kg per gripper in "
          f"{args.step:g} kg steps: every load up to {held_up_to} kg held, every load from {dropped_from} kg "
          f"slipped out, {len(figures['either_way_kg'])} loads between either way; "
          f"{figures['warnings']} MuJoCo warnings")
    if "tipping" in figures:
        tip = figures["tipping"]
        print(f"tipping at {held_up_to} kg: {tip['restoring_kg_m']:.2f} kg m of the robot's "
              f"{tip['robot_mass_kg']:.2f} kg ({tip['com_behind_caster_m']:.3f} m behind the front caster) "
              f"against {tip['tipping_kg_m']:.2f} kg m of the load ({tip['load_beyond_caster_m']:.2f} m "
              f"beyond it): margin {tip['margin']:.2f}; largest base pitch of a held lift "
              f"{figures['held_base_pitch_rad']:.4f} rad")
    return 0
