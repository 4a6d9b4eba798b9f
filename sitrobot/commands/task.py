"""`sitrobot task NAME`: one trial of a registered physical task (`sitrobot.tasks.registry`), by name."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sitrobot.render.cli_options import add_video_arguments

    parser.add_argument("name", help="the task's name (sitrobot task --list names them)", nargs="?")
    parser.add_argument("--list", action="store_true", help="name the registered tasks and exit")
    parser.add_argument("--seed", type=int, default=0, help="the trial's seed (default 0)")
    parser.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                        help="a task parameter (a number, true/false, or text), repeatable")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    add_video_arguments(parser)


def _value(text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from sitrobot.errors import OutputError, SitrobotError, UsageError
    from sitrobot.experiments.trials import check_seed
    from sitrobot.render.cli_options import recorder_from_args
    from sitrobot.render.video import finish_video
    from sitrobot.tasks.registry import known_tasks, task_spec

    if args.list:
        for name in known_tasks():
            print(f"{name}: {task_spec(name).description}")
        return 0
    if args.name is None:
        raise UsageError(f"name a task; known: {', '.join(known_tasks())}")
    try:
        spec = task_spec(args.name)
    except SitrobotError as error:
        raise UsageError(str(error)) from None
    params = {}
    for text in args.param:
        key, sep, value = text.partition("=")
        if not sep or not key:
            raise UsageError(f"--param {text!r}: give KEY=VALUE")
        params[key] = _value(value)
    params = spec.function("check")(params)
    check_seed(args.seed, "--seed")
    recorder = recorder_from_args(args)  # None without --video; validates the options first
    video_error = None
    if recorder is None:
        result = spec.function("trial")(params, np.random.SeedSequence(args.seed))
    else:
        with recorder:
            result = spec.function("trial")(params, np.random.SeedSequence(args.seed), recorder)
            # a video that could not be written costs the video, never the trial: "video_error"
            video_error = finish_video(recorder, result)
    if args.json:
        json.dump(result, sys.stdout, indent=2)
        print()
    else:
        line = spec.function("describe")(result) if spec.describe else f"status {result.get('status')}"
        print(f"{spec.name}, seed {args.seed}: {line}")
        if "video" in result:
            print(f"wrote {result['video']['path']} ({result['video']['frames']} frames)")
    if video_error is not None:
        sys.stdout.flush()  # the result first, then the one line on stderr
        raise OutputError(f"{video_error}; the trial's result is printed, with video_error")
    return 0
