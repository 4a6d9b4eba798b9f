"""What the commands share in how they talk to people: location values, counts, the progress option."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Mapping
from typing import Any


def number(value: float | None) -> str:
    """A location value: signed, 4 decimals; "undefined" for 0/0 (None)."""
    return "undefined" if value is None else f"{value:+.4f}"


def location_text(values: Mapping[str, float | None] | None) -> str:
    """``alpha_robot=+0.9630 alpha_human=+0.8538 ...``: the names of the JSON output, in its order."""
    if values is None:
        return "undefined (no decision was made)"
    return " ".join(f"{name}={number(value)}" for name, value in values.items())


def plural(count: int, noun: str, plural_noun: str | None = None) -> str:
    """``1 victim``, ``2 victims``, ``0 victims``."""
    return f"{count} {noun if count == 1 else (plural_noun or noun + 's')}"


def add_progress_argument(parser: argparse.ArgumentParser) -> None:
    """``--progress`` / ``--no-progress``; by default a progress bar only when stderr is a terminal."""
    parser.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                        help="a progress bar on stderr (default: only when stderr is a terminal)")


def print_summary(summary: object, as_json: bool, readable: Callable[[Any], str], indent: int = 2) -> None:
    """The summary on stdout: as JSON (`as_json`, for machines) or as `readable(summary)` (for people)."""
    if as_json:
        json.dump(summary, sys.stdout, indent=indent)
        print()
    else:
        print(readable(summary))


def print_figures(figures: Mapping[str, object], as_json: bool) -> None:
    """A benchmark's figures on stdout: one JSON line (`as_json`), or a name and value per line with
    floats to 4 significant digits."""
    if as_json:
        print(json.dumps(figures))
        return
    width = max((len(name) for name in figures), default=0)
    for name, value in figures.items():
        shown = f"{value:.4g}" if isinstance(value, float) else str(value)
        print(f"{name:<{width}}  {shown}")
