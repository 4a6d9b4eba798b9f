"""Where the MJCF models live: the repository's `models/` folder (see models/*/README.md)."""

from __future__ import annotations

from pathlib import Path

from sitrobot.errors import SitrobotError

MODELS_DIR = Path(__file__).resolve().parents[2] / "models"


def model_path(folder: str, file: str) -> Path:
    """The path of `models/<folder>/<file>`; SitrobotError if it is missing (e.g. a non-editable install)."""
    path = MODELS_DIR / folder / file
    if not path.is_file():
        raise SitrobotError(f"MJCF model not found: {path} (sitrobot needs its repository's models/ folder)")
    return path
