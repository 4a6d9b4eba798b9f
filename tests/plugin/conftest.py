"""Import sitrobot before the test modules import dm_control, so MUJOCO_GL=egl is chosen first."""

import sitrobot  # noqa: F401
