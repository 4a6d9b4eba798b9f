"""sitrobot: situation analysis for human-robot interaction (Wagner & Arkin), re-created in MuJoCo.

Sub-packages:
    sitrobot.situation   -- outcome matrices, Kelley & Thibaut deconstruction, interdependence space,
                            transformations and the decide() process (numpy only, no MuJoCo).
    sitrobot.experiments -- the paper's numerical experiments (Table 3, Figure 9, finer mappings).
    sitrobot.sim         -- MuJoCo / dm_control entities, behaviours, the cleanup-and-rescue task.
    sitrobot.render      -- off-screen rendering and MP4 video.
"""

from sitrobot.render import backend as _backend

# With MUJOCO_GL unset, render off-screen through EGL (GPUs and, through Mesa's software EGL, CPU-only
# machines), opened on the first render so that simulating alone never needs libEGL. A user's own
# MUJOCO_GL wins. See sitrobot/render/backend.py.
_backend.install()

__version__ = "0.1.0"
