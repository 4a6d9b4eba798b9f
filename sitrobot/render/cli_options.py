"""The video options shared by `sitrobot trial`, `sitrobot experiment cleanup` and others.

    add_video_arguments(parser)            --video PATH --camera --width --height --fps --quality
    add_video_arguments(parser, count=True) the same with --videos K instead of --video PATH
    recorder_from_args(args, path=None)    a VideoRecorder for those options, or None without a video

Kept free of MuJoCo imports so a command's `add_arguments` stays cheap.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from sitrobot.errors import UsageError

DEFAULTS = {"camera": "overhead", "width": 640, "height": 480, "fps": 30.0, "quality": "fast"}


def add_video_arguments(parser: argparse.ArgumentParser, count: bool = False) -> None:
    """Add the video options to `parser`. count: offer `--videos K` (first K trials) not `--video PATH`."""
    group = parser.add_argument_group("video")
    if count:
        group.add_argument("--videos", type=int, default=0, metavar="K",
                           help="write MP4s of the first K trials of each condition into the run's folder")
    else:
        group.add_argument("--video", metavar="PATH", help="write an MP4 of the episode to PATH")
    group.add_argument("--camera", default=DEFAULTS["camera"], metavar="overhead|follow|NAME",
                       help="camera: overhead, follow (the robot), follow:BODY or a model camera name")
    group.add_argument("--width", type=int, default=DEFAULTS["width"], metavar="W",
                       help="frame width in pixels (default 640)")
    group.add_argument("--height", type=int, default=DEFAULTS["height"], metavar="H",
                       help="frame height in pixels (default 480)")
    group.add_argument("--fps", type=float, default=DEFAULTS["fps"], metavar="F",
                       help="frames per second of simulated time (default 30)")
    group.add_argument("--quality", default=DEFAULTS["quality"], choices=("fast", "pretty"),
                       help="fast: no shadows or multisampling (default); pretty: both")


def video_settings(args: argparse.Namespace) -> dict[str, Any]:
    """The recorder keyword arguments of parsed options (for passing to worker processes)."""
    return {key: getattr(args, key, default) for key, default in DEFAULTS.items()}


def recorder_from_args(args: argparse.Namespace, path: str | Path | None = None):
    """A `VideoRecorder` for the parsed options, writing `path` (default: --video); None if no video.

    Validates every option first, so bad input fails before any simulation runs.
    """
    from sitrobot.render.video import VideoRecorder

    target = path if path is not None else getattr(args, "video", None)
    if getattr(args, "videos", 0) < 0:
        raise UsageError(f"--videos must be 0 or more, got {args.videos}")
    if target is None:
        return None
    return VideoRecorder(target, **video_settings(args))
