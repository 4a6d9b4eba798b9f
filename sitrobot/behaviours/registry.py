"""The behaviour registry: how a robot carries out its action, by name.

A behaviour factory is ``factory(context, robot, action) -> Behaviour``: given the scene's shared
`BehaviourContext`, one robot's name and the action its chooser picked ("cleanup" / "rescue"), it
returns the behaviour that robot runs. A trial chooses one per role by name (`TrialConfig.behaviours`,
a spec's `behaviours`, `sitrobot trial --behaviour operator=push`); a role left at "auto" runs the
paper's rule (`make_behaviours`: a pick-carry each, or one joint carry of a heavy prop by both).

    from sitrobot.behaviours.registry import register_behaviour

    register_behaviour("my_push", MyPush)   # a class whose constructor is (context, robot, action)

A package outside sitrobot registers its behaviours through the entry point group
`sitrobot.behaviours` (each entry point names a factory; its name is the behaviour's), loaded the first
time a name is not found.
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import metadata
from typing import Any

from sitrobot.errors import SitrobotError

ENTRY_POINT_GROUP = "sitrobot.behaviours"
AUTO = "auto"  # the paper's rule: make_behaviours decides (pick-carry, or a joint carry of a heavy prop)

Factory = Callable[[Any, str, str], Any]  # (context, robot name, action) -> Behaviour

_FACTORIES: dict[str, Factory] = {}
_entry_points_loaded = False


def register_behaviour(name: str, factory: Factory, replace: bool = False) -> Factory:
    """Register `factory` as the behaviour `name`; SitrobotError if the name is taken (unless `replace`)."""
    if not isinstance(name, str) or not name or name == AUTO:
        raise SitrobotError(f"a behaviour needs a name other than {AUTO!r}, got {name!r}")
    if not callable(factory):
        raise SitrobotError(f"behaviour {name!r}: the factory must be callable, got {factory!r}")
    if name in _FACTORIES and not replace and _FACTORIES[name] is not factory:
        raise SitrobotError(f"a behaviour named {name!r} is already registered")
    _FACTORIES[name] = factory
    return factory


def behaviour_factory(name: str) -> Factory:
    """The factory registered as `name`; SitrobotError naming the known behaviours."""
    if name not in _FACTORIES:
        _load_entry_points()
    if name not in _FACTORIES:
        raise SitrobotError(f"unknown behaviour {name!r}; known: {', '.join(known_behaviours())}")
    return _FACTORIES[name]


def known_behaviours() -> tuple[str, ...]:
    """"auto" and the registered behaviours' names (entry points included), sorted."""
    _load_entry_points()
    return (AUTO, *sorted(_FACTORIES))


def _load_entry_points() -> None:
    global _entry_points_loaded
    if _entry_points_loaded:
        return
    _entry_points_loaded = True
    for entry in metadata.entry_points(group=ENTRY_POINT_GROUP):
        register_behaviour(entry.name, entry.load(), replace=True)


def _builtins() -> None:
    from sitrobot.behaviours.pick_carry import PickCarry
    from sitrobot.behaviours.push import Push

    register_behaviour("pick_carry", PickCarry)
    register_behaviour("push", Push)


_builtins()

__all__ = ["AUTO", "ENTRY_POINT_GROUP", "Factory", "behaviour_factory", "known_behaviours",
           "register_behaviour"]
