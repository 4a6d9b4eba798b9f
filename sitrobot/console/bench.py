"""The console's stream, measured end to end: `sitrobot bench console`.

A real trial runs with the "web" operator and a `ConsoleClient` at the WebSocket deciding for the
person, so every frame goes the whole way: the simulation's EGL render (sitrobot.render.cameras), JPEG,
the aiohttp server's thread, the socket, the client. The figure is frames per second RECEIVED by the
client from the moment the robots start to move to the end of the trial, at 640x480:

    paced       real time (speed 1) at the console's frame rate (`fps`): what a person sees
    capacity    unpaced, a frame after every control step: how many frames/s this machine can make
                while it simulates
"""

from __future__ import annotations

import io
import time
from typing import Any


def stream_run(fps: float, speed: float, seconds: float, victims: int = 3, hazards: int = 3, seed: int = 0,
               width: int = 640, height: int = 480) -> dict[str, Any]:
    """One trial of `seconds` simulated seconds streamed to a client; its figures."""
    import numpy as np

    from sitrobot.console.client import ConsoleClient
    from sitrobot.console.session import Console
    from sitrobot.tasks.cleanup_rescue.trial import run_trial
    from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

    config = TrialConfig(condition="independent", strategy="situation", operator="web",
                         victims=(victims, victims), hazards=(hazards, hazards), time_limit_s=seconds)
    with Console(port=0, timeout_s=30.0, speed=speed, fps=fps, width=width, height=height,
                 announce=io.StringIO()) as console:
        client = ConsoleClient(console.url, answer={"decide": "rescue"}).start()
        client.wait_for(lambda c: c.role is not None)
        operator = console.operator("web", "bench")
        result = run_trial(config, np.random.SeedSequence(seed), operator=operator)
        end = time.monotonic()
        client.wait_for(lambda c: c.frames >= console.streamer.frames, 2.0)
        client.close()
        stats = console.streamer.stats()
    start = operator.started_s or end
    wall = max(end - start, 1e-9)
    received = [t for t in client.frame_times if start <= t <= end + 0.5]
    return {
        "fps_target": fps, "speed": speed, "sim_s": float(result["sim_time_s"]), "wall_s": round(wall, 3),
        "sim_over_wall": round(float(result["sim_time_s"]) / wall, 3),
        "frames_per_s": round(len(received) / wall, 2),
        "frames_received": len(received), "frames_published": stats["frames"],
        "render_ms": round(stats["render_ms"], 2), "encode_ms": round(stats["encode_ms"], 2),
        "frame_kB": round(stats["frame_kB"], 1), "decided_by": result["operator_console"]["decided_by"],
    }


def bench_console(seconds: float = 8.0, fps: float = 15.0, victims: int = 3, hazards: int = 3,
                  seed: int = 0) -> dict[str, Any]:
    """Both runs (paced and capacity) and the headline figure, frames/s of the paced stream."""
    paced = stream_run(fps, 1.0, seconds, victims, hazards, seed)
    capacity = stream_run(0.0, 0.0, seconds, victims, hazards, seed)
    return {"width": 640, "height": 480, "victims": victims, "hazards": hazards,
            "frames_per_s": paced["frames_per_s"], "capacity_frames_per_s": capacity["frames_per_s"],
            "paced": paced, "capacity": capacity}


def format_figures(figures: dict[str, Any]) -> str:
    """The figures for people."""
    paced, capacity = figures["paced"], figures["capacity"]
    return "\n".join([
        f"console stream, {figures['width']}x{figures['height']} JPEG over a WebSocket, trial scene with "
        f"{figures['victims']} victims and {figures['hazards']} hazards:",
        f"  real time, {paced['fps_target']:g} fps asked: {paced['frames_per_s']:.1f} frames/s received "
        f"(simulation at {paced['sim_over_wall']:.2f}x real time)",
        f"  unpaced, a frame every control step: {capacity['frames_per_s']:.1f} frames/s received "
        f"(simulation at {capacity['sim_over_wall']:.2f}x real time)",
        f"  per frame: render {paced['render_ms']:.1f} ms, JPEG {paced['encode_ms']:.1f} ms, "
        f"{paced['frame_kB']:.1f} kB",
    ])
