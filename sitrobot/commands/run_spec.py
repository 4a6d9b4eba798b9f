"""`sitrobot run SPEC`: execute every job of an experiment spec (see sitrobot.specs).

SPEC is a spec file or the name of a spec bundled with sitrobot (`sitrobot run paper` runs tasks/paper.toml
from the installed package, so it works outside the checkout); `sitrobot run --list` lists the bundled ones.
"""

from __future__ import annotations

import argparse
import json
import sys

from sitrobot.commands.formatting import add_progress_argument


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("spec", metavar="SPEC", nargs="?",
                        help="a spec file (e.g. my_spec.toml) or a bundled spec's name (e.g. paper)")
    parser.add_argument("--list", action="store_true", help="list the bundled specs and exit")
    parser.add_argument("--quick", action="store_true", help="small, fast versions of the jobs")
    parser.add_argument("--video", metavar="PATH", help="write an MP4 for jobs that can render one")
    parser.add_argument("--jobs", type=int, default=1, metavar="N", help="parallel worker processes")
    add_progress_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the job summaries as JSON")
    parser.epilog = ("The whole spec is checked before any job runs. A relative `out` is relative to the "
                     "working directory; an include is relative to the including spec. An existing file "
                     "wins over a bundled spec of the same name.")


def _list(as_json: bool) -> int:
    """The bundled specs: name, description and file, one a line (or a JSON list)."""
    from sitrobot.resources import find_spec, spec_names
    from sitrobot.specs import spec_description

    specs = [{"name": name, "description": spec_description(path), "path": str(path)}
             for name, path in ((name, find_spec(name)) for name in spec_names())]
    if as_json:
        json.dump(specs, sys.stdout, indent=2)
        print()
    else:
        width = max(len(spec["name"]) for spec in specs)
        for spec in specs:
            print(f"{spec['name']:<{width}}  {spec['description']}")
    return 0


def run(args: argparse.Namespace) -> int:
    from sitrobot.errors import UsageError
    from sitrobot.resources import find_spec
    from sitrobot.specs import RunOptions, load_spec, run_job

    if args.list:
        if args.spec is not None:
            raise UsageError(f"--list takes no spec (got {args.spec!r})")
        return _list(args.json)
    if args.spec is None:
        raise UsageError("give a spec file or a bundled spec's name (`sitrobot run --list` lists them)")
    if args.jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {args.jobs}")
    jobs = load_spec(find_spec(args.spec))
    options = RunOptions(quick=args.quick, video=args.video, jobs=args.jobs, progress=args.progress)
    summaries = []
    for job in jobs:
        if not args.json:
            print(f"== {job.kind} -> {job.out}", flush=True)
        summary = run_job(job, options)
        summaries.append(summary)
        if not args.json:
            text = summary.get("text")
            print(text if text else json.dumps(summary, indent=2, default=str), flush=True)
    if args.json:
        for summary in summaries:
            summary.pop("text", None)
        json.dump(summaries if len(summaries) > 1 else summaries[0], sys.stdout, indent=2, default=str)
        print()
    # a --video that could not be written: every job ran and is kept, then one line and exit status 2
    lost = [(job, summary["video_error"]) for job, summary in zip(jobs, summaries, strict=True)
            if summary.get("video_error")]
    if lost:
        from sitrobot.errors import OutputError

        sys.stdout.flush()
        job, error = lost[0]
        raise OutputError(f"{error}; every job ran and its results are kept (the video's job: {job.out})")
    return 0
