"""The ffmpeg process that writes one MP4 file, and the one line that says why it could not.

    encoder_executable(path)   the ffmpeg binary, or VideoError when there is none to run
    Encoder(path, ...)         starts ffmpeg on a temporary file beside `path` (VideoError if it cannot)
    .send(frame)               one raw RGB frame to ffmpeg's stdin (VideoError once ffmpeg has failed)
    .finish()                  waits for ffmpeg and renames the finished file to `path`
    .abort()                   kills ffmpeg and removes the temporary file

ffmpeg writes `.NAME.PID.tmp.mp4` in the video's folder and the file gets its name only once ffmpeg has
finished it (a rename is atomic and never crosses file systems), so a full disk, a killed encoder or an
interrupted run never leaves a truncated MP4 under the video's name; a failed video's temporary file is
removed at once, which also gives a full disk its space back for the run's other files.

Every fault is one `VideoError`, "cannot write PATH: CAUSE". The cause is the operating system's words:
Python's own when Python met the fault (Python makes the folder and the temporary file, so a read-only
folder, a path that is a folder or one inside a file are found at the first frame), or the same words
in ffmpeg's log when ffmpeg met it (ffmpeg reports errno values through strerror: a full disk is "No
space left on device"); failing those, how ffmpeg ended (killed by a signal, or its last log line).
ffmpeg's log is read through a pipe and never reaches the user's terminal: when ffmpeg said anything it
is saved beside the video as NAME.ffmpeg.log, and the error names that file; not on a full disk, where
its words are the cause the error already gives and the space is the run's results' (results.jsonl).
"""

from __future__ import annotations

import collections
import errno
import os
import shutil
import signal
import subprocess
import threading
from fractions import Fraction
from pathlib import Path
from typing import Any

from sitrobot.errors import OutputError, SitrobotError
from sitrobot.files import cause, temporary_path, write_text

CRF = 23  # x264 constant rate factor: clean pictures at ~10-15 kB per second of 640x480 trial video
PRESET = "veryfast"  # x264 speed preset: keeps encoding well behind rendering on 2 cores
LOG_LINES = 200  # ffmpeg log lines kept (the last ones): at log level "error" a failure says a few
EXIT_WAIT_S = 10.0  # how long a failed ffmpeg may take to exit before it is killed [s]
# errno values ffmpeg reports in strerror's words, the likeliest causes of a failed write first
_OS_CAUSES = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS, errno.EACCES, errno.EPERM,
              errno.EISDIR, errno.ENOTDIR, errno.ENOENT, errno.EIO)


class VideoError(OutputError):
    """A video that could not be written: "cannot write PATH: CAUSE", with where ffmpeg's log went.

    path: the video's (final) path. cause: why, in a few words. log: the saved ffmpeg log, or None.
    """

    def __init__(self, path: str | Path, cause: str, log: Path | None = None) -> None:
        self.path, self.cause, self.log = Path(path), cause, log
        super().__init__(f"cannot write {path}: {cause}" + (f" (ffmpeg's log: {log})" if log else ""))


def log_path(path: str | Path) -> Path:
    """Where ffmpeg's log of the video `path` is saved: `NAME.ffmpeg.log` beside it."""
    path = Path(path)
    return path.with_name(f"{path.stem}.ffmpeg.log")


def encoder_executable(path: str | Path) -> str:
    """The ffmpeg binary that writes videos (IMAGEIO_FFMPEG_EXE, else imageio-ffmpeg's bundled one).

    Raises VideoError naming `path` when there is none that can run, so a video is refused before any
    simulation runs for it.
    """
    import imageio_ffmpeg

    try:
        executable = imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError:  # imageio-ffmpeg found no binary at all
        raise VideoError(path, "the video encoder (ffmpeg) is missing: imageio-ffmpeg has no ffmpeg "
                               "binary for this machine and none is installed") from None
    if shutil.which(executable) is None:  # IMAGEIO_FFMPEG_EXE names a file that is not there or not runnable
        reason = "not executable" if os.path.exists(executable) else os.strerror(errno.ENOENT)
        raise VideoError(path, f"the video encoder (ffmpeg) is missing: {executable}: {reason}")
    return executable


def _folder_error(error: OSError) -> OSError:
    # mkdir(parents=True, exist_ok=True) says "File exists" when the folder's name is a file
    if isinstance(error, FileExistsError):
        return NotADirectoryError(errno.ENOTDIR, os.strerror(errno.ENOTDIR))
    return error


class Encoder:
    """One ffmpeg process writing an H.264 MP4 of raw RGB frames to a temporary file beside `path`.

    path: the video's final path (.mp4). width, height: frame size [pixels]. fps: frames per second.
    executable: the ffmpeg binary (`encoder_executable`). Starting, each `send` and `finish` raise
    VideoError on any fault, after ffmpeg has been stopped and the temporary file removed.
    """

    def __init__(self, path: str | Path, width: int, height: int, fps: float, executable: str) -> None:
        self.path = Path(path)
        self.temporary = temporary_path(self.path)
        self._log: collections.deque[str] = collections.deque(maxlen=LOG_LINES)
        self._ended = False
        try:
            if self.path.is_dir():
                raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR))
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as error:
                raise _folder_error(error) from None
            # Python makes the file ffmpeg then overwrites, so a folder that refuses it is named in the
            # system's words rather than in ffmpeg's log
            os.close(os.open(self.temporary, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_CLOEXEC, 0o644))
        except OSError as error:
            self._ended = True
            raise VideoError(self.path, cause(error)) from None
        command = [
            executable, "-hide_banner", "-nostats", "-loglevel", "error", "-y",
            "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{int(width)}x{int(height)}",
            "-r", str(Fraction(fps).limit_denominator()), "-i", "-",
            "-an", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", str(CRF), "-preset", PRESET,
            "-movflags", "+faststart", "-f", "mp4", str(self.temporary),
        ]
        try:
            # a session of its own: a Ctrl-C at the terminal reaches sitrobot, which stops ffmpeg itself,
            # rather than ffmpeg, which would finish a truncated file
            self._process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                                             stderr=subprocess.PIPE, start_new_session=True)
        except OSError as error:
            self._ended = True
            self._remove()
            reason = f"the video encoder {executable} cannot start: {cause(error)}"
            raise VideoError(self.path, reason) from None
        assert self._process.stdin is not None and self._process.stderr is not None
        self._stdin = self._process.stdin
        self._reader = threading.Thread(target=self._read_log, args=(self._process.stderr,),
                                        name="sitrobot-ffmpeg-log", daemon=True)
        self._reader.start()

    @property
    def pid(self) -> int:
        """ffmpeg's process id."""
        return self._process.pid

    def _read_log(self, stream: Any) -> None:
        with stream:
            for line in stream:
                self._log.append(line.decode("utf-8", "replace").rstrip())

    def send(self, frame: Any) -> None:
        """Write one frame (a bytes-like object of height x width x 3 bytes) to ffmpeg."""
        try:
            self._stdin.write(frame)
        except OSError as error:  # ffmpeg has ended (a broken pipe): its exit and its log say why
            raise self._fail(error) from None

    def finish(self) -> None:
        """Let ffmpeg write the rest of the file, then give the file its name."""
        try:
            self._stdin.close()
        except OSError as error:
            raise self._fail(error) from None
        status = self._process.wait()
        self._reader.join()
        if status != 0:
            raise self._fail()
        self._ended = True
        try:
            if self.path.is_dir():  # made while the video was being written
                raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR))
            os.replace(self.temporary, self.path)
        except OSError as error:
            self._remove()
            raise VideoError(self.path, cause(error)) from None
        self._save_log()

    def kill(self) -> None:
        """Kill ffmpeg now (safe from any thread); a write blocked on its pipe then fails at once."""
        if self._process.poll() is None:
            self._process.kill()

    def abort(self) -> None:
        """Kill ffmpeg and remove the temporary file (an interrupted video leaves no file at all)."""
        if self._ended:
            return
        self._ended = True
        self.kill()
        self._stop(0.0)
        self._remove()

    def _stop(self, wait_s: float) -> int:
        """Close ffmpeg's input, wait up to `wait_s` for it to exit (then kill it); its exit status."""
        try:
            self._stdin.close()
        except OSError:  # the pipe is broken: ffmpeg is gone or going
            pass
        try:
            status = self._process.wait(timeout=wait_s)
        except subprocess.TimeoutExpired:
            self._process.kill()
            status = self._process.wait()
        self._reader.join()
        return status

    def _fail(self, error: OSError | None = None) -> VideoError:
        """Stop ffmpeg, remove the temporary file, save the log; the VideoError saying why."""
        self._ended = True
        status = self._stop(EXIT_WAIT_S)
        self._remove()
        reason = self._cause(status, error)
        # on a full disk the log's words are the cause itself, and the run's results need the space
        full = reason in (os.strerror(errno.ENOSPC), os.strerror(errno.EDQUOT))
        return VideoError(self.path, reason, None if full else self._save_log())

    def _cause(self, status: int, error: OSError | None) -> str:
        if status < 0:
            try:
                name = signal.Signals(-status).name
            except ValueError:
                name = f"signal {-status}"
            return f"the video encoder (ffmpeg) was killed by {name}"
        text = "\n".join(self._log)
        for code in _OS_CAUSES:
            if os.strerror(code) in text:
                return os.strerror(code)
        last = next((line for line in reversed(self._log) if line.strip()), None)
        if last is not None:
            return f"the video encoder (ffmpeg) failed: {last.strip()}"
        if status > 0:
            return f"the video encoder (ffmpeg) failed with exit status {status}"
        return f"the video encoder (ffmpeg) stopped reading frames ({cause(error)})" if error else (
            "the video encoder (ffmpeg) failed")

    def _save_log(self) -> Path | None:
        """ffmpeg's log beside the video when it said anything (a stale one removed otherwise)."""
        target = log_path(self.path)
        if not self._log:
            if target.is_file():
                _remove(target)
            return None
        try:
            write_text(target, "\n".join(self._log) + "\n")
        except SitrobotError:  # a read-only folder or a full disk: the error line still says why
            return None
        return target

    def _remove(self) -> None:
        _remove(self.temporary)


def _remove(path: Path) -> None:
    try:
        path.unlink(missing_ok=True)
    except OSError:  # e.g. the folder went read-only: nothing more can be done about it here
        pass
