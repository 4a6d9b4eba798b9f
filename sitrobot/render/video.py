"""MP4 video of an episode, streamed to the encoder frame by frame.

`VideoRecorder` is called once per control step (`capture(physics, overlay)`) and emits one frame per
1/fps of SIMULATED time: frame k shows the state at the first capture whose simulated time is at least
t0 + k/fps (t0: the first capture's time), so a capture that covers several frame periods repeats its
frame and a video of an episode that lasted T seconds has floor(T * fps) + 1 frames whatever the
control rate. Frames go to ffmpeg (imageio-ffmpeg's bundled binary, `sitrobot.render.encoder`) through
a pipe as they are rendered: H.264 (libx264), yuv420p (plays in browsers), CRF 23, `+faststart`. A
feeder thread writes to the pipe while the next frame renders; at most FEED_DEPTH frames wait for it,
never the episode.

A video that cannot be written (a full disk, a read-only folder, a path that is a folder, an encoder that
dies) never stops the episode: the recorder stops rendering, removes its temporary file and keeps the
`VideoError` ("cannot write PATH: CAUSE"), which `close` raises once the episode is over;
`finish_video(recorder, result)` puts it in the episode's result as "video_error" instead. No file is ever
left under the video's name unless it is complete (see sitrobot.render.encoder).
"""

from __future__ import annotations

import math
import queue
import threading
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.errors import SitrobotError, UsageError
from sitrobot.render.cameras import check_size, quality_preset
from sitrobot.render.encoder import CRF, PRESET, Encoder, VideoError, encoder_executable
from sitrobot.render.gl import rendering_errors, require_rendering

__all__ = ["CRF", "FEED_DEPTH", "PRESET", "FrameClock", "VideoError", "VideoRecorder", "episode_video_path",
           "finish_video", "trial_video_name"]

FEED_DEPTH = 3  # frames queued for ffmpeg at most (memory bound: 3 x 0.9 MB at 640x480)
_EPS = 1e-9  # slack for float simulated times that land exactly on a frame boundary [s]


def episode_video_path(folder: str | Path, prefix: str, k: int) -> Path:
    """`folder/{prefix}-episode-{k}.mp4` (Gymnasium RecordVideo naming)."""
    return Path(folder) / f"{prefix}-episode-{k}.mp4"


def trial_video_name(condition: str, strategy: str, k: int) -> str:
    """`{condition}-{strategy}-trial-{k}.mp4`, the name of trial k's video in an experiment's folder."""
    return f"{condition}-{strategy}-trial-{k}.mp4"


class _FeedThread:
    """Feeds frames to the encoder from a thread, so rendering frame k+1 overlaps writing frame k.

    A fixed pool of `depth` frame buffers bounds memory: `put` waits for a free buffer when ffmpeg is
    `depth` frames behind. A VideoError in the thread (ffmpeg failed) is raised by the next `put` or by
    `close`; the frames still queued are then dropped.
    """

    def __init__(self, encoder: Encoder, shape: tuple[int, ...], depth: int = FEED_DEPTH) -> None:
        self.encoder = encoder
        self._free: queue.Queue[np.ndarray] = queue.Queue()
        for _ in range(depth):
            self._free.put(np.empty(shape, np.uint8))
        self._todo: queue.Queue[tuple[np.ndarray, int] | None] = queue.Queue()
        self._error: VideoError | None = None
        self._thread = threading.Thread(target=self._run, name="sitrobot-video-feed", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while (item := self._todo.get()) is not None:
            buffer, copies = item
            try:
                if self._error is None:
                    for _ in range(copies):
                        self.encoder.send(buffer)
            except VideoError as error:  # handed to the recording thread
                self._error = error
            except Exception as error:  # not ffmpeg's fault: still one line, and nothing left behind
                self.encoder.abort()
                self._error = VideoError(self.encoder.path, f"the video feed failed: {type(error).__name__}: "
                                                            f"{error}")
            finally:
                self._free.put(buffer)

    def _raise(self) -> None:
        if self._error is not None:
            raise self._error

    def put(self, frame: np.ndarray, copies: int) -> None:
        """Queue `frame` (copied) to be written `copies` times."""
        self._raise()
        buffer = self._free.get()
        np.copyto(buffer, frame)
        self._todo.put((buffer, copies))

    def _join(self) -> None:
        self._todo.put(None)
        self._thread.join()

    def close(self) -> None:
        """Write what is queued, then let ffmpeg finish the file and give it its name."""
        self._join()
        self._raise()
        self.encoder.finish()

    def stop(self) -> None:
        """End the thread after a failure (the encoder has already cleaned up)."""
        self._join()

    def abort(self) -> None:
        """Kill ffmpeg first (a write blocked on its pipe fails at once), then end the thread."""
        self.encoder.kill()
        self._join()
        self.encoder.abort()


class FrameClock:
    """Which frames fall due as simulated time advances: one per 1/fps seconds [s].

    Frame k of a segment is due at the first `advance(time)` with time >= t0 + k/fps, t0 being the
    segment's first time. Time running backwards (an episode reset) starts a new segment, whose first
    call emits a frame at once. `frames` counts every frame emitted so far.
    """

    def __init__(self, fps: float) -> None:
        self.fps = float(fps)
        self.frames = 0
        self._t0: float | None = None
        self._segment_start = 0
        self._last = -math.inf

    def advance(self, time: float) -> int:
        """Move the clock to simulated `time` [s]; return how many frames are due now (0, 1 or more)."""
        if self._t0 is None or time < self._last:
            self._t0, self._segment_start = time, self.frames
        self._last = time
        target = self._segment_start + math.floor((time - self._t0) * self.fps + _EPS) + 1
        due = max(0, target - self.frames)
        self.frames += due
        return due


class VideoRecorder:
    """Streams an episode to an MP4 file; a context manager.

    path: the .mp4 file to write (folders are created). fps: frames per second of simulated time.
    width, height: frame size [pixels], even. camera: see sitrobot.render.cameras ("overhead",
    "follow", "follow:BODY" or a model camera name). quality: "fast" or "pretty".
    Bad settings and a missing encoder are refused here, before any episode runs. `error`: the
    VideoError of a video that could not be written (None while all is well).
    """

    def __init__(self, path: str | Path, fps: float = 30, width: int = 640, height: int = 480,
                 camera: str = "overhead", quality: str = "fast") -> None:
        self.path = Path(path)
        if self.path.suffix.lower() != ".mp4":
            raise UsageError(f"video path must end in .mp4, got {str(path)!r}")
        if not (isinstance(fps, int | float) and math.isfinite(fps) and 1 <= fps <= 240):
            raise UsageError(f"video fps must be a number between 1 and 240, got {fps!r}")
        check_size(width, height)
        self.fps = float(fps)
        self.width, self.height = int(width), int(height)
        self.camera = camera
        self.quality = quality_preset(quality).name
        self.frames = 0  # frames written so far
        self.error: VideoError | None = None
        self._clock = FrameClock(self.fps)
        self._view: Any = None
        self._physics: Any = None
        self._overlay: Any = None
        self._writer: _FeedThread | None = None
        self._frame = np.empty((self.height, self.width, 3), np.uint8)
        self._closed = False
        require_rendering()
        self._executable = encoder_executable(self.path)

    # -- context manager ---------------------------------------------------------------------------
    def __enter__(self) -> VideoRecorder:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, *exc_info: object) -> None:
        if exc_type is None:
            self.close()
        elif issubclass(exc_type, Exception):
            # the episode failed: its video so far is still a whole file worth keeping
            try:
                self.close()
            except SitrobotError:  # noqa: S110 - the error already on its way out is the one to report
                pass
        else:  # interrupted (Ctrl-C, SIGTERM): stop at once, leave no file
            self.abort()

    # -- recording ----------------------------------------------------------------------------------
    def capture(self, physics: Any, overlay: Mapping[str, object] | None = None) -> int:
        """Render and encode the frames due at the physics' current simulated time; return how many.

        physics: a dm_control Physics. overlay: heads-up text, key -> value (see
        sitrobot.render.overlay.format_lines); the simulated time is appended unless a key is "t" or
        contains "time". Once the video has failed (`error`), captures render nothing and return 0.
        """
        if self._closed:
            raise UsageError(f"video {self.path} is already closed")
        if self.error is not None:
            return 0
        time = float(physics.data.time)
        count = self._clock.advance(time)
        if count == 0:
            return 0
        frame = self._render(physics, overlay, time)
        return self._write(frame, count)

    def _render(self, physics: Any, overlay: Mapping[str, object] | None, time: float) -> np.ndarray:
        from sitrobot.render.cameras import CameraView
        from sitrobot.render.overlay import Overlay

        with rendering_errors():
            if physics is not self._physics:  # first capture, or the task rebuilt its physics
                if self._view is not None:
                    self._view.close()
                self._view = CameraView(physics, self.camera, self.width, self.height, self.quality)
                self._physics = physics
            np.copyto(self._frame, self._view.render())
        if overlay is not None:
            fields = dict(overlay)
            if not any(str(key).lower() == "t" or "time" in str(key).lower() for key in fields):
                fields["simulated time"] = f"{time:.2f} s"
            if self._overlay is None:
                self._overlay = Overlay(self.height)
            self._overlay.draw(self._frame, fields)
        return self._frame

    def _write(self, frame: np.ndarray, copies: int = 1) -> int:
        try:
            if self._writer is None:
                encoder = Encoder(self.path, self.width, self.height, self.fps, self._executable)
                self._writer = _FeedThread(encoder, frame.shape)
            self._writer.put(frame, copies)
        except VideoError as error:
            self._fail(error)
            return 0
        self.frames += copies
        return copies

    def _fail(self, error: VideoError) -> None:
        """Keep `error` and stop: the encoder has already stopped ffmpeg and removed its file."""
        self.error = error
        if self._writer is not None:
            writer, self._writer = self._writer, None
            writer.stop()
        self._close_view()

    def close(self) -> None:
        """Finish the file (waits for ffmpeg) and give it its name; a recorder that captured nothing
        writes no file. Raises the VideoError of a video that could not be written."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._writer is not None:
                writer, self._writer = self._writer, None
                try:
                    writer.close()
                except VideoError as error:
                    self.error = error
                except BaseException:  # interrupted while ffmpeg finished: leave no file
                    writer.abort()
                    raise
        finally:
            self._close_view()
        if self.error is not None:
            raise self.error

    def abort(self) -> None:
        """Stop now and write nothing: ffmpeg is killed and its temporary file removed."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._writer is not None:
                writer, self._writer = self._writer, None
                writer.abort()
        finally:
            self._close_view()

    def _close_view(self) -> None:
        if self._view is not None:
            self._view.close()
        self._view = self._physics = None

    @property
    def duration_s(self) -> float:
        """Length of the video written so far [s]."""
        return self.frames / self.fps

    def summary(self) -> dict[str, object]:
        """What a result file records about this video."""
        return {"path": str(self.path), "frames": self.frames, "fps": self.fps, "width": self.width,
                "height": self.height, "camera": self.camera, "quality": self.quality}


def finish_video(recorder: VideoRecorder | None, result: dict[str, Any]) -> VideoError | None:
    """Close `recorder` (None: nothing to do) and note its video in the episode's `result`.

    A written video adds "video" (its `summary`); one that could not be written adds "video_error" (its
    one-line message) and is returned, so the caller can report it after keeping the result.
    """
    if recorder is None:
        return None
    try:
        recorder.close()
    except VideoError as error:
        result["video_error"] = str(error)
        return error
    result["video"] = recorder.summary()
    return None
