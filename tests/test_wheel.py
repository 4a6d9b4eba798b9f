"""The wheel built from this checkout runs anywhere: installed into a fresh venv with only its locked
dependencies, from a folder outside the checkout, it runs a physical trial, writes its video, runs a bundled
spec by name and makes the Gymnasium environment by Gymnasium's "module:id" form.

Offline: the wheel is built by uv (a standard PEP 517 front end) with the locked setuptools, and the fresh
venv gets the lock's pinned, hash-checked wheels of exactly what the wheel requires (its `envs` extra
included) from uv's cache, which `make install` filled.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tomllib
import zipfile
from email.parser import Parser
from importlib import metadata
from pathlib import Path

import imageio_ffmpeg
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from uv import find_uv_bin

ROOT = Path(__file__).resolve().parents[1]
LOCK = ROOT / "requirements.lock"
TIMEOUT_S = 300  # per command; each takes seconds, this only catches a hang
EXTRAS = ("envs",)  # the wheel is installed as sitrobot[envs]: the Gymnasium / PettingZoo environments


def _run(command: list[str], cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    result = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=TIMEOUT_S)
    assert result.returncode == 0, f"{' '.join(command)} exited {result.returncode}:\n{result.stderr[-3000:]}"
    return result


def _outside_env() -> dict[str, str]:
    """The environment for commands of the fresh venv: nothing that points Python at the checkout."""
    drop = ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "PYTEST_")
    return {key: value for key, value in os.environ.items() if not key.startswith(drop)}


def _wheel_requirements(wheel: Path) -> list[str]:
    with zipfile.ZipFile(wheel) as archive:
        name = next(n for n in archive.namelist() if n.endswith(".dist-info/METADATA"))
        return Parser().parsestr(archive.read(name).decode()).get_all("Requires-Dist") or []


def _needed(requirements: list[str], extras: tuple[str, ...]) -> set[str]:
    """The distributions these requirements pull in, transitively, as this venv (the lock) resolves them."""
    needed: set[str] = set()
    todo = [(Requirement(text), extras) for text in requirements]
    while todo:
        requirement, parent_extras = todo.pop()
        if requirement.marker is not None and not any(
            requirement.marker.evaluate({"extra": extra}) for extra in ("", *parent_extras)
        ):
            continue
        name = canonicalize_name(requirement.name)
        key = f"{name}[{','.join(sorted(requirement.extras))}]"
        if key in needed:
            continue
        needed |= {key, name}
        todo += [(Requirement(text), tuple(requirement.extras))
                 for text in metadata.distribution(name).requires or []]
    return {key for key in needed if "[" not in key}


def _lock_subset(names: set[str], path: Path) -> Path:
    """The lock's entries (pins and hashes) for `names` only, written to `path`."""
    entries = re.split(r"\n(?=\S)", LOCK.read_text())
    kept = [entry for entry in entries
            if (match := re.match(r"([A-Za-z0-9._-]+)==", entry)) and canonicalize_name(match[1]) in names]
    found = {canonicalize_name(entry.split("==")[0]) for entry in kept}
    assert found == names, f"the lock lacks {sorted(names - found)}"
    path.write_text("\n".join(kept) + "\n")
    return path


def _decoded_frames(path: Path) -> int:
    reader = imageio_ffmpeg.read_frames(str(path))
    next(reader)  # the stream's metadata
    return sum(1 for _ in reader)


def test_the_built_wheel_runs_a_trial_a_video_a_bundled_spec_and_the_gym_env_outside_the_checkout(tmp_path):
    uv = find_uv_bin()
    dist, venv, work = tmp_path / "dist", tmp_path / "venv", tmp_path / "work"
    work.mkdir()
    assert not work.resolve().is_relative_to(ROOT)

    # the standard build: an sdist, then the wheel built from that sdist
    _run([uv, "build", "--offline", "--no-build-isolation", "--python", sys.executable, "--out-dir",
          str(dist), str(ROOT)], cwd=ROOT)
    (wheel,) = dist.glob("sitrobot-*.whl")
    assert len(list(dist.glob("sitrobot-*.tar.gz"))) == 1

    # it holds every model file, spec and console asset of the checkout
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
    shipped = {f"sitrobot/_data/{path.relative_to(ROOT)}" for folder in ("models", "tasks")
               for path in (ROOT / folder).rglob("*") if path.is_file()}
    shipped |= {f"sitrobot/{path.relative_to(ROOT / 'sitrobot')}"
                for path in (ROOT / "sitrobot" / "console" / "assets").iterdir()}
    assert shipped <= names, sorted(shipped - names)

    # a fresh venv: the locked versions of what the wheel requires, then the wheel alone
    _run([uv, "venv", "--offline", "--quiet", "--python", sys.executable, str(venv)], cwd=tmp_path)
    python, sitrobot = venv / "bin" / "python", venv / "bin" / "sitrobot"
    lock = _lock_subset(_needed(_wheel_requirements(wheel), EXTRAS), tmp_path / "needed.lock")
    _run([uv, "pip", "sync", "--offline", "--quiet", "--python", str(python), "--require-hashes", str(lock)],
         cwd=tmp_path)
    _run([uv, "pip", "install", "--offline", "--quiet", "--no-deps", "--python", str(python), str(wheel)],
         cwd=tmp_path)
    env = _outside_env()
    where = _run([str(python), "-c", "import sitrobot; print(sitrobot.__file__)"], work, env).stdout
    assert Path(where.strip()).is_relative_to(venv), where

    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert _run([str(sitrobot), "--version"], work, env).stdout.strip() == f"sitrobot {version}"

    # a physical trial with its video
    trial = _run([str(sitrobot), "trial", "--victims", "1", "--hazards", "1", "--seed", "1", "--json",
                  "--video", "trial.mp4", "--width", "160", "--height", "120", "--fps", "5"], work, env)
    result = json.loads(trial.stdout)
    assert result["victims"] == 1 and result["hazards"] == 1 and result["seed"] == 1
    assert _decoded_frames(work / "trial.mp4") > 10

    # a bundled spec, by its name, listed by --list; its results land in the working folder
    listed = _run([str(sitrobot), "run", "--list"], work, env).stdout
    assert re.search(r"^paper\s", listed, re.M) and re.search(r"^figure1\s", listed, re.M), listed
    summary = json.loads(_run([str(sitrobot), "run", "figure1", "--json"], work, env).stdout)
    assert summary["kind"] == "figure1_sweep" and (work / "results" / "figure1").is_dir()

    # Gymnasium's "module:id" form in a fresh interpreter; PettingZoo's env from the same import
    _run([str(python), "-c",
          "import gymnasium as gym\n"
          "env = gym.make('sitrobot.envs:sitrobot/CleanupRescue-v0')\n"
          "observation, info = env.reset(seed=0)\n"
          "assert observation.shape == env.observation_space.shape\n"
          "from sitrobot.envs import CleanupRescueParallelEnv\n"
          "assert CleanupRescueParallelEnv().possible_agents == ['robot', 'operator']\n"], work, env)

    # the wheel imported as a zip (no folder on disk): the models are still found and compile
    _run([str(python), "-c",
          f"import sys; sys.path.insert(0, {str(wheel)!r})\n"
          "import mujoco, sitrobot\n"
          "assert sitrobot.__file__.startswith(sys.path[0])\n"
          "from sitrobot.resources import model_path\n"
          "mujoco.MjModel.from_xml_path(str(model_path('wheeled_manipulator', 'scene.xml')))\n"], work, env)
