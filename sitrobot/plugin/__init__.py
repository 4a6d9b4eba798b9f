"""Situation analysis inside anyone's dm_control task, without subclassing it.

    from sitrobot.plugin import SituationController, SituationWrapper

    controller = SituationController(situation, {"left": push_left, "right": push_right}, period_s=0.1)
    env = SituationWrapper(suite.load("cartpole", "balance"), controller)
    timestep = env.reset()
    while not timestep.last():
        timestep = env.step()          # the behaviour situation analysis chose acts
        timestep.observation["situation_area"]

* `SituationController`: the user's situation function (state -> OutcomeMatrix), one behaviour per
  robot action, optional mapping / fixed transformation / hooks; decides every `period_s` seconds.
* `SituationWrapper`: a dm_env wrapper for suite and composer environments (single- or multi-agent)
  that acts through controllers and adds each decision to the observation.
* `observe_decisions`: adds the decision to a composer task's own observables.
* `DecisionRecord`: what hooks receive; `decision_arrays` / `decision_specs`: the observation entries,
  `LOCATION_KEYS`, `area_name(code)` and `transformation_name(code)` decode them (docs/plugin.md).

`sitrobot.plugin.soccer` is a worked example on dm_control's locomotion soccer (job kind
`plugin_soccer`, tasks/plugin_soccer.toml). The composer parts import dm_control lazily.
"""

from sitrobot.plugin.controller import DecisionRecord, SituationController
from sitrobot.plugin.encoding import (
    LOCATION_KEYS,
    area_name,
    decision_arrays,
    decision_specs,
    transformation_name,
)


def __getattr__(name: str):
    # dm_env / dm_control only when a wrapper or observables are asked for
    if name == "SituationWrapper":
        from sitrobot.plugin.wrapper import SituationWrapper

        return SituationWrapper
    if name == "observe_decisions":
        from sitrobot.plugin.observables import observe_decisions

        return observe_decisions
    raise AttributeError(f"module 'sitrobot.plugin' has no attribute {name!r}")


__all__ = ["LOCATION_KEYS", "DecisionRecord", "SituationController", "SituationWrapper", "area_name",
           "decision_arrays", "decision_specs", "observe_decisions", "transformation_name"]
