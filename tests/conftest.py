"""Import sitrobot before any test module imports dm_control, so MUJOCO_GL=egl is chosen first."""

import sitrobot  # noqa: F401
