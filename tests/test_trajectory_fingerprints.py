"""Seeded whole trials, fingerprinted at every control step, against stored fingerprints.

A refactoring of the world, the task, the skills or the behaviours must leave a seeded trial's
trajectory bit for bit as it was: this test runs a few short trials in both conditions and hashes the
MjData state that matters (time, qpos, qvel, ctrl) after every control step, and compares the
chain of hashes (a checkpoint every `CHECKPOINT_EVERY` steps, so a mismatch says roughly where the
trajectories parted) and the trial's JSON result with `data/trajectory_fingerprints.json`.

The state hashed is that of everything in play: a scene holding more prop slots than the trial uses
parks the rest (sitrobot.world.parking), and their joints are left out, so a trial hashes the same in
a scene compiled with exactly its props (where that is every joint) and in one with parked slots:
the stored fingerprints also prove that parking changes nothing of the physics in play. The trials
run on one environment per condition reused from trial to trial, as a worker of an experiment runs
them; `test_a_new_environment_gives_the_same_trajectory` runs one on a new environment.

Only a change meant to alter the robots' motion may rewrite the stored file, and its commit says why:

    .venv/bin/python tests/test_trajectory_fingerprints.py --write
"""

from __future__ import annotations

import hashlib
import io
import json
import re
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


class _Recorder:
    """A trial recorder (`capture(physics, overlay)` once per control step) keeping the state."""

    def __init__(self) -> None:
        self.model = None
        self.states: list[tuple[float, np.ndarray, np.ndarray, np.ndarray]] = []

    def capture(self, physics, overlay) -> None:
        del overlay  # presentation only: the state is the trajectory
        data = physics.data
        self.model = physics.model.ptr
        self.states.append((float(data.time), data.qpos.copy(), data.qvel.copy(), data.ctrl.copy()))


SLOT = re.compile(r"(victim|hazard)_(light|heavy)_(\d+)/$")  # a prop slot's attachment body


def in_play(model, result: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """(qpos, qvel) indices of every joint but those of prop slots parked in the trial of `result`."""
    counts = {"victim": result["victims"], "hazard": result["hazards"]}
    qpos: list[int] = []
    qvel: list[int] = []
    for joint in range(model.njnt):
        root = model.body_rootid[model.jnt_bodyid[joint]]
        slot = SLOT.match(model.body(root).name)
        if slot and int(slot.group(3)) >= counts[slot.group(1)]:
            continue  # parked: out of play
        nq, nv = {0: (7, 6), 1: (4, 3)}.get(int(model.jnt_type[joint]), (1, 1))
        qpos += range(model.jnt_qposadr[joint], model.jnt_qposadr[joint] + nq)
        qvel += range(model.jnt_dofadr[joint], model.jnt_dofadr[joint] + nv)
    return np.array(qpos, dtype=int), np.array(qvel, dtype=int)


def fingerprint(name: str, reuse: bool = True) -> dict[str, Any]:
    """The fingerprint of trial `name`: steps, checkpoints, final hash and the JSON result.
    reuse: run on this process's environment for the condition (False: on a new one)."""
    from sitrobot.tasks.cleanup_rescue import trial
    from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

    keywords, (entropy, spawn_key), answer = TRIALS[name]
    recorder = _Recorder()
    stdin = io.StringIO(answer) if answer is not None else None
    seed = np.random.SeedSequence(entropy, spawn_key=spawn_key)
    result = trial.run_trial(TrialConfig(**keywords), seed, recorder, stdin=stdin, stdout=io.StringIO(),
                             reuse=reuse)
    result.pop("wall_time_s")
    qpos, qvel = in_play(recorder.model, result)
    sha = hashlib.sha256()
    checkpoints = []
    for step, (time, q, v, ctrl) in enumerate(recorder.states, start=1):
        for array in (np.array([time]), q[qpos], v[qvel], ctrl):
            sha.update(np.ascontiguousarray(array, dtype=np.float64).tobytes())
        if step % CHECKPOINT_EVERY == 0:
            checkpoints.append(sha.hexdigest()[:16])
    return {
        "steps": len(recorder.states),
        "checkpoints": checkpoints,
        "final": sha.hexdigest(),
        "result": json.loads(json.dumps(result)),  # as stored: tuples become lists
    }


def _assert_matches(now: dict[str, Any], stored: dict[str, Any]) -> None:
    assert now["result"] == stored["result"]
    assert now["steps"] == stored["steps"]
    assert now["checkpoints"] == stored["checkpoints"]
    assert now["final"] == stored["final"]


@pytest.mark.parametrize("name", sorted(TRIALS))
def test_trajectory_matches_the_stored_fingerprint(name):
    _assert_matches(fingerprint(name), json.loads(STORE.read_text())[name])


def test_a_reused_environment_gives_the_same_trajectories():
    """Two trials of one condition, with different counts and strategies, back to back on one
    environment (whatever ran before in this process), then the first again."""
    stored = json.loads(STORE.read_text())
    for name in ("dependent-situation-v2-h4", "dependent-max_own-v3-h4", "dependent-situation-v2-h4"):
        _assert_matches(fingerprint(name), stored[name])


def test_a_new_environment_gives_the_same_trajectory():
    name = "independent-max_own-v3-h2"
    _assert_matches(fingerprint(name, reuse=False), json.loads(STORE.read_text())[name])


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit(f"usage: {sys.argv[0]} --write  (rewrites {STORE.name} from the code as it is now)")
    STORE.parent.mkdir(exist_ok=True)
    STORE.write_text(json.dumps({name: fingerprint(name) for name in sorted(TRIALS)}, indent=1) + "\n")
    print(f"wrote {STORE}")
