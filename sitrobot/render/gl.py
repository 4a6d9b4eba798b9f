"""Off-screen OpenGL set-up and the one-line message when it is missing.

sitrobot renders through ONE path per process: dm_control's per-`Physics` rendering contexts
(`dm_control.mujoco.Camera` / `physics.render`). It never creates a `mujoco.Renderer`: closing one in a
process that also renders through dm_control terminates the shared EGL display, after which dm_control
silently returns garbage frames (measured, see docs/interfaces.md). Staying on dm_control's path keeps
sitrobot's videos compatible with anyone's dm_control task that renders pixels itself.

`MUJOCO_GL=egl` is set in `sitrobot/__init__.py` before MuJoCo or dm_control is imported (a user's own
value wins). With EGL, dm_control opens the EGL display when `dm_control.mujoco` is first IMPORTED, so a
machine without EGL fails there, with an ImportError, AttributeError or RuntimeError that depends on what
is missing. `rendering_failure(error)` recognises those and turns them into one line naming the system
packages; `sitrobot.cli.main` prints it (exit 2).

This module imports neither MuJoCo nor dm_control at import time.
"""

from __future__ import annotations

import os
import traceback
from collections.abc import Iterator
from contextlib import contextmanager

from sitrobot.errors import RenderingUnavailableError

# Debian / Ubuntu packages that give EGL without a GPU (Mesa's llvmpipe software rasteriser).
SYSTEM_PACKAGES = ("libegl1", "libgl1-mesa-dri")

# MUJOCO_GL values dm_control accepts for "no rendering at all".
_DISABLED = {"disable", "disabled", "off", "false", "0"}

# Source folders of the OpenGL stacks: an exception raised inside one of them is a rendering failure.
_GL_SOURCE_MARKERS = (
    f"{os.sep}OpenGL{os.sep}",
    f"dm_control{os.sep}_render{os.sep}",
    f"mujoco{os.sep}egl{os.sep}",
    f"mujoco{os.sep}osmesa{os.sep}",
    f"mujoco{os.sep}glfw{os.sep}",
    f"mujoco{os.sep}rendering{os.sep}",
)
# Messages of the same failures when they carry no useful traceback (e.g. re-raised elsewhere).
_GL_MESSAGE_MARKERS = ("EGL", "OpenGL", "MUJOCO_GL", "PYOPENGL_PLATFORM", "rendering backend")


def backend() -> str:
    """The OpenGL backend dm_control and MuJoCo will use: the value of MUJOCO_GL (lower case)."""
    return os.environ.get("MUJOCO_GL", "").strip().lower()


def unavailable_message(cause: str) -> str:
    """The one-line message shown when off-screen rendering cannot start; `cause` is the raw reason."""
    gl = backend() or "unset"
    cause = " ".join(str(cause).split()) or "unknown reason"
    install = " ".join(SYSTEM_PACKAGES)
    return (
        f"off-screen rendering is unavailable (MUJOCO_GL={gl}: {cause}); "
        f"on Debian/Ubuntu install the system packages {install} (apt-get install {install}), "
        "or run without video with MUJOCO_GL=disable"
    )


def _chain(error: BaseException) -> Iterator[BaseException]:
    seen: set[int] = set()
    while error is not None and id(error) not in seen:
        seen.add(id(error))
        yield error
        error = error.__cause__ or error.__context__  # type: ignore[assignment]


def rendering_failure(error: BaseException) -> str | None:
    """The one-line message if `error` is a failure of the OpenGL/EGL stack, else None.

    Recognised by where it was raised (PyOpenGL, dm_control's renderers, MuJoCo's GL contexts), by an
    ImportError/RuntimeError message naming EGL/OpenGL/MUJOCO_GL, or, for a RenderingUnavailableError,
    by its type.
    """
    if isinstance(error, RenderingUnavailableError):
        return str(error)
    for link in _chain(error):
        if not isinstance(link, ImportError | AttributeError | RuntimeError | OSError):
            continue
        frames = traceback.extract_tb(link.__traceback__)
        raised_in_gl = any(marker in frame.filename for frame in frames for marker in _GL_SOURCE_MARKERS)
        # A failure re-raised from a worker process has lost its frames but keeps its message.
        gl_message = isinstance(link, ImportError | RuntimeError) and any(
            marker in str(link) for marker in _GL_MESSAGE_MARKERS
        )
        if raised_in_gl or gl_message:
            return unavailable_message(_cause(link))
    return None


def _cause(error: BaseException) -> str:
    """A readable cause: PyOpenGL reports a missing libEGL as an attribute of None."""
    text = str(error)
    if isinstance(error, AttributeError) and "'NoneType' object has no attribute 'egl" in text:
        return "the EGL library libEGL.so.1 could not be loaded"
    if "Cannot initialize a headless EGL display" in text:
        return "no EGL device or driver answered (Cannot initialize a headless EGL display)"
    return f"{type(error).__name__}: {text}"


@contextmanager
def rendering_errors() -> Iterator[None]:
    """Turn any OpenGL/EGL failure raised inside the block into a RenderingUnavailableError."""
    try:
        yield
    except RenderingUnavailableError:
        raise
    except Exception as error:
        message = rendering_failure(error)
        if message is None:
            raise
        raise RenderingUnavailableError(message) from error


def require_rendering() -> None:
    """Check that off-screen rendering can start; raise RenderingUnavailableError (one line) if not.

    Imports dm_control's rendering backend, which opens the EGL display (~0.1 s the first time).
    """
    if backend() in _DISABLED:
        raise RenderingUnavailableError(
            f"rendering was requested but MUJOCO_GL={backend()} disables it; "
            "unset MUJOCO_GL or set MUJOCO_GL=egl"
        )
    with rendering_errors():
        from dm_control import _render

        if _render.BACKEND is None:
            raise RenderingUnavailableError(unavailable_message("no OpenGL backend could be imported"))
