"""Things of one kind by name (robots, behaviours, tasks), open to other packages through entry points.

Each extension point keeps one `Registry` and its own small public functions around it
(`sitrobot.world.robots`, `sitrobot.behaviours.registry`, `sitrobot.tasks.registry`): those check what
is registered; this holds the names, refuses a taken one, names the known ones when a name is unknown,
and loads the entry point group the first time a name is not found.

    robots = Registry("robot", "sitrobot.robots", lambda entry: register_robot(entry.load(), replace=True))
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import metadata
from typing import Any, Generic, TypeVar

from sitrobot.errors import SitrobotError

T = TypeVar("T")


class Registry(Generic[T]):
    """Items of one `kind` ("robot", named in errors) by name.

    group: the Python entry point group other packages register through.
    from_entry: registers one of the group's entry points (``metadata.EntryPoint``), through the
        extension point's own checked function.
    """

    def __init__(self, kind: str, group: str, from_entry: Callable[[Any], object]) -> None:
        self.kind = kind
        self.group = group
        self._from_entry = from_entry
        self._items: dict[str, T] = {}
        self.entry_points_loaded = False

    def register(self, name: str, item: T, replace: bool = False) -> T:
        """Keep `item` as `name`; SitrobotError if another item has the name (unless `replace`)."""
        if name in self._items and not replace and self._items[name] != item:
            raise SitrobotError(f"a {self.kind} named {name!r} is already registered")
        self._items[name] = item
        return item

    def get(self, name: str, known: Callable[[], tuple[str, ...]] | None = None) -> T:
        """The item registered as `name`; SitrobotError naming the known ones (`known()`, default
        `names()`)."""
        if name not in self._items:
            self.load_entry_points()
        if name not in self._items:
            names = known() if known is not None else self.names()
            raise SitrobotError(f"unknown {self.kind} {name!r}; known: {', '.join(names)}")
        return self._items[name]

    def names(self) -> tuple[str, ...]:
        """The registered names (entry points included), sorted."""
        self.load_entry_points()
        return tuple(sorted(self._items))

    def load_entry_points(self) -> None:
        """Register the entry point group's items, once per process."""
        if self.entry_points_loaded:
            return
        self.entry_points_loaded = True
        for entry in metadata.entry_points(group=self.group):
            self._from_entry(entry)
