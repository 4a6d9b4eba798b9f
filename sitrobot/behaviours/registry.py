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

import functools
from collections.abc import Callable
from typing import Any

from sitrobot.errors import SitrobotError
from sitrobot.registry import Registry

ENTRY_POINT_GROUP = "sitrobot.behaviours"
AUTO = "auto"  # the paper's rule: make_behaviours decides (pick-carry, or a joint carry of a heavy prop)

Factory = Callable[[Any, str, str], Any]  # (context, robot name, action) -> Behaviour

_FACTORIES: Registry[Factory] = Registry(
    "behaviour", ENTRY_POINT_GROUP, lambda entry: register_behaviour(entry.name, entry.load(), replace=True))


def register_behaviour(name: str, factory: Factory, replace: bool = False) -> Factory:
    """Register `factory` as the behaviour `name`; SitrobotError if the name is taken (unless `replace`)."""
    if not isinstance(name, str) or not name or name == AUTO:
        raise SitrobotError(f"a behaviour needs a name other than {AUTO!r}, got {name!r}")
    if not callable(factory):
        raise SitrobotError(f"behaviour {name!r}: the factory must be callable, got {factory!r}")
    return _FACTORIES.register(name, factory, replace)


def behaviour_factory(name: str) -> Factory:
    """The factory registered as `name`; SitrobotError naming the known behaviours."""
    return _FACTORIES.get(name, known_behaviours)


def known_behaviours() -> tuple[str, ...]:
    """"auto" and the registered behaviours' names (entry points included), sorted."""
    return (AUTO, *_FACTORIES.names())


def _builtins() -> None:
    from sitrobot.behaviours.pick_carry import PickCarry
    from sitrobot.behaviours.push import Push

    register_behaviour("pick_carry", PickCarry)
    register_behaviour("pick_light", functools.partial(PickCarry, heavy=False))  # light props only
    register_behaviour("push", Push)


_builtins()

__all__ = ["AUTO", "ENTRY_POINT_GROUP", "Factory", "behaviour_factory", "known_behaviours",
           "register_behaviour"]
