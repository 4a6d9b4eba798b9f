"""Experiment specs: the TOML files in tasks/ that `sitrobot run SPEC` executes.

A spec is declarative; a user changes an experiment by editing it, not code::

    # tasks/table3.toml
    description = "Table 3: best transformation per area of interdependence space"

    [[job]]                      # one [[job]] (double brackets) per job, run in order
    kind = "table3"              # a name in JOB_KINDS
    out = "results/table3"       # the job's folder (see below)
    [job.params]                 # keyword arguments of the job's function
    per_area = 1000
    seed = 2008

Paths. A relative ``out`` is relative to the working directory `sitrobot run` is started in, not to the
spec file (so ``sitrobot run tasks/paper.toml`` writes ``./results/...``); an absolute one is used as
it is; without ``out`` a job writes ``results/KIND``. A spec may list other specs to run first,
``include = ["table3.toml", "mapping.toml"]``, whose paths are relative to the including file. The specs
in the repository's tasks/ ship inside the package: `sitrobot run paper` runs tasks/paper.toml by its name
(sitrobot.resources.find_spec), from any folder.

Names. A setting has one name: a parameter of a spec's job is the command line's option without its
dashes, in snake_case, units included (``per_area`` is ``--per-area``, ``time_limit_s`` is
``--time-limit-s``; see `option_name`). A misspelt parameter is refused with the known ones and the
nearest one named.

Checking. `load_spec` checks the whole spec before any job runs: its structure, every job's kind, keys
and parameter values (each job kind's ``check_job(params)``), and that no two jobs share a folder. A
refusal is one UsageError naming the file, the job and what is wrong, and leaves no folder behind.

A job kind is implemented by a function ``run_job(params: dict, out: Path, options: RunOptions) -> dict``
returning a JSON-serialisable summary, next to ``check_job(params: dict) -> Any`` that refuses bad
parameters (UsageError) without running anything.
"""

from __future__ import annotations

import difflib
import importlib
import re
import tomllib
from collections.abc import Callable, Iterable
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
    "symmetry": "sitrobot.experiments.symmetry:run_job",
    "cleanup": "sitrobot.experiments.cleanup:run_job",
    "learn": "sitrobot.experiments.learn:run_job",
    "partners": "sitrobot.experiments.partners:run_job",
    "unequal": "sitrobot.experiments.unequal:run_job",
    "plugin_soccer": "sitrobot.plugin.soccer_job:run_job",
    "task": "sitrobot.tasks.jobs:run_job",
}
TOP_KEYS = ("description", "include", "job")
JOB_KEYS = ("kind", "out", "params")


@dataclass(frozen=True)
class RunOptions:
    """Options given on the `sitrobot run` command line that apply to every job of a spec."""

    quick: bool = False  # a small, fast version of each job (for smoke tests and demos)
    video: str | None = None  # where a job that can render writes its MP4
    jobs: int = 1  # parallel worker processes for jobs that run trials
    progress: bool | None = None  # progress bars on stderr; None: only when stderr is a terminal


@dataclass(frozen=True)
class Job:
    kind: str
    out: Path
    params: dict[str, Any] = field(default_factory=dict)
    source: Path | None = None  # the spec file that declared it
    number: int = 0  # its place among the [[job]] entries of that file, from 1

    @property
    def where(self) -> str:
        """``SPEC: job N (KIND)``, how messages name the job."""
        return f"{self.source}: job {self.number} ({self.kind})"


def option_name(key: str) -> str:
    """The command-line option of a spec parameter: ``per_area`` -> ``--per-area``."""
    return "--" + key.replace("_", "-")


def _kind_list() -> str:
    return ", ".join(sorted(JOB_KINDS))


def _type_name(value: Any) -> str:
    return {str: "a string", int: "a number", float: "a number", bool: "true or false", list: "a list",
            dict: "a table"}.get(type(value), type(value).__name__)


def _read(path: Path, seen: tuple[Path, ...]) -> list[Job]:
    """The jobs of `path` and its includes, checked for structure (not yet for parameter values)."""
    if not path.is_file():
        raise UsageError(f"spec file not found: {path}" if not path.exists()
                         else f"spec {path} is not a file")
    resolved = path.resolve()
    if resolved in seen:
        raise UsageError(f"spec include cycle: {' -> '.join(p.name for p in (*seen, resolved))}")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as error:
        raise UsageError(f"{path}: not valid TOML: {error}") from None
    except UnicodeDecodeError:
        raise UsageError(f"{path}: not UTF-8 text (a TOML file is expected)") from None
    unknown = set(data) - set(TOP_KEYS)
    if unknown:
        raise UsageError(f"{path}: unknown top-level key(s) {sorted(unknown)}; known: {', '.join(TOP_KEYS)}")
    if not isinstance(data.get("description", ""), str):
        raise UsageError(f"{path}: description must be a string, got {_type_name(data['description'])}")
    includes = data.get("include", [])
    if not isinstance(includes, list) or not all(isinstance(item, str) and item for item in includes):
        raise UsageError(f'{path}: include must be a list of spec files, e.g. include = ["table3.toml"]; '
                         f"got {includes!r}")
    entries = data.get("job", [])
    if isinstance(entries, dict):
        raise UsageError(f"{path}: [job] is a single table; write each job as [[job]] (double brackets), "
                         "with its parameters under [job.params]")
    if not isinstance(entries, list):
        raise UsageError(f"{path}: job must be written as [[job]] tables, got {_type_name(entries)}")
    jobs: list[Job] = []
    for include in includes:
        jobs.extend(_read(path.parent / include, (*seen, resolved)))
    for number, entry in enumerate(entries, start=1):
        jobs.append(_job(path, number, entry))
    if not jobs:
        raise UsageError(f"{path}: the spec declares no job and includes nothing")
    return jobs


def _job(path: Path, number: int, entry: Any) -> Job:
    where = f"{path}: job {number}"
    if not isinstance(entry, dict):
        raise UsageError(f"{where}: a job must be a [[job]] table, got {_type_name(entry)}")
    kind = entry.get("kind")
    if kind is None:
        raise UsageError(f"{where}: missing 'kind'; known kinds: {_kind_list()}")
    if kind not in JOB_KINDS:
        close = difflib.get_close_matches(str(kind), JOB_KINDS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise UsageError(f"{where}: unknown kind {kind!r}{hint}; known kinds: {_kind_list()}")
    where = f"{where} ({kind})"
    extra = set(entry) - set(JOB_KEYS)
    if extra:
        raise UsageError(f"{where}: unknown key(s) {sorted(extra)}; known: {', '.join(JOB_KEYS)}")
    out = entry.get("out", f"results/{kind}")
    if not isinstance(out, str) or not out.strip():
        raise UsageError(f"{where}: out must be a folder name (a string), got {out!r}")
    params = entry.get("params", {})
    if not isinstance(params, dict):
        raise UsageError(f"{where}: params must be a table, [job.params] below the job or "
                         f"params = {{ seed = 1 }}; got {_type_name(params)} {params!r}")
    return Job(kind=kind, out=Path(out), params=dict(params), source=path, number=number)


_JOB_PREFIX = re.compile(r"^job '[^']*'(?: \([^)]*\))?: ")


def _located(job: Job, error: UsageError) -> UsageError:
    """The error with the job's place in front (a job's own "job 'kind': " prefix replaced)."""
    return UsageError(f"{job.where}: {_JOB_PREFIX.sub('', str(error))}")


def job_module(kind: str):
    return importlib.import_module(JOB_KINDS[kind].split(":")[0])


def job_function(kind: str) -> Callable[..., dict[str, Any]]:
    module_name, function_name = JOB_KINDS[kind].split(":")
    return getattr(importlib.import_module(module_name), function_name)


def job_checker(kind: str) -> Callable[[dict[str, Any]], Any]:
    """The kind's ``check_job(params)``; UsageError naming the module where it has none."""
    module = job_module(kind)
    checker = getattr(module, "check_job", None)
    if checker is None:
        raise UsageError(f"job kind {kind!r}: its module {module.__name__} defines no check_job(params); "
                         "every job kind needs one (docs/specs.md, Adding a job kind)")
    return checker


def check_jobs(jobs: Iterable[Job]) -> None:
    """Refuse the first bad job (its parameters, a folder another job uses) naming its spec and place."""
    folders: dict[Path, Job] = {}
    for job in jobs:
        try:
            job_checker(job.kind)(dict(job.params))
        except UsageError as error:
            raise _located(job, error) from None
        folder = Path(job.out).resolve()
        if folder in folders:
            first = folders[folder]
            raise UsageError(f"{job.where}: out {str(job.out)!r} is also the folder of {first.where}; "
                             "give each job its own")
        folders[folder] = job


def spec_description(path: str | Path) -> str:
    """A spec's description (its first line), "" if it has none or cannot be read."""
    try:
        description = tomllib.loads(Path(path).read_text(encoding="utf-8")).get("description", "")
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return ""
    return description.strip().splitlines()[0] if isinstance(description, str) and description.strip() else ""


def load_spec(path: str | Path) -> list[Job]:
    """All jobs of the spec at `path`, its includes first, in order, every one checked (see the module
    doc). Raises UsageError on a bad spec, before anything runs."""
    jobs = _read(Path(path), ())
    check_jobs(jobs)
    return jobs


def _made_folders(folder: Path) -> list[Path]:
    """The folders that making `folder` creates: it and its missing parents, deepest first."""
    missing = []
    for candidate in (folder, *folder.parents):
        if candidate.exists():
            break
        missing.append(candidate)
    return missing


def run_job(job: Job, options: RunOptions) -> dict[str, Any]:
    """Run one job; its summary gains the kind and output folder.

    A job refused when it runs (a value only the run can judge, a scheduler that cannot be reached)
    removes the folders it made if they stayed empty.
    """
    made = _made_folders(Path(job.out))
    try:
        job.out.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise UsageError(f"{job.where}: cannot make output folder {job.out}: it exists and is not a "
                         "folder") from None
    except OSError as error:  # e.g. a read-only parent
        raise UsageError(f"{job.where}: cannot make output folder {job.out}: "
                         f"{error.strerror or error}") from None
    try:
        summary = job_function(job.kind)(dict(job.params), job.out, options)
    except UsageError as error:
        _remove_empty(made)
        raise _located(job, error) from None
    except BaseException:
        _remove_empty(made)
        raise
    return {"kind": job.kind, "out": str(job.out), **summary}


def _remove_empty(folders: list[Path]) -> None:
    for folder in folders:  # deepest first: a parent is empty only once its child is gone
        try:
            folder.rmdir()
        except OSError:  # not empty (the job wrote something) or already gone: leave it
            return


def check_params(kind: str, params: dict[str, Any], allowed: set[str] | dict[str, Any]) -> None:
    """Refuse parameters a job does not know, naming them, the nearest known one and all known ones."""
    unknown = sorted(set(params) - set(allowed))
    if unknown:
        hints = []
        for name in unknown:
            close = difflib.get_close_matches(name, allowed, n=1, cutoff=0.6)
            if close:
                hints.append(f"{close[0]!r}" + (f" for {name!r}" if len(unknown) > 1 else ""))
        hint = f" (did you mean {', '.join(hints)}?)" if hints else ""
        raise UsageError(
            f"job {kind!r}: unknown parameter(s) {unknown}{hint}; known: {', '.join(sorted(allowed))}"
        )


def with_defaults(kind: str, params: dict[str, Any], defaults: dict[str, Any]) -> dict[str, Any]:
    """A job's parameters merged over its `defaults`, after refusing unknown ones (`check_params`): what a
    job's `check_job` checks next."""
    check_params(kind, params, defaults)
    return {**defaults, **params}
