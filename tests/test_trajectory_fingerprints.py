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
them; `test_a_new_environment_gives_the_same_trajectory` runs one on a new environment. They run, as
an experiment's trials do, on a scene compiled without its draw-only geoms; two run on the full scene
too, which is what a video or the console renders, and must hash the same.

Bit-exact hashes belong to the numerics that produced them: the MuJoCo and numpy versions and the CPU
kernels that MuJoCo's SIMD paths and OpenBLAS pick (`OPENBLAS_CORETYPE` changes the kernel, and so the
last bits of the IK's linear algebra). The store keys each set of fingerprints by `numerics_key()`; where
no stored set matches (another MuJoCo, as `make test-latest` may install, or another CPU), the tests say
so and check determinism only: the same trial twice, and a reused environment against a new one.

Only a change meant to alter the robots' motion may rewrite the stored sets, and its commit says why;
`--write` replaces every stored set by this machine's (`--add` keeps the others, for a new lock or CPU):

    .venv/bin/python tests/test_trajectory_fingerprints.py --write
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import platform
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


def numerics_key() -> str:
    """What decides a trajectory's last bits here: library versions, CPU features and BLAS kernel."""
    import mujoco

    try:  # numpy's runtime CPU dispatch table (private, so read defensively)
        from numpy._core._multiarray_umath import __cpu_features__ as cpu
    except ImportError:
        cpu = {}
    simd = [name for name in ("AVX2", "FMA3", "AVX512F", "AVX512_SKX", "AVX512_ICL") if cpu.get(name)]
    return (f"mujoco {mujoco.__version__}, numpy {np.__version__}, {platform.machine()} "
            f"{'+'.join(simd) or 'no-avx'}, openblas {os.environ.get('OPENBLAS_CORETYPE', 'auto')}")


def stored() -> dict[str, Any] | None:
    """The stored fingerprints of this machine's numerics, or None where none were recorded."""
    return json.loads(STORE.read_text()).get(numerics_key())


class _Recorder:
    """A trial recorder (`capture(physics, overlay)` once per control step) keeping the state."""

    renders = False  # the trial then runs, as an experiment's do, on a scene without draw-only geoms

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


def fingerprint(name: str, reuse: bool = True, visuals: bool | None = None) -> dict[str, Any]:
    """The fingerprint of trial `name`: steps, checkpoints, final hash and the JSON result.
    reuse: run on this process's environment for the condition (False: on a new one).
    visuals: True runs it on the scene with its draw-only geoms (default: without, as experiments)."""
    from sitrobot.tasks.cleanup_rescue import trial
    from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

    keywords, (entropy, spawn_key), answer = TRIALS[name]
    recorder = _Recorder()
    stdin = io.StringIO(answer) if answer is not None else None
    seed = np.random.SeedSequence(entropy, spawn_key=spawn_key)
    result = trial.run_trial(TrialConfig(**keywords), seed, recorder, stdin=stdin, stdout=io.StringIO(),
                             reuse=reuse, visuals=visuals)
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


def _reference(name: str) -> dict[str, Any]:
    """The stored fingerprint of `name` for these numerics, or (where none is stored) the same trial run
    again on a new environment: then the test checks determinism only, and says so."""
    store = stored()
    if store is not None:
        return store[name]
    print(f"no stored fingerprints for {numerics_key()}: checking determinism only")
    return fingerprint(name, reuse=False)


@pytest.mark.parametrize("name", sorted(TRIALS))
def test_trajectory_matches_the_stored_fingerprint(name):
    _assert_matches(fingerprint(name), _reference(name))


def test_a_reused_environment_gives_the_same_trajectories():
    """Two trials of one condition, with different counts and strategies, back to back on one
    environment (whatever ran before in this process), then the first again."""
    first, second = "dependent-situation-v2-h4", "dependent-max_own-v3-h4"
    reference = {name: _reference(name) for name in (first, second)}
    for name in (first, second, first):
        _assert_matches(fingerprint(name), reference[name])


def test_a_new_environment_gives_the_same_trajectory():
    name = "independent-max_own-v3-h2"
    reference = stored()[name] if stored() is not None else fingerprint(name)  # reused, as below is not
    _assert_matches(fingerprint(name, reuse=False), reference)


@pytest.mark.parametrize("name", ["independent-max_own-v3-h2", "dependent-situation-v2-h4"])
def test_the_scene_with_its_draw_only_geoms_gives_the_same_trajectory(name):
    # what renders (a video, the console) runs on the full scene; the experiments on one without the
    # geoms that only draw (sitrobot.world.physics_only): the same trial, bit for bit
    _assert_matches(fingerprint(name, visuals=True), _reference(name))


def test_the_store_names_the_numerics_of_each_set():
    store = json.loads(STORE.read_text())
    assert store and all(key.startswith("mujoco ") for key in store)
    assert all(set(fingerprints) == set(TRIALS) for fingerprints in store.values())


if __name__ == "__main__":
    if sys.argv[1:] not in (["--write"], ["--add"]):
        sys.exit(f"usage: {sys.argv[0]} --write | --add  (this machine's fingerprints into {STORE.name}: "
                 "--write replaces every stored set, --add keeps the other numerics' sets)")
    STORE.parent.mkdir(exist_ok=True)
    kept = json.loads(STORE.read_text()) if sys.argv[1] == "--add" and STORE.exists() else {}
    kept[numerics_key()] = {name: fingerprint(name) for name in sorted(TRIALS)}
    STORE.write_text(json.dumps(kept, indent=1, sort_keys=True) + "\n")
    print(f"wrote {STORE} for {numerics_key()}")
