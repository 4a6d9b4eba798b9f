"""Seeded whole trials, fingerprinted at every control step, against stored fingerprints.

A refactoring of the world, the task, the skills or the behaviours must leave a seeded trial's
trajectory bit for bit as it was: this test runs a few short trials in both conditions and hashes the
full MjData state that matters (time, qpos, qvel, ctrl) after every control step, and compares the
chain of hashes (a checkpoint every `CHECKPOINT_EVERY` steps, so a mismatch says roughly where the
trajectories parted) and the trial's JSON result with `data/trajectory_fingerprints.json`.

Only a change meant to alter the robots' motion may rewrite the stored file, and its commit says why:

    .venv/bin/python tests/test_trajectory_fingerprints.py --write
"""

from __future__ import annotations

import hashlib
import io
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

STORE = Path(__file__).parent / "data" / "trajectory_fingerprints.json"
CHECKPOINT_EVERY = 100  # control steps between stored checkpoints of the hash chain

# name -> (TrialConfig keywords, seed (entropy, spawn_key), operator's typed answer or None)
TRIALS: dict[str, tuple[dict[str, Any], tuple[int, tuple[int, ...]], str | None]] = {
    # each robot delivers its own light object (cleanup, rescue)
    "independent-max_own-v3-h2": (
        {"condition": "independent", "strategy": "max_own", "victims": (3, 3), "hazards": (2, 2)},
        (2, ()), None),
    # both clean up: two light hazards, claimed one each
    "independent-prompt-cleanup": (
        {"condition": "independent", "strategy": "max_own", "victims": (3, 3), "hazards": (2, 2),
         "operator": "prompt"}, (2, ()), "cleanup\n"),
    # each robot alone fails to lift its heavy object
    "dependent-max_own-v3-h4": (
        {"condition": "dependent", "strategy": "max_own", "victims": (3, 3), "hazards": (4, 4)},
        (1, ()), None),
    # situation analysis picks max_joint: a joint carry of a heavy hazard
    "dependent-situation-v2-h4": (
        {"condition": "dependent", "strategy": "situation", "victims": (2, 2), "hazards": (4, 4)},
        (2, ()), None),
    # Figure 8's trial 2008/6: a joint carry of a heavy victim out of nine other heavy props
    "dependent-situation-figure8-6": (
        {"condition": "dependent", "strategy": "situation"}, (2008, (6,)), None),
}


class _Fingerprint:
    """A trial recorder (`capture(physics, overlay)` once per control step) that hashes the state."""

    def __init__(self) -> None:
        self.sha = hashlib.sha256()
        self.steps = 0
        self.checkpoints: list[str] = []

    def capture(self, physics, overlay) -> None:
        del overlay  # presentation only: the state is the trajectory
        data = physics.data
        for array in (np.array([data.time]), data.qpos, data.qvel, data.ctrl):
            self.sha.update(np.ascontiguousarray(array, dtype=np.float64).tobytes())
        self.steps += 1
        if self.steps % CHECKPOINT_EVERY == 0:
            self.checkpoints.append(self.sha.hexdigest()[:16])


def fingerprint(name: str) -> dict[str, Any]:
    """The fingerprint of trial `name`: steps, checkpoints, final hash and the JSON result."""
    from sitrobot.tasks.cleanup_rescue.trial import run_trial
    from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

    keywords, (entropy, spawn_key), answer = TRIALS[name]
    recorder = _Fingerprint()
    stdin = io.StringIO(answer) if answer is not None else None
    seed = np.random.SeedSequence(entropy, spawn_key=spawn_key)
    result = run_trial(TrialConfig(**keywords), seed, recorder, stdin=stdin, stdout=io.StringIO())
    result.pop("wall_time_s")
    return {
        "steps": recorder.steps,
        "checkpoints": recorder.checkpoints,
        "final": recorder.sha.hexdigest(),
        "result": json.loads(json.dumps(result)),  # as stored: tuples become lists
    }


@pytest.mark.parametrize("name", sorted(TRIALS))
def test_trajectory_matches_the_stored_fingerprint(name):
    stored = json.loads(STORE.read_text())[name]
    now = fingerprint(name)
    assert now["result"] == stored["result"]
    assert now["steps"] == stored["steps"]
    assert now["checkpoints"] == stored["checkpoints"]
    assert now["final"] == stored["final"]


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit(f"usage: {sys.argv[0]} --write  (rewrites {STORE.name} from the code as it is now)")
    STORE.parent.mkdir(exist_ok=True)
    STORE.write_text(json.dumps({name: fingerprint(name) for name in sorted(TRIALS)}, indent=1) + "\n")
    print(f"wrote {STORE}")
