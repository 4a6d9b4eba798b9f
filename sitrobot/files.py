"""Writing a run's files whole, and saying in one line which file could not be written and why.

    write_text(path, text, note)   the text into a temporary file beside `path`, then renamed over it
    write_bytes(path, data, note)  the same for bytes
    saved(path, note)              a context manager for writers that take a path (matplotlib's savefig):
                                   yields the temporary path, renames it over `path` when the block ends
    temporary_path(path)           the temporary name beside `path` that these write before the rename
    cannot_write(path, error, note) the OutputError "cannot write PATH: CAUSE (NOTE)"

A rename is atomic on POSIX, so a full disk or a killed process leaves the previous file or none, never
half of one. Every OSError of the write becomes an OutputError naming the file, the cause and `note`
(what of the run is kept), which the command line prints as one line, exit 2.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from sitrobot.errors import OutputError


def cause(error: OSError) -> str:
    """The operating system's words for an OSError ("No space left on device"), without errno noise."""
    return error.strerror or str(error) or type(error).__name__


def cannot_write(path: str | Path, error: OSError, note: str = "") -> OutputError:
    """The one-line error for a file that could not be written."""
    return OutputError(f"cannot write {path}: {cause(error)}" + (f" ({note})" if note else ""))


def temporary_path(path: str | Path) -> Path:
    """`.STEM.PID.tmpSUFFIX` beside `path`: in the same folder (a rename never crosses file systems),
    hidden, one per process, with the target's suffix so a writer that infers the format from the name
    (savefig, ffmpeg) still does."""
    path = Path(path)
    return path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")


@contextmanager
def saved(path: str | Path, note: str = "") -> Iterator[Path]:
    """Yield a temporary path to write; on success it replaces `path`, on an OSError it is removed."""
    path = Path(path)
    temporary = temporary_path(path)
    try:
        yield temporary
        os.replace(temporary, path)
    except OSError as error:
        _remove(temporary)
        raise cannot_write(path, error, note) from None
    except BaseException:
        _remove(temporary)
        raise


def _remove(path: Path) -> None:
    try:
        path.unlink(missing_ok=True)
    except OSError:  # e.g. the folder went read-only: nothing more can be done about it here
        pass


def write_bytes(path: str | Path, data: bytes, note: str = "") -> None:
    """Write `data` to `path` whole, or raise OutputError and leave `path` as it was."""
    with saved(path, note) as temporary:
        temporary.write_bytes(data)


def write_text(path: str | Path, text: str, note: str = "") -> None:
    """Write `text` (UTF-8) to `path` whole, or raise OutputError and leave `path` as it was."""
    write_bytes(path, text.encode("utf-8"), note)
