"""Without EGL, sitrobot says so in one line naming the system packages; MUJOCO_GL defaults to egl."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from sitrobot.errors import RenderingUnavailableError
from sitrobot.render.gl import rendering_errors, rendering_failure, unavailable_message

PACKAGES = "install the system packages libegl1 libgl1-mesa-dri"

# Make every attempt to load libEGL fail, as on a machine without the libegl1 package.
_NO_LIBEGL = """
import ctypes, os, sys
_load = ctypes.CDLL.__init__
def _refuse_egl(self, name, *args, **kwargs):
    if name and "EGL" in os.path.basename(str(name)):
        raise OSError(f"{name}: cannot open shared object file: No such file or directory")
    _load(self, name, *args, **kwargs)
ctypes.CDLL.__init__ = _refuse_egl
from sitrobot.cli import main
sys.exit(main(sys.argv[1:]))
"""


def run_cli(args: list[str], env: dict[str, str], code: str | None = None) -> subprocess.CompletedProcess:
    command = [sys.executable, "-c", code, *args] if code else [sys.executable, "-m", "sitrobot", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=120,
                          env={**os.environ, "MUJOCO_GL": "egl", **env})


def assert_one_line_rendering_error(result: subprocess.CompletedProcess, cause: str) -> None:
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("sitrobot bench: error: off-screen rendering is unavailable (MUJOCO_GL=egl: ")
    assert cause in lines[0] and PACKAGES in lines[0] and "MUJOCO_GL=disable" in lines[0]


def test_no_egl_driver_gives_one_line_naming_the_packages():
    # glvnd finds no vendor library: what a machine with libegl1 but no Mesa EGL driver does.
    no_vendor = {"__EGL_VENDOR_LIBRARY_FILENAMES": "/nonexistent.json"}
    result = run_cli(["bench", "render", "--frames", "10"], no_vendor)
    assert_one_line_rendering_error(result, "no EGL device or driver answered")


def test_no_libegl_gives_one_line_naming_the_packages():
    result = run_cli(["bench", "render", "--frames", "10"], {}, code=_NO_LIBEGL)
    assert_one_line_rendering_error(result, "the EGL library libEGL.so.1 could not be loaded")


def test_mujoco_gl_defaults_to_egl_and_a_users_choice_wins():
    code = "import os, sitrobot; print(os.environ['MUJOCO_GL'])"
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    default = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    chosen = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            env={**env, "MUJOCO_GL": "osmesa"})
    assert default.stdout.strip() == "egl" and chosen.stdout.strip() == "osmesa"


def test_video_with_rendering_disabled_is_refused(tmp_path, monkeypatch):
    from sitrobot.render.video import VideoRecorder

    monkeypatch.setenv("MUJOCO_GL", "disable")
    with pytest.raises(RenderingUnavailableError) as error:
        VideoRecorder(tmp_path / "x.mp4")
    assert str(error.value) == (
        "rendering was requested but MUJOCO_GL=disable disables it; unset MUJOCO_GL or set MUJOCO_GL=egl"
    )


def test_only_opengl_failures_are_recognised():
    assert rendering_failure(ValueError("bad value")) is None
    assert rendering_failure(ImportError("No module named 'numba'")) is None
    assert rendering_failure(RuntimeError("EGL failed to find a framebuffer configuration")) is not None
    with pytest.raises(ZeroDivisionError), rendering_errors():
        1 / 0  # noqa: B018
    with pytest.raises(RenderingUnavailableError), rendering_errors():
        raise ImportError("Cannot initialize a headless EGL display.")


def test_the_message_is_one_line_whatever_the_cause():
    message = unavailable_message("first line\n  second line")
    assert "\n" not in message and "first line second line" in message
