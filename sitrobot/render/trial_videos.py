"""Videos of an experiment's first trials: a picklable trial function that records while it runs.

`RecordingTrial(trial_fn, folder, videos, settings)` is called by the experiment runner like the plain
trial function, `(config, seed) -> result`, in whatever worker process holds the trial. Trial k of a
condition is the k of its seed (the runner seeds trial k with `SeedSequence(seed).spawn(n)[k]`, whose
spawn key ends in k); for k < videos it writes `{condition}-{strategy}-trial-{k}.mp4` into `folder` and
adds the video's summary to the result under "video", or, when the video could not be written (a full
disk, an encoder that died), its one-line reason under "video_error": the trial's result is kept either
way. The recorder is made inside the worker, so nothing unpicklable crosses processes.
`videos_failed(errors, results)` is the one line a run that lost videos ends with.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.errors import OutputError, UsageError
from sitrobot.render.video import VideoRecorder, finish_video, trial_video_name


def trial_index(seed: np.random.SeedSequence) -> int:
    """k of a trial seeded with `SeedSequence(seed).spawn(n)[k]` (0 for an unspawned seed)."""
    return int(seed.spawn_key[-1]) if seed.spawn_key else 0


@dataclass(frozen=True)
class RecordingTrial:
    """A trial function recording the first `videos` trials of each condition into `folder`.

    trial_fn: `(config, seed, recorder=None) -> dict` (sitrobot.tasks.cleanup_rescue.trial.run_trial).
    config must have `condition` and `strategy`. settings: VideoRecorder keywords (fps, width, height,
    camera, quality).
    """

    trial_fn: Callable[..., dict[str, Any]]
    folder: str
    videos: int
    settings: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.videos < 0:
            raise UsageError(f"--videos must be 0 or more, got {self.videos}")
        # Check the settings now, in the parent process, rather than in the first worker.
        VideoRecorder(Path(self.folder) / "check.mp4", **self.settings).close()

    def path(self, config: Any, k: int) -> Path:
        return Path(self.folder) / trial_video_name(config.condition, config.strategy, k)

    def __call__(self, config: Any, seed: np.random.SeedSequence) -> dict[str, Any]:
        k = trial_index(seed)
        if k >= self.videos:
            return self.trial_fn(config, seed)
        with VideoRecorder(self.path(config, k), **self.settings) as recorder:
            result = self.trial_fn(config, seed, recorder)
            finish_video(recorder, result)  # "video", or "video_error" when it could not be written
        return result


def videos_failed(errors: list[str], results: str | Path) -> OutputError:
    """The one-line error of a run whose trials are all kept in `results` but whose videos (`errors`,
    their "video_error" messages) were not all written."""
    more = f"; {len(errors) - 1} more video(s) not written" if len(errors) > 1 else ""
    return OutputError(f"{errors[0]}{more}; every trial is kept in {results}, each lost video under "
                       "video_error")
