"""`sitrobot study SPEC --participant ID`: a participant through a study at the operator's console."""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

from sitrobot.commands.formatting import print_summary


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("spec", metavar="SPEC",
                        help="the study spec: a TOML file, or a bundled study's name (operator_console)")
    parser.add_argument("--participant", required=True, metavar="ID",
                        help="the participant's ID (a folder name, e.g. P07); the results go to OUT/ID/")
    parser.add_argument("--index", type=int, default=None, metavar="N",
                        help="the participant's index for the counterbalancing (default: the number in ID)")
    parser.add_argument("--out", default=None, metavar="DIR", help="results folder (default: the spec's out)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    from sitrobot.console.cli_options import add_console_arguments

    add_console_arguments(parser)  # --host --port --operator-timeout --speed
    parser.set_defaults(operator_timeout=None, speed=None)  # then the spec's values, then the defaults


def run(args: argparse.Namespace) -> int:
    from sitrobot.console.session import DEFAULT_TIMEOUT_S, Console
    from sitrobot.console.study import (
        check_participant,
        format_summary,
        load_study,
        participant_index,
        participant_plan,
        run_study,
    )
    from sitrobot.experiments.runner import pending
    from sitrobot.resources import find_spec

    spec = load_study(find_spec(args.spec, "study"))
    check_participant(args.participant)
    index = participant_index(args.participant, args.index)
    out = Path(args.out) if args.out is not None else spec.out
    _, trials = participant_plan(spec, index)
    console = None
    if pending(trials, out / args.participant):  # nothing left to run: no server, nobody to ask
        timeout = args.operator_timeout if args.operator_timeout is not None else spec.operator_timeout_s
        speed = args.speed if args.speed is not None else spec.speed
        console = Console(host=args.host, port=args.port, speed=1.0 if speed is None else speed,
                          timeout_s=DEFAULT_TIMEOUT_S if timeout is None else timeout)
    with console if console is not None else contextlib.nullcontext():
        summary = run_study(spec, args.participant, index, console, out, progress=not args.no_progress)
    print_summary(summary, args.json, format_summary)
    return 0
