"""Experiment specs: the TOML files in tasks/ that `sitrobot run FILE` executes.

A spec is declarative; a user changes an experiment by editing it, not code::

    # tasks/table3.toml
    description = "Table 3: best transformation per area of interdependence space"

    [[job]]
    kind = "table3"              # a name in JOB_KINDS
    out = "results/table3"       # folder for the job's files, relative to the working directory
    [job.params]                 # keyword arguments of the job's function
    per_area = 1000
    seed = 2008

A spec may also list other specs to run first: ``include = ["table3.toml", "mapping.toml"]``
(paths relative to the including file).

A job kind is implemented by a function ``run_job(params: dict, out: Path, options: RunOptions) -> dict``
returning a JSON-serialisable summary. Unknown parameters must be refused by the job with a message
naming them (see `check_params`).
"""

from __future__ import annotations

import importlib
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sitrobot.errors import UsageError

# kind -> "module:function"
JOB_KINDS: dict[str, str] = {
    "figure1_sweep": "sitrobot.experiments.figure1_sweep:run_job",
    "table3": "sitrobot.experiments.table3:run_job",
    "interdependence_space": "sitrobot.experiments.space:run_job",
    "mapping": "sitrobot.experiments.mapping:run_job",
    "cleanup": "sitrobot.experiments.cleanup:run_job",
    "partners": "sitrobot.experiments.partners:run_job",
    "plugin_soccer": "sitrobot.plugin.soccer_job:run_job",
}


@dataclass(frozen=True)
class RunOptions:
    """Options given on the `sitrobot run` command line that apply to every job of a spec."""

    quick: bool = False  # a small, fast version of each job (for smoke tests and demos)
    video: str | None = None  # where a job that can render writes its MP4
    jobs: int = 1  # parallel worker processes for jobs that run trials


@dataclass(frozen=True)
class Job:
    kind: str
    out: Path
    params: dict[str, Any] = field(default_factory=dict)
    source: Path | None = None  # the spec file that declared it


def load_spec(path: str | Path, _seen: tuple[Path, ...] = ()) -> list[Job]:
    """All jobs of the spec at `path`, its includes first, in order. Raises UsageError on bad specs."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"spec file not found: {path}")
    resolved = path.resolve()
    if resolved in _seen:
        raise UsageError(f"spec include cycle: {' -> '.join(p.name for p in (*_seen, resolved))}")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as error:
        raise UsageError(f"{path}: not valid TOML: {error}") from None
    unknown = set(data) - {"description", "include", "job"}
    if unknown:
        raise UsageError(
            f"{path}: unknown top-level key(s) {sorted(unknown)}; known: description, include, job"
        )
    jobs: list[Job] = []
    for include in data.get("include", []):
        jobs.extend(load_spec(path.parent / include, (*_seen, resolved)))
    for index, entry in enumerate(data.get("job", [])):
        where = f"{path}: job {index + 1}"
        if "kind" not in entry:
            raise UsageError(f"{where}: missing 'kind'; known kinds: {', '.join(sorted(JOB_KINDS))}")
        if entry["kind"] not in JOB_KINDS:
            raise UsageError(
                f"{where}: unknown kind {entry['kind']!r}; known kinds: {', '.join(sorted(JOB_KINDS))}"
            )
        extra = set(entry) - {"kind", "out", "params"}
        if extra:
            raise UsageError(f"{where}: unknown key(s) {sorted(extra)}; known: kind, out, params")
        out = Path(entry.get("out", f"results/{entry['kind']}"))
        jobs.append(Job(kind=entry["kind"], out=out, params=dict(entry.get("params", {})), source=path))
    if not jobs:
        raise UsageError(f"{path}: the spec declares no job and includes nothing")
    return jobs


def job_function(kind: str):
    module_name, function_name = JOB_KINDS[kind].split(":")
    return getattr(importlib.import_module(module_name), function_name)


def run_job(job: Job, options: RunOptions) -> dict[str, Any]:
    """Run one job; its summary gains the kind and output folder."""
    try:
        job.out.mkdir(parents=True, exist_ok=True)
    except OSError as error:  # e.g. `out` names an existing file
        raise UsageError(f"job {job.kind!r}: cannot make output folder {job.out}: "
                         f"{error.strerror or error}") from None
    try:
        summary = job_function(job.kind)(dict(job.params), job.out, options)
    except UsageError as error:  # a bad parameter value: say which job of which spec it came from
        message = str(error)
        if not message.startswith("job "):
            message = f"job {job.kind!r} ({job.source}): {message}"
        raise UsageError(message) from None
    return {"kind": job.kind, "out": str(job.out), **summary}


def check_params(kind: str, params: dict[str, Any], allowed: set[str] | dict[str, Any]) -> None:
    """Refuse parameters a job does not know, naming them and the known ones."""
    unknown = set(params) - set(allowed)
    if unknown:
        raise UsageError(
            f"job {kind!r}: unknown parameter(s) {sorted(unknown)}; known: {', '.join(sorted(allowed))}"
        )
