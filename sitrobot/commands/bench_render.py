"""`sitrobot bench render`: frames per second of rendering, and of rendering + H.264 encoding.

The trial scene (sitrobot.world.scene: arena, both robots, 12 victims and hazards spawned in the disaster
zone, the robots driving curves out of the staging area) is rendered through
the same path a trial's video uses: `fps_render` times CameraView.render + the heads-up overlay,
`fps_with_encoding` times VideoRecorder.capture (render + overlay + streaming to ffmpeg) including the
final flush of the encoder. Both skip 5 warm-up frames (context creation, encoder start); physics steps
between frames are not timed. Target: >= 40 fps with encoding at 640x480 in the fast preset on a
2-core CPU without a GPU.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--width", type=int, default=640, metavar="W", help="frame width (default 640)")
    parser.add_argument("--height", type=int, default=480, metavar="H", help="frame height (default 480)")
    parser.add_argument("--frames", type=int, default=150, metavar="N", help="frames per measurement (150)")
    parser.add_argument("--quality", default="fast", choices=("fast", "pretty"), help="preset (fast)")
    parser.add_argument("--camera", default="overhead", help="camera (default overhead)")
    parser.add_argument("--fps", type=float, default=30.0, help="video frame rate of simulated time (30)")
    parser.add_argument("--keep", metavar="PATH", help="keep the encoded MP4 at PATH")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def _cpu_s(who: int = resource.RUSAGE_SELF) -> float:
    """User + system CPU time [s] of this process (all threads) or of its finished children."""
    usage = resource.getrusage(who)
    return usage.ru_utime + usage.ru_stime


_WARMUP = 5  # frames rendered before timing starts, in both measurements
_STEPS_PER_FRAME = 17  # 2 ms physics steps between frames at 30 fps (~1/30 s of simulated time)


def trial_scene(seed: int = 0):
    """(scene, physics) of a trial's start: sitrobot.world's scene, reset from `seed`."""
    import numpy as np

    from sitrobot.world.scene import build_scene

    scene = build_scene()
    physics = scene.physics()
    seed_bits = np.random.SeedSequence(seed).generate_state(1)[0]
    scene.reset(physics, np.random.RandomState(seed_bits))
    return scene, physics


def drive(scene, physics) -> None:
    """Both robots drive forward on gently swinging curves, so every frame differs."""
    import math

    t = float(physics.data.time)
    for k, robot in enumerate(scene.robots.values()):
        robot.drive(physics, 0.5, 0.4 * math.sin(0.6 * t + k))


def run(args: argparse.Namespace) -> int:
    from sitrobot.errors import UsageError
    from sitrobot.render.cameras import CameraView, check_size
    from sitrobot.render.gl import rendering_errors
    from sitrobot.render.overlay import Overlay
    from sitrobot.render.video import VideoRecorder

    check_size(args.width, args.height)
    if args.frames < 10:
        raise UsageError(f"--frames must be at least 10, got {args.frames}")
    hud = {"condition": "dependent", "V, H": "4, 4", "alpha_R, beta": "0.50, 0.00", "area": "(bench)",
           "transformation": "max_joint", "robot": "rescue / grasping", "operator": "rescue / driving",
           "outcomes": "robot 12, operator 9"}

    with rendering_errors():
        scene, physics = trial_scene(seed=0)
        view = CameraView(physics, args.camera, args.width, args.height, args.quality)
        overlay = Overlay(args.height)
        for _ in range(_WARMUP):  # context creation, first-frame work
            overlay.draw(view.render().copy(), hud)
        render_time = render_cpu = 0.0
        for _ in range(args.frames):
            drive(scene, physics)
            for _ in range(_STEPS_PER_FRAME):
                physics.step()
            start, cpu = time.perf_counter(), _cpu_s()
            overlay.draw(view.render().copy(), hud)
            render_time += time.perf_counter() - start
            render_cpu += _cpu_s() - cpu
        view.close()

        # The same scene goes on driving for the second measurement (building it again costs ~1 s).
        folder = tempfile.mkdtemp(prefix="sitrobot-bench-")
        path = Path(args.keep) if args.keep else Path(folder) / "bench.mp4"
        recorder = VideoRecorder(path, fps=args.fps, width=args.width, height=args.height,
                                 camera=args.camera, quality=args.quality)
        encode_time = encode_cpu = 0.0
        encoder_cpu = _cpu_s(resource.RUSAGE_CHILDREN)
        dt = 1.0 / args.fps
        total = args.frames + _WARMUP
        while recorder.frames < total:
            drive(scene, physics)
            target = physics.data.time + dt
            while physics.data.time < target - 1e-9:
                physics.step()
            start, cpu = time.perf_counter(), _cpu_s()
            recorder.capture(physics, hud)
            if recorder.frames > _WARMUP:  # the first frames pay for context and encoder start-up
                encode_time += time.perf_counter() - start
                encode_cpu += _cpu_s() - cpu
        start, cpu = time.perf_counter(), _cpu_s()
        recorder.close()  # the encoder's flush of its last frames counts
        encode_time += time.perf_counter() - start
        encode_cpu += _cpu_s() - cpu
        encoder_cpu = _cpu_s(resource.RUSAGE_CHILDREN) - encoder_cpu  # ffmpeg, all its frames
    size = path.stat().st_size
    if not args.keep:
        path.unlink()
        os.rmdir(folder)

    figures = {
        "width": args.width, "height": args.height, "quality": args.quality, "camera": args.camera,
        "frames": args.frames,
        "fps_render": round(args.frames / render_time, 1),
        "fps_with_encoding": round((recorder.frames - _WARMUP) / encode_time, 1),
        # CPU time per frame (this process with Mesa's render threads; + ffmpeg): less sensitive to other
        # jobs than frames/s; an otherwise idle machine renders at most cpu_count * 1000 / ms frames/s.
        "cpu_ms_per_frame_render": round(1000 * render_cpu / args.frames, 1),
        "cpu_ms_per_frame_with_encoding": round(
            1000 * (encode_cpu / (recorder.frames - _WARMUP) + encoder_cpu / recorder.frames), 1),
        "mp4_bytes": size,
        "target_fps_with_encoding": 40.0,
        "load_average_1min": round(os.getloadavg()[0], 2),
        "cpu_count": os.cpu_count(),
    }
    if args.json:
        json.dump(figures, sys.stdout, indent=2)
        print()
    else:
        print(f"render {args.width}x{args.height} ({args.quality}, camera {args.camera}), "
              f"{args.frames} frames of the trial scene:")
        print(f"  fps_render         {figures['fps_render']:7.1f} frames/s (render + overlay)")
        print(f"  fps_with_encoding  {figures['fps_with_encoding']:7.1f} frames/s "
              f"(render + overlay + H.264 encode; target >= 40)")
        print(f"  CPU per frame      {figures['cpu_ms_per_frame_render']:7.1f} ms render, "
              f"{figures['cpu_ms_per_frame_with_encoding']:.1f} ms with encoding (all threads + ffmpeg)")
        print(f"  MP4 size           {size / 1024:7.1f} kB for {recorder.duration_s:.1f} s of video")
        print(f"  load average {figures['load_average_1min']} on {figures['cpu_count']} CPUs")
    return 0
