"""The spec job kind "task": trials of any registered task (`sitrobot.tasks.registry`) by name, through
the shared runner (`sitrobot.experiments.runner`: one JSON line per trial in results.jsonl as it
finishes, resumed from what is there, `--jobs` worker processes or a Dask scheduler), the first
`videos` trials recorded as `{task}-episode-{k}.mp4`; the summary adds the task's `totals`.

    [[job]]
    kind = "task"
    out = "results/rescue_one"
    params = { task = "rescue_one", trials = 5, seed = 1, videos = 1, task_params = { victims = 2 } }
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.errors import UsageError

KIND = "task"
DEFAULTS: dict[str, Any] = {"task": None, "trials": 3, "seed": 1, "videos": 0, "task_params": {},
                            "scheduler": None, "video_settings": {}}


@dataclass(frozen=True)
class TaskTrial:
    """A picklable `(params, seed) -> result` for the runner: the task's trial function, found by name in
    the worker; trial k < `videos` (the last spawn-key entry of its seed) recorded into `folder`, its
    result noting the video ("video"), or why it could not be written ("video_error": the trial is kept)."""

    task: str
    folder: str = ""
    videos: int = 0
    settings: dict[str, Any] = field(default_factory=dict)

    def __call__(self, params: dict[str, Any], seed: np.random.SeedSequence) -> dict[str, Any]:
        from sitrobot.tasks.registry import task_spec

        trial = task_spec(self.task).function("trial")
        k = int(seed.spawn_key[-1]) if seed.spawn_key else 0
        if k >= self.videos:
            return trial(params, seed)
        from sitrobot.render.video import VideoRecorder, episode_video_path, finish_video

        with VideoRecorder(episode_video_path(Path(self.folder), self.task, k), **self.settings) as recorder:
            result = trial(params, seed, recorder)
            finish_video(recorder, result)
        return result


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The job's parameters with their defaults, checked (UsageError naming a bad one)."""
    from sitrobot.errors import SitrobotError
    from sitrobot.experiments.runner import check_scheduler
    from sitrobot.experiments.trials import check_seed, check_trial_count
    from sitrobot.specs import with_defaults
    from sitrobot.tasks.registry import task_spec

    merged = with_defaults(KIND, params, DEFAULTS)
    if not isinstance(merged["task"], str):
        raise UsageError(f"job {KIND!r}: task must name a registered task, got {merged['task']!r}")
    try:
        spec = task_spec(merged["task"])
    except SitrobotError as error:
        raise UsageError(f"job {KIND!r}: {error}") from None
    check_trial_count(merged["trials"], "trials")
    check_seed(merged["seed"], "seed")
    check_scheduler(merged["scheduler"], f"job {KIND!r}: scheduler")
    videos = merged["videos"]
    if isinstance(videos, bool) or not isinstance(videos, int) or videos < 0:
        raise UsageError(f"job {KIND!r}: videos must be a whole number >= 0, got {videos!r}")
    if not isinstance(merged["task_params"], dict):
        raise UsageError(f"job {KIND!r}: task_params must be a table, got {merged['task_params']!r}")
    merged["task_params"] = spec.function("check")(dict(merged["task_params"]))
    return merged


def run_job(params: dict[str, Any], out: Path, options: Any) -> dict[str, Any]:
    """Run (or resume) the job's trials into `out`; a summary of them."""
    from sitrobot.experiments.runner import run_trials
    from sitrobot.experiments.trials import plan
    from sitrobot.tasks.registry import task_spec

    p = check_job(params)
    trials = min(p["trials"], 1) if options.quick else p["trials"]
    name = p["task"]
    trial_fn = TaskTrial(name, str(out), p["videos"], dict(p["video_settings"]))
    manifest = {"kind": KIND, "task": name, "task_params": p["task_params"], "seed": p["seed"]}
    records = run_trials(trial_fn, plan({name: p["task_params"]}, trials, p["seed"]), Path(out),
                         manifest=manifest, jobs=options.jobs, scheduler=p["scheduler"],
                         progress=options.progress, description=f"{name} trials")
    done = [r for r in records if r.get("status") == "ok"]
    spec = task_spec(name)
    totals = spec.function("totals")(done) if spec.totals else {}
    summary = {"task": name, "trials": len(records), "ok": len(done), **totals,
               "videos": sorted(str(v) for v in Path(out).glob(f"{name}-episode-*.mp4"))}
    counted = "".join(f", {value:g} {key.replace('_', ' ')}" for key, value in totals.items())
    summary["text"] = (f"{name}: {summary['ok']} of {summary['trials']} trials ok{counted}; "
                       f"results in {Path(out) / 'results.jsonl'}")
    lost = [r["video_error"] for r in records if "video_error" in r]
    if lost:  # the trials are kept; their videos are not
        summary["video_errors"] = lost
        summary["text"] += f"; {len(lost)} video(s) could not be written (video_error in results.jsonl)"
    return summary


__all__ = ["KIND", "TaskTrial", "check_job", "run_job"]
