"""`results.jsonl`: one JSON line per finished trial, each line written whole, a broken file repaired.

Writing: `ResultsFile.write` appends a record's whole line with one ``os.write`` and fsyncs it; if that
fails (a full disk, an I/O error, an interrupt) the file is cut back to its length before the write, so
a failed write leaves no half line. Reading: `read_results` returns the records of the valid lines.
Repairing: a process killed inside a write can still leave half a line, and when it is killed between
writing one line and the next, the next run's first line joins the half one. `repair` rewrites the file
without every line that is not valid JSON (atomically: a temporary file renamed over it) and says so in
one line on stderr, so a resumed run never appends after a broken line and runs those trials again.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Any

from sitrobot.errors import UsageError
from sitrobot.files import write_bytes

RESULTS_FILE = "results.jsonl"


def _parse(path: Path, data: bytes) -> tuple[list[dict[str, Any]], list[bytes], list[int]]:
    """(records, their lines, numbers of the broken lines) of a results file's bytes."""
    records, kept, broken = [], [], []
    lines = data.split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()  # the file ends with a newline: no line after it
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except (json.JSONDecodeError, UnicodeDecodeError):
            broken.append(number)
            continue
        if not isinstance(record, dict):  # valid JSON a run never writes: not a results file of sitrobot's
            raise UsageError(f"{path}: line {number} is not a trial's record (a JSON object)")
        records.append(record)
        kept.append(line)
    return records, kept, broken


def read_results(path: Path) -> list[dict[str, Any]]:
    """The records of the file's valid lines (none if it does not exist); broken lines are skipped."""
    if not path.exists():
        return []
    return _parse(path, path.read_bytes())[0]


def _lines_text(numbers: list[int]) -> str:
    shown = ", ".join(str(n) for n in numbers[:5])
    more = f" and {len(numbers) - 5} more" if len(numbers) > 5 else ""
    return f"line{'s' if len(numbers) > 1 else ''} {shown}{more}"


def repair(path: Path) -> list[dict[str, Any]]:
    """Rewrite `path` without its broken lines (saying so on stderr); its records."""
    if not path.exists():
        return []
    data = path.read_bytes()
    records, kept, broken = _parse(path, data)
    if broken:
        write_bytes(path, b"".join(line + b"\n" for line in kept), "nothing of the file was changed")
        print(f"sitrobot: repaired {path}: removed {_lines_text(broken)}, left half-written by an "
              f"interrupted run; {len(records)} trial record(s) kept, the others run again", file=sys.stderr)
    elif data and not data.endswith(b"\n"):  # a last line that is whole but lacks its newline
        write_bytes(path, data + b"\n", "nothing of the file was changed")
    return records


class ResultsFile:
    """``results.jsonl`` open for appending whole lines (repair it first: see `repair`)."""

    def __init__(self, path: Path):
        self.path = path
        self._fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_CLOEXEC, 0o644)
        self._size = os.fstat(self._fd).st_size

    def write(self, record: dict[str, Any]) -> None:
        """Append the record as one line and fsync it; on any failure the file is as it was (or raise)."""
        line = (json.dumps(record, sort_keys=True) + "\n").encode("utf-8")
        try:
            view = memoryview(line)
            while view:  # one write in practice; a short write (a disk filling up) continues
                view = view[os.write(self._fd, view):]
            os.fsync(self._fd)  # a finished trial survives even a crash of the machine
        except BaseException:
            try:
                os.ftruncate(self._fd, self._size)
            except OSError:  # the next run's repair removes the half line
                pass
            raise
        self._size += len(line)

    def close(self) -> None:
        os.close(self._fd)

    def __enter__(self) -> ResultsFile:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
