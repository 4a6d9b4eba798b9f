"""`sitrobot view`: MuJoCo's interactive viewer on the cleanup-and-rescue scene (needs a display)."""

from __future__ import annotations

import argparse
import os
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seed", type=int, default=0, help="seed of the object placement (default 0)")
    parser.add_argument("--victims", type=int, default=3, metavar="N", help="victims of each weight (3)")
    parser.add_argument("--hazards", type=int, default=3, metavar="N", help="hazards of each weight (3)")
    parser.add_argument("--json", action="store_true", help="print the scene's sizes as JSON and do not open")


def _has_display() -> bool:
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def run(args: argparse.Namespace) -> int:
    import json

    import numpy as np

    from sitrobot.errors import SitrobotError, UsageError
    from sitrobot.world.scene import build_scene

    if args.victims < 0 or args.hazards < 0:
        raise UsageError(f"--victims and --hazards must be >= 0, got {args.victims} and {args.hazards}")
    if args.seed < 0:
        raise UsageError(f"--seed must be a non-negative integer, got {args.seed}")
    objects = {"victim_light": args.victims, "victim_heavy": args.victims,
               "hazard_light": args.hazards, "hazard_heavy": args.hazards}
    # the spawner's area check before building: compiling thousands of props first took minutes
    from sitrobot.world.props import prop_geometry
    from sitrobot.world.spawner import sample_placements

    try:
        sample_placements([(prop_geometry(k).half_x_m, prop_geometry(k).half_y_m)
                           for k, n in objects.items() for _ in range(n)], np.random.RandomState(0))
    except SitrobotError as error:
        raise UsageError(f"--victims {args.victims} --hazards {args.hazards}: {error}") from None
    scene = build_scene(objects)
    physics = scene.physics()
    scene.reset(physics, np.random.RandomState(np.random.SeedSequence(args.seed).generate_state(1)[0]))
    if args.json:
        names = [p.mjcf_model.model for p in scene.props]
        sizes = {"nq": int(physics.model.nq), "nbody": int(physics.model.nbody)}
        print(json.dumps({**sizes, "robots": list(scene.robots), "objects": names}))
        return 0
    if not _has_display():
        raise SitrobotError("the viewer needs a display (an X11 or Wayland session): DISPLAY is not set here")
    import mujoco.viewer

    mujoco.viewer.launch(physics.model.ptr, physics.data.ptr)
    return 0
