"""The README's "Use it in your own dm_control task" example runs as written."""

import re
from pathlib import Path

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
    # 100 control steps of 0.01 s, a decision every 0.1 s: t = 0, 0.1, ..., 1.0
    assert len(decisions) == 11 and printed[0].startswith("11 ")
    assert decisions[-1].time_s == __import__("pytest").approx(1.0)
    location = namespace["timestep"].observation["situation_location"]
    assert location.shape == (6,) and location[0] == decisions[-1].location.alpha_robot
