"""The README's "Use it in your own dm_control task" example runs as written."""

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"
HEADING = "## Use it in your own dm_control task"


def readme_example() -> str:
    text = README.read_text()
    assert HEADING in text, f"README.md lacks the section {HEADING!r}"
    section = text.split(HEADING, 1)[1].split("\n## ", 1)[0]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    assert match, "the section has no ```python block"
    return match.group(1)


def test_readme_example_runs_as_written(capsys):
    namespace: dict = {}
    exec(compile(readme_example(), str(README), "exec"), namespace)
    printed = capsys.readouterr().out.splitlines()
    decisions = namespace["decisions"]
    # 500 control steps of 0.01 s, a decision every 0.02 s: t = 0, 0.02, ..., 5.0
    assert len(decisions) == 251 and printed[0].startswith("251 ")
    assert decisions[-1].time_s == pytest.approx(5.0)
    # as the README says: both areas occur, each with the paper's transformation
    assert {(d.area, d.transformation) for d in decisions} == {("l_hh", "max_joint"), ("l_l", "max_own")}
    # in both areas the cart pushes the way the pole leans: cell (right, left) holds catch = 5 * lean
    for d in decisions:
        catch = d.matrix.robot[0, 1]
        if catch != 0:
            assert d.behaviour == ("right" if catch > 0 else "left")
    location = namespace["timestep"].observation["situation_location"]
    # alpha_R, alpha_H, beta, gamma_star, delta: every entry bounded (eq. 3's gamma is not)
    last = decisions[-1].location
    assert location.shape == (5,) and location[0] == pytest.approx(last.alpha_robot)
    assert location[3] == pytest.approx(last.gamma_star) and -1 <= location[3] <= 1
