"""The console options shared by `sitrobot trial`, `sitrobot experiment cleanup` and `sitrobot study`.

    add_console_arguments(parser)   --host --port --operator-timeout --speed
    console_from_args(args, mode)   a `Console` for them when the operator is "web" or "web-drive", else None

Kept free of MuJoCo and aiohttp imports so a command's `add_arguments` stays cheap.
"""

from __future__ import annotations

import argparse

from sitrobot.console.server import DEFAULT_HOST, DEFAULT_PORT
from sitrobot.console.session import DEFAULT_TIMEOUT_S

WEB_OPERATORS = ("web", "web-drive")
OPERATOR_HELP = ("max_own | prompt (a person types the action) | web (a person chooses at the console "
                 "page) | web-drive (a person chooses and drives the robot from the page)")


def add_console_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("operator's console (--operator web / web-drive)")
    group.add_argument("--host", default=DEFAULT_HOST,
                       help=f"address the console listens on (default {DEFAULT_HOST}; any other needs the "
                            "token it prints)")
    group.add_argument("--port", type=int, default=DEFAULT_PORT,
                       help=f"the console's port (default {DEFAULT_PORT}; 0: a free one)")
    group.add_argument("--operator-timeout", type=float, default=DEFAULT_TIMEOUT_S, metavar="SECONDS",
                       help="wall-clock seconds the console waits for each answer; then the operator acts "
                            "max_own (and, driving, stops), recorded in the result "
                            f"(default {DEFAULT_TIMEOUT_S:g})")
    group.add_argument("--speed", type=float, default=1.0, metavar="X",
                       help="simulated seconds per wall second in the console (default 1: real time)")


def console_from_args(args: argparse.Namespace, operator: str | None = None):
    """A `Console` (not started) for the parsed options if `operator` (default --operator) is a console
    one, else None. Validates the options first, so bad input fails before any simulation runs."""
    operator = operator if operator is not None else getattr(args, "operator", None)
    if operator not in WEB_OPERATORS:
        return None
    from sitrobot.console.session import Console

    return Console(host=args.host, port=args.port, timeout_s=args.operator_timeout, speed=args.speed)
