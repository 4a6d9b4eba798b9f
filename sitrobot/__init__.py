"""sitrobot: situation analysis for human-robot interaction (Wagner & Arkin), re-created in MuJoCo.

Sub-packages:
    sitrobot.situation   -- outcome matrices, Kelley & Thibaut deconstruction, interdependence space,
                            transformations and the decide() process (numpy only, no MuJoCo).
    sitrobot.experiments -- the paper's numerical experiments (Table 3, Figure 9, finer mappings).
    sitrobot.sim         -- MuJoCo / dm_control entities, behaviours, the cleanup-and-rescue task.
    sitrobot.render      -- off-screen rendering and MP4 video.
"""

import os as _os

# Off-screen rendering must be chosen before MuJoCo or dm_control is first imported; EGL works on
# GPUs and, through Mesa's software EGL, on CPU-only machines. A user's own choice wins.
_os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"
