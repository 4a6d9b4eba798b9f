"""The one-line message when off-screen rendering cannot start, recognised by its cause.

sitrobot renders through ONE path per process: dm_control's per-`Physics` rendering contexts
(`dm_control.mujoco.Camera` / `physics.render`). It never creates a `mujoco.Renderer`: closing one in a
process that also renders through dm_control terminates the shared EGL display, after which dm_control
silently returns garbage frames (docs/interfaces.md). Staying on dm_control's path keeps sitrobot's
videos compatible with anyone's dm_control task that renders pixels itself.

Which backend renders and when it is opened is `sitrobot.render.backend`'s job: with MUJOCO_GL unset,
EGL, opened on the first render, so nothing that does not render needs libEGL. When rendering fails,
`describe_failure` finds the cause by asking the system itself (can libEGL.so.1 be loaded? does an EGL
device answer?), not by the wording of one PyOpenGL release: PyOpenGL 3.1 reports a missing libEGL as an
AttributeError on None, PyOpenGL 4 as an ImportError. `rendering_failure(error)` recognises a failure of
the OpenGL stack by where it was raised and turns it into one line naming the system packages;
`sitrobot.cli.main` prints it (exit 2).

This module imports neither MuJoCo nor dm_control at import time.
"""

from __future__ import annotations

import ctypes
import os
import traceback
from collections.abc import Iterator
from contextlib import contextmanager

from sitrobot.errors import RenderingUnavailableError
from sitrobot.render import backend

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


def backend_label() -> str:
    """How the message names the backend: `MUJOCO_GL=<value>`, or `EGL` when sitrobot chose it."""
    chosen = backend.user_backend()
    return f"MUJOCO_GL={chosen}" if chosen else "EGL"


def unavailable_message(cause: str) -> str:
    """The one-line message shown when off-screen rendering cannot start; `cause` is the reason."""
    label = backend_label()
    cause = " ".join(str(cause).split()) or "unknown reason"
    install = " ".join(SYSTEM_PACKAGES)
    return (
        f"off-screen rendering is unavailable ({label}: {cause}); "
        f"on Debian/Ubuntu install the system packages {install} (apt-get install {install}), "
        "or run without rendering (no video, state perception)"
    )


def failure_message(error: BaseException) -> str:
    """The one-line message for a failure to open the rendering backend: its cause asked of the system."""
    return unavailable_message(describe_failure(error))


def _chain(error: BaseException) -> Iterator[BaseException]:
    seen: set[int] = set()
    link: BaseException | None = error
    while link is not None and id(link) not in seen:
        seen.add(id(link))
        yield link
        link = link.__cause__ or link.__context__


def _is_mujoco_gl_error(error: BaseException) -> bool:
    # mujoco.FatalError when no GL context could be made current (e.g. GLFW without a display).
    return type(error).__module__.startswith("mujoco") and "OpenGL" in str(error)


def rendering_failure(error: BaseException) -> str | None:
    """The one-line message if `error` is a failure of the OpenGL/EGL stack, else None.

    Recognised by where it was raised (PyOpenGL, dm_control's renderers, MuJoCo's GL contexts), by an
    ImportError/RuntimeError message naming EGL/OpenGL/MUJOCO_GL (a failure re-raised from a worker
    process has lost its frames), by MuJoCo's fatal "OpenGL" error, or, for a RenderingUnavailableError,
    by its type. The cause in the message comes from `describe_failure`.
    """
    for link in _chain(error):
        if isinstance(link, RenderingUnavailableError):
            return str(link)
    for link in _chain(error):
        if _is_mujoco_gl_error(link):
            return unavailable_message(describe_failure(link))
        if not isinstance(link, ImportError | AttributeError | RuntimeError | OSError):
            continue
        frames = traceback.extract_tb(link.__traceback__)
        raised_in_gl = any(marker in frame.filename for frame in frames for marker in _GL_SOURCE_MARKERS)
        gl_message = isinstance(link, ImportError | RuntimeError) and any(
            marker in str(link) for marker in _GL_MESSAGE_MARKERS
        )
        if raised_in_gl or gl_message:
            return unavailable_message(describe_failure(link))
    return None


def describe_failure(error: BaseException) -> str:
    """The cause of a rendering failure, found by asking the system rather than reading `error`'s text.

    EGL (the default): libEGL.so.1 cannot be loaded -> "the EGL library libEGL.so.1 could not be
    loaded"; it loads but no EGL device or display initialises -> "no EGL device or driver answered".
    GLFW without a display -> says that GLFW needs one. Otherwise the error's own type and text.
    """
    chosen = backend.user_backend()
    if chosen in (None, "egl"):
        problem = egl_problem()
        if problem is not None:
            return problem
    if chosen == "glfw" and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "GLFW needs a display and DISPLAY is not set; unset MUJOCO_GL to render off-screen through EGL"
    return f"{type(error).__name__}: {error}"


# EGL constants (Khronos EGL 1.5 and EGL_EXT_platform_device).
_EGL_PLATFORM_DEVICE_EXT = 0x313F


def egl_problem() -> str | None:
    """What keeps EGL from opening on this machine, or None when an EGL display initialises.

    Loads libEGL.so.1 with ctypes and tries what dm_control does: each EGL device through
    EGL_EXT_platform_device, then the default display. Takes a few milliseconds.
    """
    try:
        egl = ctypes.CDLL("libEGL.so.1")
    except OSError:
        return "the EGL library libEGL.so.1 could not be loaded"
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    egl.eglGetDisplay.restype = ctypes.c_void_p
    egl.eglGetDisplay.argtypes = [ctypes.c_void_p]
    egl.eglInitialize.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    displays = list(_device_displays(egl)) + [egl.eglGetDisplay(None)]
    for display in displays:
        # Never eglTerminate: a display is one per process, and dm_control may be rendering on it.
        if display and egl.eglInitialize(display, None, None):
            return None
    return "no EGL device or driver answered"


def _device_displays(egl: ctypes.CDLL) -> Iterator[int]:
    query_address = egl.eglGetProcAddress(b"eglQueryDevicesEXT")
    platform_address = egl.eglGetProcAddress(b"eglGetPlatformDisplayEXT")
    if not query_address or not platform_address:
        return
    query = ctypes.CFUNCTYPE(ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p),
                             ctypes.POINTER(ctypes.c_int))(query_address)
    get_display = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_uint, ctypes.c_void_p,
                                   ctypes.c_void_p)(platform_address)
    devices = (ctypes.c_void_p * 8)()
    count = ctypes.c_int(0)
    if not query(8, devices, ctypes.byref(count)):
        return
    for device in devices[: count.value]:
        yield get_display(_EGL_PLATFORM_DEVICE_EXT, device, None)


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


def require_rendering(purpose: str = "rendering") -> None:
    """Check that off-screen rendering can start; raise RenderingUnavailableError (one line) if not.

    purpose: what needs it, for the message when MUJOCO_GL disables rendering (e.g. "camera
    perception"). Opens the backend (~0.1 s the first time for EGL).
    """
    chosen = backend.user_backend()
    if chosen in _DISABLED:
        raise RenderingUnavailableError(
            f"{purpose} needs off-screen rendering, but MUJOCO_GL={chosen} disables it; "
            "unset MUJOCO_GL (sitrobot then renders through EGL) or set MUJOCO_GL=egl"
        )
    if chosen is None:
        backend.install()
        backend.open_egl()
        return
    if chosen == "glfw" and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise RenderingUnavailableError(unavailable_message(describe_failure(RuntimeError("no display"))))
    with rendering_errors():
        from dm_control import _render

        if _render.BACKEND is None:
            raise RenderingUnavailableError(unavailable_message("no OpenGL backend could be imported"))
