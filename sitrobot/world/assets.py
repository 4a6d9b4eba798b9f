"""Where the world's MJCF models live: sitrobot's package data (see sitrobot.resources, models/*/README.md).

The world's entities take their files from here; sitrobot.resources finds them the same way in a checkout
and in an installed wheel.
"""

from sitrobot.resources import model_path, models_dir

__all__ = ["model_path", "models_dir"]
