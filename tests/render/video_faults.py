"""Real faults for the video tests: a read-only folder (for root too), killing the real ffmpeg."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path


def read_only_folder(tmp_path: Path, tmpfs) -> Path:
    """A folder nobody can create files in: a read-only tmpfs for root (who ignores permission bits),
    a folder without write permission for anyone else (skips where neither is possible)."""
    if os.geteuid() == 0:
        return tmpfs.mount("read-only", read_only=True)
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(0o555)
    return folder


def encoders_of(folder: Path, name: str = "") -> list[int]:
    """The ffmpeg processes that this process started to write into `folder` (their pids); with `name`,
    only those whose file's path contains it."""
    me, found = os.getpid(), []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            command = (entry / "cmdline").read_bytes()
        except OSError:  # it ended meanwhile
            continue
        state, parent = stat.rsplit(")", 1)[1].split()[:2]
        if state == "Z":  # ended, not yet reaped
            continue
        target = command.rstrip(b"\0").rsplit(b"\0", 1)[-1]  # ffmpeg's last argument: the file
        if (int(parent) == me and b"ffmpeg" in command and target.startswith(str(folder).encode())
                and name.encode() in target):
            found.append(int(entry.name))
    return found


def kill_encoders(folder: Path, name: str = "") -> int:
    """SIGKILL the ffmpeg processes writing into `folder` (a file whose path contains `name`); how many."""
    killed = 0
    for pid in encoders_of(folder, name):
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:  # it ended meanwhile
            continue
        killed += 1
    return killed


class EncoderKiller:
    """A thread that kills each ffmpeg writing into `folder` (a file whose path contains `name`) as soon
    as it starts while a command runs in this process: mid-encode, as the episode runs on for seconds."""

    def __init__(self, folder: Path, name: str = "") -> None:
        self.folder, self.name, self.killed = folder, name, 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        while not self._stop.is_set():
            self.killed += kill_encoders(self.folder, self.name)
            time.sleep(0.01)

    def __enter__(self) -> EncoderKiller:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()


def leftovers(folder: Path, *keep: str) -> list[str]:
    """Names in `folder` (hidden temporary files included) other than `keep`."""
    return sorted(p.name for p in folder.iterdir() if p.name not in keep)

