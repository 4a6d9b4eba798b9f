"""`sitrobot run FILE`: execute every job of an experiment spec (see sitrobot.specs)."""

from __future__ import annotations

import argparse
import json
import sys

from sitrobot.commands.formatting import add_progress_argument


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("spec", metavar="FILE", help="a spec file, e.g. tasks/paper.toml")
    parser.add_argument("--quick", action="store_true", help="small, fast versions of the jobs")
    parser.add_argument("--video", metavar="PATH", help="write an MP4 for jobs that can render one")
    parser.add_argument("--jobs", type=int, default=1, metavar="N", help="parallel worker processes")
    add_progress_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the job summaries as JSON")
    parser.epilog = ("The whole spec is checked before any job runs. A relative `out` is relative to the "
                     "working directory; an include is relative to the including spec.")


def run(args: argparse.Namespace) -> int:
    from sitrobot.errors import UsageError
    from sitrobot.specs import RunOptions, load_spec, run_job

    if args.jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {args.jobs}")
    jobs = load_spec(args.spec)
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
