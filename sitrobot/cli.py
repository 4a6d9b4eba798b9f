"""The `sitrobot` command line: `sitrobot <verb> ...`.

Each verb (and each `experiment` / `bench` sub-verb) lives in its own module, named in the registries
below and imported only when that verb runs, so `sitrobot analyze` never loads MuJoCo. A command module
provides

    def add_arguments(parser: argparse.ArgumentParser) -> None: ...
    def run(args: argparse.Namespace) -> int: ...          # the exit status

and keeps heavy imports (mujoco, dm_control, matplotlib) inside `run`. Bad input (and a file that cannot
be written, workers that went away) raises a `sitrobot.errors.SitrobotError`; `main` prints it as one
line on stderr and exits 2. Any other exception is a bug of sitrobot's: `main` prints its traceback and
a line asking to report it, and exits 1. SIGTERM ends a command as Ctrl-C does (its workers stopped,
its files closed), exit 143.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading
import traceback
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

from sitrobot.errors import SitrobotError

# verb -> (module, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "run": ("sitrobot.commands.run_spec", "run an experiment spec (tasks/*.toml)"),
    "analyze": ("sitrobot.commands.analyze", "situation analysis of one outcome matrix (Figure 5)"),
    "trial": ("sitrobot.commands.trial", "one physical cleanup-and-rescue interaction"),
    "task": ("sitrobot.commands.task", "one trial of a registered physical task, by name (--list)"),
    "view": ("sitrobot.commands.view", "MuJoCo's interactive viewer on the scene (needs a display)"),
    "study": ("sitrobot.commands.study", "a participant through a study at the operator's console (web)"),
}

# `sitrobot experiment NAME`: name -> (module, help)
EXPERIMENTS: dict[str, tuple[str, str]] = {
    "cleanup": ("sitrobot.commands.experiment_cleanup", "Figure 8: cleanup and rescue (physics)"),
    "table3": ("sitrobot.commands.experiment_table3", "Table 3: mean outcome per transformation and area"),
    "space": ("sitrobot.commands.experiment_space", "Figure 9: situation analysis vs controls, whole space"),
    "mapping": ("sitrobot.commands.experiment_mapping", "beyond the paper: finer f, partner-aware robot"),
    "symmetry": ("sitrobot.commands.experiment_symmetry",
                 "beyond the paper: Table 3 with a symmetry axis, f_delta against f"),
    "learn": ("sitrobot.commands.experiment_learn", "beyond the paper: outcome matrices learned (physics)"),
    "partners": ("sitrobot.commands.experiment_partners",
                 "beyond the paper: repeated physical interaction with operator types"),
    "unequal": ("sitrobot.commands.experiment_unequal",
                "beyond the paper: unequal robots, a raised platform only the long arm reaches (physics)"),
}

# `sitrobot bench NAME`: name -> (module, help)
BENCHMARKS: dict[str, tuple[str, str]] = {
    "analysis": ("sitrobot.commands.bench_analysis", "matrices/s of situation analysis (batched, single)"),
    "render": ("sitrobot.commands.bench_render", "frames/s of rendering and of rendering + H.264 encoding"),
    "plugin": ("sitrobot.commands.bench_plugin", "steps/s of dm_control soccer with the situation plug-in"),
    "physics": ("sitrobot.commands.bench_physics", "steps/s, drift, drive accuracy of the physics scene"),
    "grasp": ("sitrobot.commands.bench_grasp", "success, slip and sim time of pickups and joint carries"),
    "lift": ("sitrobot.commands.bench_lift", "a robot's lift capacity and tipping margin"),
    "push": ("sitrobot.commands.bench_push", "how often the push behaviour brings a light prop in"),
    "console": ("sitrobot.commands.bench_console", "frames/s of the operator's console stream (640x480)"),
    "figure8": ("sitrobot.commands.bench_figure8", "Figure 8's wall time, CPU/sim s, speed-up per backend"),
    "planner": ("sitrobot.commands.bench_planner", "lattice planner: compiled search vs Python reference"),
}


class _OneLineParser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line on stderr and exits 2 (no usage dump)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def _add_group(sub, name: str, help_text: str, registry: dict[str, tuple[str, str]]) -> None:
    group = sub.add_parser(name, help=help_text)
    group_sub = group.add_subparsers(dest="sub_verb", metavar="NAME", parser_class=_OneLineParser)
    group_sub.required = True
    for sub_name, (module, sub_help) in registry.items():
        parser = group_sub.add_parser(sub_name, help=sub_help)
        parser.set_defaults(_module=module)
        _load(module).add_arguments(parser)


def _load(module: str):
    return importlib.import_module(module)


def build_parser() -> argparse.ArgumentParser:
    import sitrobot

    parser = _OneLineParser(prog="sitrobot", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"sitrobot {sitrobot.__version__}")
    sub = parser.add_subparsers(dest="verb", metavar="VERB", parser_class=_OneLineParser)
    sub.required = True
    for verb, (module, help_text) in COMMANDS.items():
        verb_parser = sub.add_parser(verb, help=help_text)
        verb_parser.set_defaults(_module=module)
        _load(module).add_arguments(verb_parser)
    if EXPERIMENTS:
        _add_group(sub, "experiment", "run one of the paper's experiments", EXPERIMENTS)
    if BENCHMARKS:
        _add_group(sub, "bench", "measure a performance or quality figure", BENCHMARKS)
    return parser


class Terminated(BaseException):
    """SIGTERM arrived: unwinds the command like KeyboardInterrupt, so its `finally` blocks run."""


@contextmanager
def _sigterm_unwinds() -> Iterator[None]:
    """While the block runs, SIGTERM raises Terminated (once; a second SIGTERM kills as usual).

    Python's default for SIGTERM ends the process at once: no worker is stopped, no file closed, and
    multiprocessing's resource tracker then reports the run's resources as leaked.
    """
    if threading.current_thread() is not threading.main_thread() or (
        signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL
    ):
        yield  # a host program's own handler (or a thread, which cannot set one) is left alone
        return

    def handler(signum: int, frame: object) -> None:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        raise Terminated

    signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _report_line() -> str:
    """Where to report a bug: the package's issue tracker URL if its metadata names one."""
    from importlib import metadata

    import sitrobot

    try:
        urls = metadata.metadata("sitrobot").get_all("Project-URL") or []
    except metadata.PackageNotFoundError:
        urls = []
    version = sitrobot.__version__
    tracker = next((url.split(",", 1)[1].strip() for url in urls
                    if url.split(",", 1)[0].strip().lower() in ("issues", "bug tracker", "tracker")), None)
    where = f"please report it at {tracker}" if tracker else "please report it"
    return f"this is a bug in sitrobot {version}, not in your input; {where} with the traceback above"


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with _sigterm_unwinds():
            status = int(_load(args._module).run(args) or 0)
            sys.stdout.flush()
        return status
    except BrokenPipeError:
        # The reader of our output went away (e.g. `| head`): not an error of ours, and no traceback
        # when Python flushes stdout at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except SitrobotError as error:
        print(f"sitrobot {args.verb}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"sitrobot {args.verb}: interrupted", file=sys.stderr)
        return 130
    except Terminated:
        print(f"sitrobot {args.verb}: terminated", file=sys.stderr)
        return 143
    except Exception as error:
        # Without EGL, dm_control fails when first imported; say so in one line (sitrobot.render.gl).
        from sitrobot.render.gl import rendering_failure

        if (message := rendering_failure(error)) is not None:
            print(f"sitrobot {args.verb}: error: {message}", file=sys.stderr)
            return 2
        traceback.print_exc()
        print(f"sitrobot {args.verb}: internal error: {_report_line()}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
