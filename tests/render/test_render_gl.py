"""Without EGL, sitrobot says so in one line naming the system packages, and only where it renders.

With MUJOCO_GL unset sitrobot renders through EGL opened on the first render (sitrobot.render.backend);
the machine without libEGL is simulated by refusing every ctypes load of a library named *EGL*, which is
how both PyOpenGL 3.1 and 4 load it.
"""

from __future__ import annotations

import json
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


NO_LIBEGL_CAUSE = "the EGL library libEGL.so.1 could not be loaded"


def _environment(env: dict[str, str]) -> dict[str, str]:
    base = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    return {**base, **env}


def run_cli(args: list[str], env: dict[str, str], code: str | None = None) -> subprocess.CompletedProcess:
    command = [sys.executable, "-c", code, *args] if code else [sys.executable, "-m", "sitrobot", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=300, env=_environment(env))


def run_python(code: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                          env=_environment(env or {}))


def assert_one_line_rendering_error(result: subprocess.CompletedProcess, cause: str, verb: str = "bench",
                                    label: str = "EGL") -> None:
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"sitrobot {verb}: error: off-screen rendering is unavailable ({label}: ")
    assert cause in lines[0] and PACKAGES in lines[0]


def test_no_egl_driver_gives_one_line_naming_the_packages():
    # glvnd finds no vendor library: what a machine with libegl1 but no Mesa EGL driver does.
    no_vendor = {"__EGL_VENDOR_LIBRARY_FILENAMES": "/nonexistent.json"}
    result = run_cli(["bench", "render", "--frames", "10"], no_vendor)
    assert_one_line_rendering_error(result, "no EGL device or driver answered")


def test_no_libegl_gives_one_line_naming_the_packages():
    result = run_cli(["bench", "render", "--frames", "10"], {}, code=_NO_LIBEGL)
    assert_one_line_rendering_error(result, NO_LIBEGL_CAUSE)


TRIAL = ["trial", "--condition", "dependent", "--strategy", "situation", "--victims", "1", "--hazards", "1",
         "--seed", "1", "--json", "--time-limit", "30"]


def test_a_trial_without_video_needs_no_libegl_and_one_with_video_says_why(tmp_path):
    plain = run_cli(TRIAL, {}, code=_NO_LIBEGL)
    assert plain.returncode == 0, plain.stderr
    result = json.loads(plain.stdout)
    assert result["condition"] == "dependent" and result["perceived"] == {"victims": 1, "hazards": 1}
    video = run_cli([*TRIAL, "--video", str(tmp_path / "x.mp4")], {}, code=_NO_LIBEGL)
    assert_one_line_rendering_error(video, NO_LIBEGL_CAUSE, verb="trial")
    assert not (tmp_path / "x.mp4").exists()


def test_analysis_and_its_benchmark_need_no_libegl():
    matrix = ["--robot", "[[1,2],[3,4]]", "--human", "[[4,3],[2,1]]"]
    analyze = run_cli(["analyze", *matrix], {}, code=_NO_LIBEGL)
    bench = run_cli(["bench", "analysis", "--json"], {}, code=_NO_LIBEGL)
    assert analyze.returncode == 0 and "alpha" in analyze.stdout, analyze.stderr
    assert bench.returncode == 0 and "batch_2x2_per_s" in bench.stdout, bench.stderr


def test_mujoco_gl_stays_unset_and_a_users_choice_is_left_alone():
    code = ("import os, sitrobot; from dm_control import _render; "
            "print(os.environ.get('MUJOCO_GL'), _render.BACKEND)")
    default = run_python(code)
    chosen = run_python(code, {"MUJOCO_GL": "disable"})
    assert default.stdout.split() == ["None", "egl"], default.stderr
    assert chosen.stdout.split() == ["disable", "off"], chosen.stderr


def test_rendering_works_when_dm_control_was_imported_first(tmp_path):
    # dm_control alone picks GLFW when MUJOCO_GL is unset, which needs a display this machine lacks.
    code = f"""
import numpy as np
from dm_control import suite
env = suite.load("cartpole", "balance")
env.reset()
from sitrobot.render.video import VideoRecorder
with VideoRecorder({str(tmp_path / "x.mp4")!r}, fps=20) as video:
    frames = 0
    for _ in range(60):
        env.step(np.zeros(1))
        frames += video.capture(env.physics, None)
print(frames)
"""
    result = run_python(code, {"DISPLAY": ""})
    assert result.returncode == 0, result.stderr
    assert int(result.stdout.split()[-1]) >= 5 and (tmp_path / "x.mp4").stat().st_size > 1000


def test_glfw_without_a_display_gives_one_line():
    result = run_cli(["bench", "render", "--frames", "10"], {"MUJOCO_GL": "glfw", "DISPLAY": ""})
    assert result.returncode == 2, result.stderr
    errors = [line for line in result.stderr.splitlines() if "error:" in line]
    assert errors == [line for line in result.stderr.splitlines() if line.startswith("sitrobot")]
    assert len(errors) == 1 and "GLFW needs a display" in errors[0] and "Traceback" not in result.stderr


def test_camera_perception_with_rendering_disabled_names_what_needs_it():
    args = ["trial", "--condition", "independent", "--strategy", "max_own", "--victims", "1",
            "--hazards", "1", "--seed", "1", "--perception", "camera"]
    result = run_cli(args, {"MUJOCO_GL": "disable"})
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert "camera perception needs off-screen rendering, but MUJOCO_GL=disable disables it" in result.stderr


def test_video_with_rendering_disabled_is_refused(tmp_path, monkeypatch):
    from sitrobot.render.video import VideoRecorder

    monkeypatch.setenv("MUJOCO_GL", "disable")
    with pytest.raises(RenderingUnavailableError) as error:
        VideoRecorder(tmp_path / "x.mp4")
    assert str(error.value) == (
        "rendering needs off-screen rendering, but MUJOCO_GL=disable disables it; "
        "unset MUJOCO_GL (sitrobot then renders through EGL) or set MUJOCO_GL=egl"
    )


def _raised_inside_pyopengl(tmp_path, source: str) -> BaseException:
    """An exception raised by code in a folder named OpenGL, as PyOpenGL's own modules raise it."""
    folder = tmp_path / "OpenGL"
    folder.mkdir()
    (folder / "platform_stub.py").write_text(f"def load():\n    {source}\n")
    namespace: dict = {}
    exec(compile((folder / "platform_stub.py").read_text(), str(folder / "platform_stub.py"), "exec"),
         namespace)
    try:
        namespace["load"]()
    except BaseException as error:  # noqa: BLE001 - the test inspects whatever was raised
        return error
    raise AssertionError("the stub did not raise")


@pytest.mark.parametrize("source", [
    # PyOpenGL 3.1.x: libEGL missing leaves its platform's library None.
    "None.eglGetError()",
    # PyOpenGL 4.x: an ImportError with its own wording.
    "raise ImportError('PyOpenGL found no EGL library to bind to on this platform')",
])
def test_both_pyopengl_failure_modes_are_recognised_by_the_cause(tmp_path, monkeypatch, source):
    from sitrobot.render import gl

    error = _raised_inside_pyopengl(tmp_path, source)
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    monkeypatch.setattr(gl, "egl_problem", lambda: NO_LIBEGL_CAUSE)
    assert gl.rendering_failure(error) == gl.unavailable_message(NO_LIBEGL_CAUSE)
    monkeypatch.setattr(gl, "egl_problem", lambda: "no EGL device or driver answered")
    assert "(EGL: no EGL device or driver answered)" in gl.rendering_failure(error)


def test_the_installed_pyopengl_without_libegl_is_recognised():
    code = _NO_LIBEGL.split("from sitrobot.cli")[0] + """
from sitrobot.render.gl import rendering_failure
try:
    from dm_control._render.pyopengl.egl_renderer import EGLContext
except BaseException as error:
    print(rendering_failure(error))
"""
    result = run_python(code)
    assert result.stdout.startswith("off-screen rendering is unavailable (EGL: " + NO_LIBEGL_CAUSE), result


def test_egl_answers_on_this_machine():
    from sitrobot.render.gl import egl_problem

    assert egl_problem() is None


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
