"""sitrobot: situation analysis for human-robot interaction (Wagner & Arkin), re-created in MuJoCo.

Sub-packages:
    sitrobot.situation   -- outcome matrices, Kelley & Thibaut deconstruction, interdependence space,
                            transformations and the decide() process (numpy only, no MuJoCo).
    sitrobot.experiments -- the paper's numerical experiments (Table 3, Figure 9, finer mappings).
    sitrobot.world       -- composer entities: the robot, victims and hazards, the arena, the scene.
    sitrobot.skills      -- planning, navigation, arm IK and motion, grasps, state machines.
    sitrobot.adapters    -- a built scene's robots and props as views of MuJoCo's arrays.
    sitrobot.behaviours  -- the robots' behaviours (one robot's pick-carry, two robots' joint carry).
    sitrobot.tasks       -- composer tasks: the cleanup-and-rescue interaction and its trial runner.
    sitrobot.bench       -- benchmark harnesses (lift, drive, grasp-and-carry, task overhead).
    sitrobot.render      -- off-screen rendering and MP4 video.
    sitrobot.plugin      -- situation analysis as a dm_control / Gymnasium / PettingZoo plug-in.
"""

from sitrobot.render import backend as _backend
from sitrobot.render import gl as _gl

# With MUJOCO_GL unset, render off-screen through EGL (GPUs and, through Mesa's software EGL, CPU-only
# machines), opened on the first render so that simulating alone never needs libEGL. A user's own
# MUJOCO_GL wins. See sitrobot/render/backend.py.
_backend.install(_gl.failure_message)


def __getattr__(name: str) -> str:
    """`sitrobot.__version__`: the installed distribution's version, whose one source is pyproject.toml
    (read when first asked, so that importing sitrobot does not scan the installed distributions)."""
    if name != "__version__":
        raise AttributeError(f"module 'sitrobot' has no attribute {name!r}")
    from importlib import metadata

    try:
        version = metadata.version("sitrobot")
    except metadata.PackageNotFoundError:  # the package folder on sys.path, never installed
        version = "0+unknown"
    globals()["__version__"] = version
    return version
