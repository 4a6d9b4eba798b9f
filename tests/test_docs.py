"""Every ```python block of README.md and docs/*.md runs as pasted, and every relative link resolves.

Each block runs on its own in a fresh interpreter (`python block.py`, in an empty temporary folder), so a
block that leans on a name or an import from an earlier block fails here as it would for a reader who
pastes it alone. A block may opt out only with a first line `# not run by the docs test: <reason>`
(something a test cannot do: a browser, a display, minutes of physics); the reasons are checked to be
given and the opt-outs to stay few.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.M | re.S)
SKIP = re.compile(r"\A# not run by the docs test: (\S.*)")
MAX_SKIPPED = 3  # opting out is for what a test cannot do; a stale block must fail CI
BLOCK_TIMEOUT_S = 300  # seconds; blocks are meant to take seconds, this only catches a hang
LINK = re.compile(r"\]\(([^)\s]+)\)")


def python_blocks() -> list[tuple[str, str]]:
    """(id "page:line", source) of every ```python block, in page order."""
    blocks = []
    for page in PAGES:
        text = page.read_text()
        for match in FENCE.finditer(text):
            line = text.count("\n", 0, match.start()) + 2  # the block's first line of code
            blocks.append((f"{page.relative_to(ROOT)}:{line}", match.group(1)))
    return blocks


BLOCKS = python_blocks()


def test_the_pages_hold_python_blocks():
    # the fence pattern itself can go stale (e.g. a page switching to ~~~): then nothing would be run
    assert len(BLOCKS) >= 8, [name for name, _ in BLOCKS]


def test_opt_outs_are_few_and_give_a_reason():
    skipped = [(name, SKIP.match(source)) for name, source in BLOCKS if source.startswith("# not run")]
    assert all(match for _, match in skipped), f"an opt-out without the exact marker: {skipped}"
    assert len(skipped) <= MAX_SKIPPED, f"too many blocks opt out: {[name for name, _ in skipped]}"


@pytest.mark.parametrize(("name", "source"), BLOCKS, ids=[name for name, _ in BLOCKS])
def test_block_runs_as_pasted(name: str, source: str, tmp_path: Path):
    if SKIP.match(source):
        pytest.skip(SKIP.match(source).group(1))
    script = tmp_path / "block.py"
    script.write_text(source)
    env = {key: value for key, value in os.environ.items() if not key.startswith("PYTEST")}
    env["PYTHONHASHSEED"] = "0"
    result = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True,
                            text=True, timeout=BLOCK_TIMEOUT_S)
    assert result.returncode == 0, f"{name} failed:\n{result.stderr[-3000:]}"


def _links() -> list[tuple[str, str]]:
    links = []
    for page in PAGES:
        for line_number, line in enumerate(page.read_text().splitlines(), 1):
            for target in LINK.findall(line):
                if not re.match(r"[a-z]+:", target) and not target.startswith("#"):
                    links.append((f"{page.relative_to(ROOT)}:{line_number}", target))
    return links


def _tracked() -> set[str] | None:
    try:
        listed = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):  # not a git checkout (e.g. an unpacked sdist)
        return None
    return set(listed.stdout.splitlines())


def test_relative_links_point_at_files_in_the_repository():
    """A link into results/ (git-ignored, made by a run) or a moved file is a broken link for a reader."""
    tracked = _tracked()
    broken = []
    for where, target in _links():
        page = ROOT / where.split(":")[0]
        path = (page.parent / target.split("#")[0]).resolve()
        relative = path.relative_to(ROOT).as_posix() if path.is_relative_to(ROOT) else None
        if relative is None or not path.exists():
            broken.append((where, target))
        elif tracked is not None and path.is_file() and relative not in tracked:
            broken.append((where, f"{target} (not tracked by git)"))
    assert not broken, broken


def test_citation_file_matches_the_package():
    yaml = pytest.importorskip("yaml")
    import tomllib

    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert citation["cff-version"] == "1.2.0" and citation["type"] == "software"
    assert str(citation["version"]) == project["version"] and citation["license"] == project["license"]
    (paper,) = citation["references"]
    assert paper["title"] == "Analyzing Social Situations for Human-Robot Interaction"
    assert [a["family-names"] for a in paper["authors"]] == ["Wagner", "Arkin"]
    venue = (paper["journal"], paper["volume"], paper["issue"], paper["year"])
    assert venue == ("Interaction Studies", 9, "2", 2008)
