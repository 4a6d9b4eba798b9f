"""Decisions as composer observables: `observe_decisions(env, controller, entity)`.

For composer tasks the decision can be part of the task's own observation, next to the entity's other
observables, without touching the task's code: the four entries of `sitrobot.plugin.encoding` are
added to an entity (the task's root entity, or e.g. a soccer player's walker, whose observables are that
player's observation) as `observable.Generic` callables of physics. The controller decides inside them
when its period has passed; an agent loop then gets the same decision's action from
``controller.act(env.physics.time(), env.physics)``. Episode starts reset the controller through the
environment's extra hooks (a `controller.reset()` of your own right after `env.reset()` then changes
nothing: the decision on the episode's first state is made and counted once).
"""

from __future__ import annotations

from typing import Any

from dm_control import composer
from dm_control.composer.observation import observable

from sitrobot.errors import UsageError

from .controller import SituationController
from .encoding import decision_arrays


def observe_decisions(env: composer.Environment, controller: SituationController, entity: Any = None,
                      prefix: str = "situation") -> tuple[str, ...]:
    """Add `controller`'s decision to `entity`'s observables (default: the task's root entity).

    Must be called before the environment's first `reset()` (or on an environment that recompiles its
    model every episode, as composer does by default). `controller.reads` must be ``"physics"``:
    observables see only physics. Returns the names of the added observables.
    """
    if not isinstance(env, composer.Environment):
        raise UsageError(f"observe_decisions needs a dm_control composer.Environment, got "
                         f"{type(env).__name__}; for suite environments use SituationWrapper")
    if controller.reads != "physics":
        raise UsageError(f"{controller.name}: composer observables see only physics; build the controller "
                         "with reads='physics' (or use SituationWrapper for reads='observation')")
    # The observation updater is built when the model is compiled: an environment that never recompiles
    # and was already reset would silently ignore the new observables.
    if not getattr(env, "_mjcf_never_compiled", True) and not getattr(env, "_recompile_mjcf_every_episode",
                                                                      True):
        raise UsageError("observe_decisions must be called before the environment's first reset() "
                         "(this environment does not recompile its model between episodes)")
    entity = entity if entity is not None else env.task.root_entity
    live = {"episode": False}

    def _before_compile(random_state: Any) -> None:
        # the updater's first read happens at compile time, before the episode is initialised
        live["episode"] = False

    def _start_episode(physics: Any, random_state: Any) -> None:
        controller.start_episode()
        live["episode"] = True

    env.add_extra_hook("initialize_episode_mjcf", _before_compile)
    env.add_extra_hook("initialize_episode", _start_episode)

    def entry(key: str):
        def read(physics: Any) -> Any:
            record = controller.decision(float(physics.time()), physics) if live["episode"] else None
            return decision_arrays(record, controller.mapping, prefix)[key]

        return read

    names = tuple(decision_arrays(None, controller.mapping, prefix))
    for name in names:
        entity.observables.add_observable(name, observable.Generic(entry(name)))
    return names
