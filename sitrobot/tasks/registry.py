"""The task registry: physical tasks by name, run through the shared trial runner.

A task is a `TaskSpec`: its name, its roles, its parameters with their defaults, and its functions named
as "module:function" (so a worker process finds them by import): ``check(params) -> dict`` (the
parameters merged with the defaults, UsageError naming a bad one) and ``trial(params, seed,
recorder=None) -> dict`` (one trial's JSON result, from a `numpy.random.SeedSequence`; `recorder`, when
given, is a `sitrobot.render.video.VideoRecorder` captured once per control step, which whoever made it
closes and notes in the result: "video", or "video_error"); optionally
``describe(result) -> str`` (a trial's result in a line for people) and ``totals(records) -> dict``
(numbers summed over the trials that finished, for a job's summary). Register one with
`register_task(spec)`; a package registers its tasks through the entry point group `sitrobot.tasks`
(each entry point names a `TaskSpec`), loaded the first time a name is not found.

Every task then runs by name: `sitrobot task NAME` (one trial, `--video`), and the spec job kind
`task` (`sitrobot.tasks.jobs`: trials streamed to results.jsonl, resumed, `--jobs` and Dask, videos of
the first trials) through `sitrobot.experiments.runner`.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from sitrobot.errors import SitrobotError
from sitrobot.registry import Registry

ENTRY_POINT_GROUP = "sitrobot.tasks"


@dataclass(frozen=True)
class TaskSpec:
    """A physical task: name, roles (its robots' names), description, its `check` and `trial` functions as
    "module:function", the parameters' defaults (empty where `check` knows them), and its optional
    `describe` and `totals` functions ("" for none)."""

    name: str
    roles: tuple[str, ...]
    description: str
    trial: str
    check: str
    defaults: Mapping[str, Any] = field(default_factory=dict)
    describe: str = ""
    totals: str = ""

    def function(self, which: str) -> Callable[..., Any]:
        """The task's `trial`, `check`, `describe` or `totals` function, imported."""
        module, _, function = getattr(self, which).partition(":")
        if not function:
            raise SitrobotError(f"task {self.name!r} has no {which} function")
        return getattr(importlib.import_module(module), function)


_TASKS: Registry[TaskSpec] = Registry(
    "task", ENTRY_POINT_GROUP, lambda entry: register_task(entry.load(), replace=True))


def register_task(spec: TaskSpec, replace: bool = False) -> TaskSpec:
    """Register `spec` under its name; SitrobotError if the name is taken (unless `replace`)."""
    if not isinstance(spec, TaskSpec):
        raise SitrobotError(f"a task is registered as a TaskSpec, got {type(spec).__name__}")
    return _TASKS.register(spec.name, spec, replace)


def task_spec(name: str) -> TaskSpec:
    """The task registered as `name`; SitrobotError naming the known tasks."""
    return _TASKS.get(name)


def known_tasks() -> tuple[str, ...]:
    """The registered tasks' names (entry points included), sorted."""
    return _TASKS.names()


register_task(TaskSpec(
    name="cleanup_rescue", roles=("robot", "operator"),
    description="the paper's section 4.1: a robot and a teleoperated one choose between cleanup and rescue "
                "(parameters: TrialConfig's fields)",
    trial="sitrobot.tasks.cleanup_rescue.by_name:run_trial",
    check="sitrobot.tasks.cleanup_rescue.by_name:check",
    describe="sitrobot.tasks.cleanup_rescue.by_name:describe",
    totals="sitrobot.tasks.cleanup_rescue.by_name:totals",
))
register_task(TaskSpec(
    name="rescue_one", roles=("robot",),
    description="one robot, light victims: it brings the nearest one to triage",
    trial="sitrobot.tasks.rescue_one:run_trial", check="sitrobot.tasks.rescue_one:check",
    defaults={"victims": 1, "behaviour": "pick_carry", "robot": "wheeled_manipulator", "time_limit_s": 120.0},
    describe="sitrobot.tasks.rescue_one:describe", totals="sitrobot.tasks.rescue_one:totals",
))

__all__ = ["ENTRY_POINT_GROUP", "TaskSpec", "known_tasks", "register_task", "task_spec"]
