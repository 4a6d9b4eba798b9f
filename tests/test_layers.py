"""The imports of `sitrobot/` point down the layers written once in docs/interfaces.md, without circles.

Every `import` / `from ... import` of every module is read with `ast` (module level, inside functions
and under `TYPE_CHECKING` alike: a lazy import is still a dependency), resolved to the sitrobot module
it names (`from sitrobot.world import scene` is `sitrobot.world.scene`), and checked against the
```layers block of docs/interfaces.md.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "sitrobot"
BLOCK = re.compile(r"^```layers[ \t]*\n(.*?)^```[ \t]*$", re.M | re.S)


def layers() -> list[tuple[str, list[str]]]:
    """(layer name, module prefixes) bottom first, from docs/interfaces.md."""
    match = BLOCK.search((ROOT / "docs" / "interfaces.md").read_text())
    assert match, "docs/interfaces.md has no ```layers block"
    out = []
    for line in match.group(1).splitlines():
        if line.strip():
            name, _, names = line.partition(":")
            out.append((name.strip(), names.split()))
    return out


def modules() -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package."""
    found = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        found[".".join(parts)] = path
    return found


MODULES = modules()


def imports(name: str) -> set[str]:
    """The sitrobot modules that module `name` imports anywhere in its source."""
    path = MODULES[name]
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            # `from pkg import mod` imports the module pkg.mod; `from mod import name` the module mod
            targets = [f"{source}.{a.name}" if f"{source}.{a.name}" in MODULES else source
                       for a in node.names]
        else:
            continue
        for target in targets:
            while target and target not in MODULES:  # `import a.b.c` names c's module; a.b.c.X its package
                target = target.rpartition(".")[0]
            if target.startswith("sitrobot") and target != name:
                found.add(target)
    return found


GRAPH = {name: imports(name) for name in MODULES}


def layer_of(module: str, table: list[tuple[str, list[str]]]) -> int | None:
    """The index of the layer holding `module` (its longest matching prefix), or None."""
    best: tuple[int, int] | None = None  # (prefix length, layer index)
    for index, (_, prefixes) in enumerate(table):
        for prefix in prefixes:
            matches = module == prefix or (prefix != "sitrobot" and module.startswith(prefix + "."))
            if matches and (best is None or len(prefix) > best[0]):
                best = (len(prefix), index)
    return None if best is None else best[1]


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    counter = 0
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def test_the_walk_sees_lazy_and_relative_imports():
    # the walker itself can go stale: a function-level import must count
    assert "sitrobot.render.gl" in GRAPH["sitrobot"]
    assert "sitrobot.interaction.record" in GRAPH["sitrobot.tasks.cleanup_rescue.task"]  # inside a method
    assert "sitrobot.situation.matrix" in GRAPH["sitrobot.situation"]


def test_circles_are_found():
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert circles({"a": {"b"}, "b": set()}) == []


def test_no_import_circle_in_sitrobot():
    assert circles(GRAPH) == []


def test_every_module_has_a_layer():
    table = layers()
    assert [name for name, _ in table][:2] == ["base", "situation"]
    assert [m for m in sorted(MODULES) if layer_of(m, table) is None] == []


def test_imports_point_down_the_layers():
    table = layers()
    upward = []
    for module, targets in sorted(GRAPH.items()):
        here = layer_of(module, table)
        assert here is not None
        for target in sorted(targets):
            if target == "sitrobot":
                continue  # the package itself (its version, EGL hook): imported before any of its modules
            there = layer_of(target, table)
            assert there is not None
            if there > here:
                upward.append(f"{module} ({table[here][0]}) imports {target} ({table[there][0]})")
    assert upward == []


def test_a_lower_layer_importing_a_task_would_fail():
    # the check itself: a world module importing a task is an upward import
    table = layers()
    world = layer_of("sitrobot.world.scene", table)
    tasks = layer_of("sitrobot.tasks.cleanup_rescue.domain", table)
    assert world is not None and tasks is not None and world < tasks
    assert layer_of("sitrobot.situation.matrix", table) == 1
