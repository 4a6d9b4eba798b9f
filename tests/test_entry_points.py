"""Robots, behaviours and tasks of another package, found through its entry points for real.

A folder holds a tiny module and the `*.dist-info` an installer would write for it (METADATA and
entry_points.txt declaring two robots, one behaviour and one task); a fresh interpreter with that folder
on PYTHONPATH finds each by name through `importlib.metadata`, with nothing patched, and `sitrobot task`
runs the package's task with its robot and its behaviour.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

MODULE = '''"""A package of one's own: a robot variant, a behaviour and a task for sitrobot."""
from sitrobot.behaviours.push import Push
from sitrobot.tasks.registry import TaskSpec
from sitrobot.world.robots import variant

MID_ARM = variant("mid_arm_ep", upper_arm_m=0.38, reach_m=0.57, grasp_window_m=(0.30, 0.78))


def short_arm():
    """An entry point may name a function that returns the robot."""
    return variant("short_arm_ep", upper_arm_m=0.25)


class Shove(Push):
    """Push, under this package's name; its summary says who ran."""

    def summary(self):
        return {**super().summary(), "ran": "sitrobot_ep_demo.Shove"}


RESCUE = TaskSpec("rescue_ep", roles=("robot",), description="rescue_one, from a package",
                  trial="sitrobot.tasks.rescue_one:run_trial", check="sitrobot.tasks.rescue_one:check",
                  describe="sitrobot.tasks.rescue_one:describe")
'''

ENTRY_POINTS = """[sitrobot.robots]
mid_arm_ep = sitrobot_ep_demo:MID_ARM
short_arm_ep = sitrobot_ep_demo:short_arm

[sitrobot.behaviours]
shove_ep = sitrobot_ep_demo:Shove

[sitrobot.tasks]
rescue_ep = sitrobot_ep_demo:RESCUE
"""

FIND = """
import json
from sitrobot.behaviours.registry import behaviour_factory, known_behaviours
from sitrobot.tasks.registry import known_tasks, task_spec
from sitrobot.world.robots import known_robots, robot_spec

print(json.dumps({
    "robots": list(known_robots()), "behaviours": list(known_behaviours()), "tasks": list(known_tasks()),
    "mid_arm": [robot_spec("mid_arm_ep").name, robot_spec("mid_arm_ep").reach_m],
    "short_arm": robot_spec("short_arm_ep").name,
    "shove": behaviour_factory("shove_ep").__module__ + ":" + behaviour_factory("shove_ep").__name__,
    "task": [task_spec("rescue_ep").name, task_spec("rescue_ep").description],
}))
"""


@pytest.fixture(scope="module")
def package(tmp_path_factory) -> Path:
    """A folder as site-packages would hold the package: its module and its dist-info."""
    folder = tmp_path_factory.mktemp("site")
    (folder / "sitrobot_ep_demo.py").write_text(MODULE)
    info = folder / "sitrobot_ep_demo-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: sitrobot-ep-demo\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(ENTRY_POINTS)
    return folder


def _run(package: Path, *args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(package), str(ROOT), env.get("PYTHONPATH")) if p)
    return subprocess.run([sys.executable, *args], env=env, cwd=package, capture_output=True, text=True,
                          timeout=300)


def test_a_fresh_process_finds_the_packages_robots_behaviour_and_task_by_name(package):
    done = _run(package, "-c", FIND)
    assert done.returncode == 0, done.stderr
    found = json.loads(done.stdout)
    assert {"mid_arm_ep", "short_arm_ep", "wheeled_manipulator", "long_arm"} <= set(found["robots"])
    assert {"shove_ep", "push", "pick_carry"} <= set(found["behaviours"])
    assert {"rescue_ep", "rescue_one", "cleanup_rescue"} <= set(found["tasks"])
    assert found["mid_arm"] == ["mid_arm_ep", 0.57] and found["short_arm"] == "short_arm_ep"
    assert found["shove"] == "sitrobot_ep_demo:Shove"
    assert found["task"] == ["rescue_ep", "rescue_one, from a package"]


def test_without_the_package_its_names_are_unknown(tmp_path):
    done = _run(tmp_path, "-c", "from sitrobot.tasks.registry import task_spec; task_spec('rescue_ep')")
    assert done.returncode != 0
    assert "unknown task 'rescue_ep'; known: cleanup_rescue, rescue_one" in done.stderr


def test_sitrobot_task_runs_the_packages_task_with_its_robot_and_behaviour(package):
    done = _run(package, "-m", "sitrobot", "task", "rescue_ep", "--seed", "3", "--param",
                "robot=mid_arm_ep", "--param", "behaviour=shove_ep", "--param", "time_limit_s=5", "--json")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["params"] == {"victims": 1, "behaviour": "shove_ep", "robot": "mid_arm_ep",
                                "time_limit_s": 5}
    assert result["status"] == "ok" and result["behaviour"]["ran"] == "sitrobot_ep_demo.Shove"
    listed = _run(package, "-m", "sitrobot", "task", "--list")
    assert "rescue_ep: rescue_one, from a package" in listed.stdout
