"""`FrameStreamer`: the scene rendered for the console's page, JPEG-encoded, handed to the server.

Frames come from `sitrobot.render.cameras.CameraView`, the dm_control rendering contexts every video of
sitrobot uses (one rendering path per process), rendered in the calling (simulation) thread, which is
the thread that owns the EGL context. Two cameras, switchable at any time: "overhead" (the arena's
camera) and "follow" (a chase camera behind the operator's robot). A view is made on first use and
kept while the physics stays the same. JPEG by Pillow (libjpeg-turbo): ~2 ms for 640x480.

The rate is set in WALL-clock time (`fps` frames per second at most), so what the person sees does not
depend on how fast the simulation runs; a capture that comes before the next frame is due renders
nothing.
"""

from __future__ import annotations

import io
import math
import time
from typing import Any

from sitrobot.console.messages import CAMERAS
from sitrobot.errors import UsageError
from sitrobot.render.cameras import check_size, quality_preset
from sitrobot.tasks.cleanup_rescue.domain import OPERATOR

DEFAULT_FPS = 15.0  # frames per wall second: smooth enough to drive by, half a core on llvmpipe
JPEG_QUALITY = 75  # ~25 kB per 640x480 frame of the arena


class FrameStreamer:
    """Renders frames of the current physics and publishes them as JPEG.

    server: anything with ``publish_frame(bytes)`` (a `ConsoleServer`). width, height: frame size
    [pixels]. fps: frames per wall-clock second at most (0: a frame at every capture). jpeg_quality:
    1..95. follow: the body the follow camera chases. quality: the rendering preset ("fast", "pretty").
    """

    def __init__(self, server: Any, width: int = 640, height: int = 480, fps: float = DEFAULT_FPS,
                 jpeg_quality: int = JPEG_QUALITY, follow: str = OPERATOR, quality: str = "fast"):
        check_size(width, height)
        if isinstance(fps, bool) or not isinstance(fps, int | float) or not (0 <= fps <= 120):
            raise UsageError(f"console fps must be a number in [0, 120] (0: every step), got {fps!r}")
        if isinstance(jpeg_quality, bool) or not isinstance(jpeg_quality, int) or not 1 <= jpeg_quality <= 95:
            raise UsageError(f"JPEG quality must be a whole number in 1..95, got {jpeg_quality!r}")
        self.server = server
        self.width, self.height = int(width), int(height)
        self.fps = float(fps)
        self.jpeg_quality = jpeg_quality
        self.quality = quality_preset(quality).name
        self._specs = {"overhead": "overhead", "follow": f"follow:{follow}"}
        self.camera = "overhead"
        self._views: dict[str, Any] = {}
        self._physics: Any = None
        self._next_due = -math.inf  # time.monotonic() of the next frame [s]
        self._dirty = True  # the camera changed since the last frame
        self.frames = 0
        self.render_s = 0.0  # [s] spent rendering, all frames
        self.encode_s = 0.0  # [s] spent JPEG-encoding, all frames
        self.bytes = 0
        self._buffer = io.BytesIO()

    def select(self, camera: str) -> bool:
        """Switch to "overhead" or "follow"; True if that changed the camera."""
        if camera not in CAMERAS:
            raise UsageError(f"unknown console camera {camera!r}; known: {', '.join(CAMERAS)}")
        changed = camera != self.camera
        self.camera = camera
        self._dirty = self._dirty or changed
        return changed

    def capture(self, physics: Any, force: bool = False, only_if_changed: bool = False) -> bool:
        """Render and publish a frame if one is due (or `force`); True if one was published.

        only_if_changed: render only when nothing has been shown of this physics and camera yet (a
        scene that stands still, e.g. while the person decides, needs no new frames)."""
        if physics is not self._physics:
            self._close_views()
            self._physics = physics
            self._dirty = True
        now = time.monotonic()
        if only_if_changed and not self._dirty and not force:
            return False
        if not force and not self._dirty and now < self._next_due:
            return False
        self._publish(physics)
        if self.fps:  # keep the cadence (captures come at the control rate, not at fps); after a pause
            period = 1.0 / self.fps  # start afresh rather than burst
            self._next_due = max(self._next_due, now - period) + period
        self._dirty = False
        return True

    def render(self, physics: Any):
        """The current camera's frame of `physics`: (height, width, 3) uint8 (reused between calls)."""
        from sitrobot.render.cameras import CameraView
        from sitrobot.render.gl import rendering_errors

        with rendering_errors():
            view = self._views.get(self.camera)
            if view is None:
                view = CameraView(physics, self._specs[self.camera], self.width, self.height, self.quality)
                self._views[self.camera] = view
            return view.render()

    def encode(self, frame) -> bytes:
        """`frame` as JPEG bytes."""
        from PIL import Image

        buffer = self._buffer
        buffer.seek(0)
        buffer.truncate()
        Image.fromarray(frame).save(buffer, "JPEG", quality=self.jpeg_quality)
        return buffer.getvalue()

    def _publish(self, physics: Any) -> None:
        start = time.perf_counter()
        frame = self.render(physics)
        rendered = time.perf_counter()
        jpeg = self.encode(frame)
        self.render_s += rendered - start
        self.encode_s += time.perf_counter() - rendered
        self.frames += 1
        self.bytes += len(jpeg)
        self.server.publish_frame(jpeg)

    def _close_views(self) -> None:
        for view in self._views.values():
            view.close()
        self._views = {}

    def close(self) -> None:
        """Free the views' rendering contexts."""
        self._close_views()
        self._physics = None

    def stats(self) -> dict[str, float]:
        """Frames published, mean render and encode times [ms] and mean frame size [kB]."""
        n = max(self.frames, 1)
        return {"frames": self.frames, "render_ms": 1000 * self.render_s / n,
                "encode_ms": 1000 * self.encode_s / n, "frame_kB": self.bytes / n / 1000}
