"""Which OpenGL backend renders, and when it is opened.

Two cases, decided by the environment variable MUJOCO_GL when sitrobot is imported:

- **MUJOCO_GL unset (the default)**: sitrobot renders off-screen through EGL, and opens it on the first
  render, not before. dm_control would otherwise pick a backend when `dm_control._render` is imported
  (GLFW first, which needs a display), and with EGL it opens the EGL display at import, so a machine
  without libEGL could not even simulate. `install()` therefore lets `dm_control._render` import with no
  backend and then makes its `Renderer` factory open EGL on first use. dm_control creates every
  rendering context through that factory (`physics.render`, sitrobot's cameras), so the same holds
  whatever was imported first: when dm_control was imported before sitrobot, `install()` adopts its
  already-imported `_render` module the same way.
- **MUJOCO_GL set by the user**: dm_control and MuJoCo use that backend exactly as they document;
  sitrobot changes nothing.

This module imports neither MuJoCo nor dm_control; `install()` runs from `sitrobot/__init__.py`.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import os
import sys
from collections.abc import Callable, Sequence
from types import ModuleType
from typing import Any

from sitrobot.errors import RenderingUnavailableError

_RENDER_MODULE = "dm_control._render"

# The message of the first failure to open EGL; every later attempt gives the same one at once.
_egl_failure: str | None = None


def _plain_failure(error: BaseException) -> str:
    return f"off-screen rendering is unavailable (EGL: {type(error).__name__}: {error})"


# error -> the one-line message; `install` is given `sitrobot.render.gl.failure_message`, which asks
# the system for the cause (this module stays below gl: gl imports it, never the other way round).
_failure_message: Callable[[BaseException], str] = _plain_failure


def user_backend() -> str | None:
    """The backend the user chose through MUJOCO_GL (lower case), or None when it is unset or empty."""
    return os.environ.get("MUJOCO_GL", "").strip().lower() or None


def lazy_egl() -> bool:
    """True when sitrobot chooses the backend (MUJOCO_GL unset): EGL, opened on the first render."""
    return user_backend() is None


def open_egl() -> Any:
    """Import dm_control's EGL context class, which opens the EGL display; return the class.

    Raises RenderingUnavailableError (one line naming the cause and the system packages) when EGL cannot
    be opened on this machine.
    """
    global _egl_failure
    if _egl_failure is not None:
        raise RenderingUnavailableError(_egl_failure)
    try:
        from dm_control._render.pyopengl.egl_renderer import EGLContext
    except Exception as error:  # any failure to open EGL is one: which type depends on PyOpenGL's version
        _egl_failure = _failure_message(error)
        raise RenderingUnavailableError(_egl_failure) from error
    return EGLContext


def _egl_renderer(*args: Any, **kwargs: Any) -> Any:
    """dm_control's `_render.Renderer` factory under lazy EGL: opens EGL on first use."""
    return open_egl()(*args, **kwargs)


def _adopt(module: ModuleType) -> None:
    module.Renderer = _egl_renderer  # type: ignore[attr-defined]
    module.BACKEND = "egl"  # type: ignore[attr-defined]


class _RenderImportHook(importlib.abc.MetaPathFinder):
    """Imports `dm_control._render` with no backend, then adopts it (see the module docstring)."""

    def find_spec(self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
                  ) -> importlib.machinery.ModuleSpec | None:
        if fullname != _RENDER_MODULE:
            return None
        sys.meta_path.remove(self)
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None or spec.loader is None or not lazy_egl():
            return spec
        spec.loader.exec_module = _without_backend(spec.loader.exec_module)  # type: ignore[method-assign,assignment]
        return spec


def _without_backend(exec_module: Callable[[ModuleType], None]) -> Callable[[ModuleType], None]:
    def run(module: ModuleType) -> None:
        # dm_control reads MUJOCO_GL once, while its _render module runs; "disable" imports no backend.
        os.environ["MUJOCO_GL"] = "disable"
        try:
            exec_module(module)
        finally:
            os.environ.pop("MUJOCO_GL", None)
        _adopt(module)

    return run


def install(failure_message: Callable[[BaseException], str] | None = None) -> None:
    """Set up lazy EGL when MUJOCO_GL is unset (idempotent); does nothing when the user chose a backend.

    failure_message: turns a failure to open EGL into the one-line message (`sitrobot/__init__.py`
    gives `sitrobot.render.gl.failure_message`); None keeps the one given before."""
    global _failure_message
    if failure_message is not None:
        _failure_message = failure_message
    if not lazy_egl():
        return
    module = sys.modules.get(_RENDER_MODULE)
    if module is not None:
        _adopt(module)
    elif not any(isinstance(finder, _RenderImportHook) for finder in sys.meta_path):
        sys.meta_path.insert(0, _RenderImportHook())
