"""`sitrobot trial`: one physical cleanup-and-rescue interaction, printed as a result."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from sitrobot.commands.experiment_options import add_scene_arguments, scene_config
from sitrobot.commands.formatting import location_text, plural
from sitrobot.errors import OutputError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--condition", default="independent",
                        help="independent | dependent (default independent)")
    parser.add_argument(
        "--strategy", default="situation",
        help="situation (default), partner_model (learns the operator's type over the rounds), "
             "partner_model:told (told the operator's type: the ceiling), or a transformation as a "
             "fixed control (max_own ...)",
    )
    parser.add_argument("--seed", type=int, default=0, help="the trial's seed (default 0)")
    add_scene_arguments(parser, per="round")
    from sitrobot.console.cli_options import add_console_arguments
    from sitrobot.interaction.operators import operator_help

    parser.add_argument(
        "--operator", default="max_own", metavar="TYPE",
        help=f"the teleoperated robot's operator (default max_own): {operator_help()}",
    )
    parser.add_argument(
        "--rounds", type=int, default=1, metavar="N",
        help="repeat the interaction up to N rounds, each on what is left in the disaster area (default 1)",
    )
    parser.add_argument(
        "--layout", default="open",
        help="open (the paper's arena, default) | platform (dependent condition: light props on a raised "
             "shelf that only a long arm reaches, e.g. --robot operator=long_arm)",
    )
    add_situation_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    from sitrobot.render.cli_options import add_video_arguments

    add_video_arguments(parser)  # --video PATH --camera --width --height --fps --quality
    add_console_arguments(parser)  # --host --port --operator-timeout --speed


def add_situation_arguments(parser: argparse.ArgumentParser) -> None:
    """--situation, --posterior, --rule, --samples: where the robot's outcome matrix comes from."""
    parser.add_argument(
        "--situation", default="figure1",
        help="the robot's outcome matrix: figure1 (given, default) or learned (from --posterior)",
    )
    parser.add_argument(
        "--posterior", metavar="FILE", help="a delivery posterior saved by `sitrobot experiment learn`"
    )
    parser.add_argument(
        "--rule", "--decision-rule", dest="rule", default="expected_outcome",
        help="a learned robot's decision rule: expected_outcome (default) | most_probable_area",
    )
    parser.add_argument(
        "--samples", type=int, default=1000, help="posterior samples of a learned decision (default 1000)"
    )


def situation_config(args: argparse.Namespace) -> dict[str, Any]:
    """TrialConfig keywords of the situation arguments (the defaults are left out)."""
    extra: dict[str, Any] = {"situation": args.situation, "decision_rule": args.rule, "samples": args.samples}
    if args.posterior is not None:
        extra["posterior"] = args.posterior
    return extra


def config_from_args(args: argparse.Namespace):
    from sitrobot.experiments.trials import check_seed
    from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig, check_rounds

    check_seed(args.seed, "--seed")
    return TrialConfig(
        condition=args.condition,
        strategy=args.strategy,
        operator=args.operator,
        rounds=check_rounds(args.rounds, "--rounds"),
        layout=args.layout,
        **situation_config(args),
        **scene_config(args),
    )


def run(args: argparse.Namespace) -> int:
    import contextlib

    import numpy as np

    from sitrobot.console.cli_options import console_from_args
    from sitrobot.render.cli_options import recorder_from_args
    from sitrobot.render.video import finish_video
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    config = config_from_args(args)
    console = console_from_args(args)  # None unless --operator web / web-drive; validates its options
    recorder = recorder_from_args(args)  # None without --video; validates the options first
    with contextlib.ExitStack() as stack:
        if recorder is not None:
            stack.enter_context(recorder)
        operator = None
        if console is not None:
            stack.enter_context(console)
            label = f"{config.condition}-{config.strategy}, seed {args.seed}"
            operator = console.operator(config.operator, label)
        result = run_trial(config, np.random.SeedSequence(args.seed), recorder, operator=operator)
        # a video that could not be written costs the video, never the trial: "video_error" in the result
        video_error = finish_video(recorder, result)
        if console is not None:
            console.show_result(result, final=True)
    if args.json:
        json.dump(result, sys.stdout, indent=2)
        print()
    else:
        print(format_result(result))
        if "video" in result:
            video = result["video"]
            print(f"wrote {video['path']} ({video['frames']} frames at {video['fps']:g} fps)")
    if video_error is not None:
        sys.stdout.flush()  # the result first, then the one line on stderr
        raise OutputError(f"{video_error}; the trial's result is printed, with video_error")
    return 0


def format_result(result: dict[str, Any]) -> str:
    """A trial result for people."""
    m = result["matrices"]["figure1"]
    lines = [
        f"{result['condition']} condition, strategy {result['strategy']}, seed {result['seed']}: "
        f"{plural(result['victims'], 'victim')}, {plural(result['hazards'], 'hazard')} "
        f"(perceived by {result['perception']})",
        "Figure 1 matrix (robot, operator) - rows robot, columns operator:",
    ]
    for i, label in enumerate(m["robot_actions"]):
        columns = range(len(m["human_actions"]))
        cells = "  ".join(f"({m['robot'][i][j]:g}, {m['human'][i][j]:g})" for j in columns)
        lines.append(f"  {label:>8}: {cells}")
    lines += learned_lines(result.get("learned"))
    delivered = result["delivered"]
    lines += [
        f"location {result['location']}: {location_text(result['location_tuple'])}",
        f"transformation {result['transformation']}: robot {result['robot_action']}, "
        f"operator {result['operator_action']}",
        f"delivered: {plural(delivered['victims'], 'victim')}, {plural(delivered['hazards'], 'hazard')}",
        f"outcome: robot {result['outcome']['robot']:g}, operator {result['outcome']['operator']:g}",
    ]
    console = result.get("operator_console")
    if console:
        decided = console["decided_by"] or "nobody"
        latency = console["decision_latency_s"]
        lines.append(f"operator's console ({console['mode']}): decided by {decided}"
                     + (f" after {latency:.1f} s" if latency is not None else "")
                     + f"; {len(result['operator_inputs'])} inputs recorded")
    for who, reason in result["failures"].items():
        if reason:
            lines.append(f"failure ({who}): {reason}")
    if "rounds" in result:
        lines += format_rounds(result)
    lines.append(
        f"status {result['status']}; {result['sim_time_s']:.1f} s simulated in {result['wall_time_s']:.1f} s"
    )
    return "\n".join(lines)


def learned_lines(learned: dict[str, Any] | None) -> list[str]:
    """A learned robot's belief for people: its mean matrix, P(area), intervals and reason."""
    if not learned:
        return []
    m = learned["matrix"]
    trials = ", ".join(f"{k} {v}" for k, v in learned["posterior"]["trials"].items())
    lines = [f"learned matrix (posterior mean of {learned['posterior']['file']}, trials: {trials}):"]
    for i, label in enumerate(m["robot_actions"]):
        columns = range(len(m["human_actions"]))
        cells = "  ".join(f"({m['robot'][i][j]:.3g}, {m['human'][i][j]:.3g})" for j in columns)
        lines.append(f"  {label:>8}: {cells}")
    location = learned["location"]
    p_area = ", ".join(f"{k} {v:.3f}" for k, v in learned["p_area"].items())
    intervals = ", ".join(
        f"{k} {'undefined' if v is None else f'[{v[0]:.2f}, {v[1]:.2f}]'}"
        for k, v in location["intervals"].items()
    )
    lines += [
        f"P(area) over {learned['samples']} samples: {p_area}",
        f"{location['level']:.0%} credible intervals: {intervals}",
        f"rule {learned['rule']}: {learned['reason']}",
    ]
    return lines


def format_rounds(result: dict[str, Any]) -> list[str]:
    """One line per round, the totals, and why the rounds ended."""
    lines = [f"{len(result['rounds'])} round(s), ended by: {result['ended']}"]
    for r in result["rounds"]:
        belief = r.get("belief")
        learned = ""
        if belief:
            posterior = belief["posterior"]
            top = max(posterior.values())
            likeliest = [t for t, p in posterior.items() if p > top - 1e-9]
            learned = f"; operator's type: {' or '.join(likeliest)} (p={top:.2f} each)" if len(
                likeliest) > 1 else f"; operator's type: {likeliest[0]} (p={top:.2f})"
        lines.append(
            f"  round {r['round']}: V={r['perceived']['victims']} H={r['perceived']['hazards']}, "
            f"{r['location']} -> {r['transformation']}: robot {r['robot_action']}, operator "
            f"{r['operator_action']}; delivered {r['delivered']['victims']} victims, "
            f"{r['delivered']['hazards']} hazards; outcome {r['outcome']['robot']:g}, "
            f"{r['outcome']['operator']:g}{learned}"
        )
    totals = result["totals"]
    lines.append(
        f"totals: {totals['delivered']['victims']} victims, {totals['delivered']['hazards']} hazards; "
        f"outcome robot {totals['outcome']['robot']:g}, operator {totals['outcome']['operator']:g}"
    )
    return lines
