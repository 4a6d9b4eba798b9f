"""Cameras (overhead, follow, any named model camera) and the fast / pretty quality presets.

A `CameraView` renders RGB frames of a dm_control `Physics` through dm_control's rendering machinery
(the one rendering path of sitrobot, see sitrobot.render.gl), with GL and MuJoCo contexts of its own made
for its quality preset, so the physics' own contexts (and anything a task's camera observables see) are
never changed by recording a video. Camera specifications:

    "overhead"      the model's camera named "overhead" (or ".../overhead"); if the model has none, a free
                    camera looking straight down on the model's centre from a height set by its extent
    "follow"        a chase camera behind the robot (the top-level free body with the most bodies below
                    it: the first robot of sitrobot's scene), 3 m away, 30 degrees down, turning
                    smoothly with the robot's heading
    "follow:BODY"   the same, following the body named BODY (or "BODY/", a composer attachment, or
                    ".../BODY"), e.g. follow:operator
    NAME            the model camera NAME (or ".../NAME"); an unknown name lists the model's cameras

Quality presets (MuJoCo's default shadows and 4x multisampling render ~7x slower on a CPU, through
Mesa's software EGL):

    fast    shadows and reflections off, no multisampling (offsamples 0), coarse curved primitives
            (12 slices x 6 stacks, 1 quad per box face): a trial scene is bound by its props' triangle
            count on llvmpipe, and at 640x480 overhead the coarse primitives are indistinguishable
    pretty  shadows and reflections on, 4x multisampling, 2048 shadow map, MuJoCo's default 28 x 16
            primitives with 4 quads per face
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from sitrobot.errors import UsageError


@dataclass(frozen=True)
class Quality:
    """A rendering quality preset.

    shadows / reflections: MuJoCo render flags. The rest is read when the rendering context is
    created: offsamples (multisampling of the off-screen buffer), shadowsize (shadow map size
    [texels]), numslices / numstacks / numquads (tessellation of spheres, capsules and cylinders, and
    of box faces).
    """

    name: str
    shadows: bool
    reflections: bool
    offsamples: int
    shadowsize: int
    numslices: int
    numstacks: int
    numquads: int

    def context_settings(self) -> dict[str, int]:
        """The model `vis.quality` fields this preset sets before a rendering context is made."""
        return {"offsamples": self.offsamples, "shadowsize": self.shadowsize, "numslices": self.numslices,
                "numstacks": self.numstacks, "numquads": self.numquads}


QUALITIES: dict[str, Quality] = {
    "fast": Quality("fast", shadows=False, reflections=False, offsamples=0, shadowsize=1024,
                    numslices=12, numstacks=6, numquads=1),
    "pretty": Quality("pretty", shadows=True, reflections=True, offsamples=4, shadowsize=2048,
                      numslices=28, numstacks=16, numquads=4),
}

CAMERA_KINDS = ("overhead", "follow")
FOLLOW_DISTANCE_M = 3.0  # the follow camera's distance from the tracked body (less in small models)
FOLLOW_ELEVATION_DEG = -30.0  # looking down at the body from behind it
FOLLOW_SMOOTHING = 0.15  # fraction of a heading change the follow camera turns per frame


def quality_preset(name: str) -> Quality:
    """The preset called `name`; UsageError listing the presets otherwise."""
    try:
        return QUALITIES[name]
    except KeyError:
        raise UsageError(f"unknown quality {name!r}; known: {', '.join(QUALITIES)}") from None


def check_size(width: int, height: int) -> None:
    """Refuse frame sizes H.264/yuv420p cannot encode (odd) or that make no sense."""
    for label, value in (("width", width), ("height", height)):
        if not isinstance(value, int | np.integer) or value < 16 or value > 4096:
            raise UsageError(f"video {label} must be an integer between 16 and 4096 pixels, got {value!r}")
        if value % 2:
            raise UsageError(f"video {label} must be even (H.264 with yuv420p), got {value}")


class _RenderTarget:
    """What dm_control's Camera needs of a Physics (model, data, contexts), with a view's own contexts.

    Rendering contexts of its own let a view use its preset's multisampling and tessellation without
    touching the physics' contexts, which the task's camera observables may be using: a video never
    changes what a camera-perceiving robot sees.
    """

    def __init__(self, physics: Any, contexts: Any) -> None:
        self._physics = physics
        self.contexts = contexts

    @property
    def model(self) -> Any:
        return self._physics.model

    @property
    def data(self) -> Any:
        return self._physics.data


def make_contexts(physics: Any, width: int, height: int, quality: Quality) -> Any:
    """New dm_control rendering contexts (GL + MuJoCo) for `physics`'s model in `quality`.

    MuJoCo reads the buffer size, multisampling and tessellation from the model's visual options when a
    context is made; they are set for the preset only while it is made and then restored. The buffer
    size stays raised to at least width x height (dm_control's Camera checks the model's values; a larger
    buffer changes no picture).
    """
    from dm_control import _render
    from dm_control.mujoco import engine, wrapper

    vis = physics.model.vis
    vis.global_.offwidth = max(int(vis.global_.offwidth), width)
    vis.global_.offheight = max(int(vis.global_.offheight), height)
    settings = quality.context_settings()
    saved = {key: int(getattr(vis.quality, key)) for key in settings}
    try:
        for key, value in settings.items():
            setattr(vis.quality, key, value)
        gl = _render.Renderer(max_width=int(vis.global_.offwidth), max_height=int(vis.global_.offheight))
        mjr = wrapper.MjrContext(physics.model, gl)
    finally:
        for key, value in saved.items():
            setattr(vis.quality, key, value)
    return engine.Contexts(gl=gl, mujoco=mjr)


def _names(physics: Any, kind: str, count: int) -> list[str]:
    return [physics.model.id2name(i, kind) or "" for i in range(count)]


def _find(names: list[str], wanted: str) -> int | None:
    """Index of `wanted` among `names`: exact, else 'wanted/' (a composer attachment), else a unique
    '.../wanted' suffix."""
    for exact in (wanted, wanted + "/"):
        if exact in names:
            return names.index(exact)
    suffix = [i for i, name in enumerate(names) if name.endswith("/" + wanted)]
    return suffix[0] if len(suffix) == 1 else None


def _follow_body(physics: Any, wanted: str | None) -> int:
    model = physics.model
    names = _names(physics, "body", model.nbody)
    if wanted:
        index = _find(names, wanted)
        if index is None:
            raise UsageError(
                f"camera follow: no body named {wanted!r}; bodies: {', '.join(n for n in names[1:] if n)}"
            )
        return index
    # The robot: the top-level free body with the most bodies below it (props have one or two).
    top = [i for i in range(1, model.nbody) if model.body_parentid[i] == 0]
    free = [i for i in top if any(model.jnt_type[j] == 0 for j in _body_joints(model, i))]
    if not free:
        raise UsageError("camera follow: the model has no free body to follow")
    subtree = {i: int(np.sum(model.body_rootid == i)) for i in free}
    return max(free, key=lambda i: (subtree[i], -i))


def _body_joints(model: Any, body: int) -> range:
    start = int(model.body_jntadr[body])
    return range(start, start + int(model.body_jntnum[body])) if start >= 0 else range(0)


class CameraView:
    """Renders frames of one camera of a dm_control `Physics` at a fixed size and quality.

    physics: a dm_control `Physics` (composer/mjcf physics included). camera: a specification (module
    docstring). width, height: frame size [pixels]. quality: "fast" or "pretty".
    """

    def __init__(self, physics: Any, camera: str = "overhead", width: int = 640, height: int = 480,
                 quality: str = "fast") -> None:
        from dm_control.mujoco import engine

        from sitrobot.render.gl import require_rendering

        check_size(width, height)
        require_rendering()  # before any context: a half-made one complains again when collected
        self.quality = quality_preset(quality)
        self.spec = camera
        self.width, self.height = int(width), int(height)
        self._physics = physics
        model = physics.model
        # Resolve the camera before making contexts, so a bad name costs nothing.
        camera_names = _names(physics, "camera", model.ncam)
        kind, _, argument = camera.partition(":")
        self._track: int | None = _follow_body(physics, argument or None) if kind == "follow" else None
        index = None if kind == "follow" else _find(camera_names, camera)
        if kind != "follow" and index is None and camera != "overhead":
            # dict.fromkeys: one mention per name, though the model's own camera may be called "overhead"
            known = dict.fromkeys([*CAMERA_KINDS, "follow:BODY", *(n for n in camera_names if n)])
            raise UsageError(f"unknown camera {camera!r}; known: {', '.join(known)}")
        self._flags = {"shadow": self.quality.shadows, "reflection": self.quality.reflections}
        self._contexts = make_contexts(physics, self.width, self.height, self.quality)
        target = _RenderTarget(physics, self._contexts)
        self._heading: float | None = None  # the follow camera's smoothed azimuth [deg]
        if self._track is not None:
            self._camera = engine.MovableCamera(target, self.height, self.width)
            self._distance = min(FOLLOW_DISTANCE_M, 0.9 * float(model.stat.extent))
        elif index is not None:
            self._camera = engine.Camera(target, self.height, self.width, camera_id=index)
        else:  # no overhead camera in the model: look straight down on its centre
            self._camera = engine.MovableCamera(target, self.height, self.width)
            height_above = 1.7 * float(model.stat.extent)
            self._camera.set_pose(np.array(model.stat.center), height_above, 90.0, -90.0)

    def render(self) -> np.ndarray:
        """The current frame: (height, width, 3) uint8 RGB, upright. The array is reused between calls."""
        if self._track is not None:
            self._chase()
        return self._camera.render(render_flag_overrides=self._flags)

    def _chase(self) -> None:
        """Point the follow camera at the tracked body from behind it, turning smoothly with it."""
        data = self._physics.data
        forward = np.array(data.xmat[self._track]).reshape(3, 3)[:, 0]  # the body's x axis
        heading = float(np.degrees(np.arctan2(forward[1], forward[0])))
        if self._heading is None:
            self._heading = heading
        else:  # exponential smoothing along the shorter way round, so turns do not whip the view
            turn = (heading - self._heading + 180.0) % 360.0 - 180.0
            self._heading += FOLLOW_SMOOTHING * turn
        lookat = np.array(data.xpos[self._track]) + np.array([0.0, 0.0, 0.3])
        self._camera.set_pose(lookat, self._distance, self._heading, FOLLOW_ELEVATION_DEG)

    def close(self) -> None:
        """Free the view's rendering contexts (the physics' own contexts are left alone)."""
        if self._contexts is not None:
            self._camera = None
            self._contexts.mujoco.free()
            self._contexts.gl.free()
            self._contexts = None
