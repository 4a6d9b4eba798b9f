"""Every sitrobot name docs/interfaces.md cites exists: the contracts page must not name stale code.

Two checks over the page's `code spans`: a dotted `sitrobot.a.b.c` must import and resolve attribute by
attribute; a bare constant (`UPPER_CASE`) or class name (`CamelCase`) must be defined somewhere in
`sitrobot/` (read with `ast`), unless it is one of the few outside names the page cites on purpose.
"""

from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "interfaces.md"
SPAN = re.compile(r"`([^`\n]+)`")
DOTTED = re.compile(r"(?<![\w.])(sitrobot(?:\.\w+)+)")
BARE = re.compile(r"[A-Z][A-Z0-9_]{2,}|[A-Z][a-z0-9]+[A-Z]\w*")
OUTSIDE = {"MUJOCO_GL", "SeedSequence", "TYPE_CHECKING"}  # an environment variable, numpy's, typing's


def spans() -> list[str]:
    """The page's code spans outside its fenced blocks (the python blocks run in tests/test_docs.py)."""
    prose = re.sub(r"^```.*?^```", "", PAGE.read_text(), flags=re.M | re.S)
    return SPAN.findall(prose)


def defined_names() -> set[str]:
    """Every name a sitrobot module defines: functions, classes, assigned names and attributes."""
    names: set[str] = set()
    for path in (ROOT / "sitrobot").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                names.add(node.name)
            targets = node.targets if isinstance(node, ast.Assign) else (
                [node.target] if isinstance(node, ast.AnnAssign) else [])
            for target in targets:
                for part in ast.walk(target):
                    if isinstance(part, ast.Name):
                        names.add(part.id)
                    elif isinstance(part, ast.Attribute):
                        names.add(part.attr)
    return names


def resolves(dotted: str) -> bool:
    """Whether `sitrobot.a.b.c` imports (the longest module prefix) and its rest are attributes."""
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        try:
            target = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for attribute in parts[k:]:
            if not hasattr(target, attribute):
                return False
            target = getattr(target, attribute)
        return True
    return False


def test_the_page_cites_many_sitrobot_names():
    cited = {name for span in spans() for name in DOTTED.findall(span)}
    assert len(cited) >= 20, sorted(cited)


def entry_point_groups() -> set[str]:
    """The Python entry point groups sitrobot reads (cited by name; they are no modules)."""
    from sitrobot.world import robots

    return {robots.ENTRY_POINT_GROUP}


def test_every_dotted_sitrobot_name_resolves():
    cited = sorted({name for span in spans() for name in DOTTED.findall(span)} - entry_point_groups())
    assert [name for name in cited if not resolves(name)] == []


def test_every_constant_and_class_cited_is_defined():
    defined = defined_names()
    cited = set()
    for span in spans():
        head = re.split(r"[(\s=\[,]", span.strip(), maxsplit=1)[0]
        if BARE.fullmatch(head):
            cited.add(head)
    assert sorted(cited - defined - OUTSIDE) == []


def test_the_checks_catch_stale_names():
    assert not resolves("sitrobot.world.robot.WHEEL_RADIUS_M") and resolves("sitrobot.world.robot.RobotSpec")
    assert "WHEEL_RADIUS_M" not in defined_names() and "WHEELED_MANIPULATOR" in defined_names()
