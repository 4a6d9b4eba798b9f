"""The cleanup-and-rescue task by name (`sitrobot.tasks.registry`: "cleanup_rescue"), on the shared runner.

Its parameters are `TrialConfig`'s fields, as a spec or `--param` writes them (`victims = [1, 6]`,
`robots = { operator = "long_arm" }`); its trial is `sitrobot.tasks.cleanup_rescue.trial.run_trial`, so a
trial run by name leaves the record `sitrobot trial` prints for the same configuration and seed:

    sitrobot task cleanup_rescue --seed 3 --param condition=dependent --video trial.mp4
    [[job]]
    kind = "task"
    params = { task = "cleanup_rescue", trials = 4, task_params = { strategy = "max_own" } }

A person as the operator (prompt, web, web-drive) needs `sitrobot trial` or `sitrobot experiment cleanup`,
which hand the trial its console; the Figure 8 experiment (four conditions, summary.json, figure8.png)
stays `sitrobot experiment cleanup`.
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

NAME = "cleanup_rescue"
PARAMS = tuple(f.name for f in fields(TrialConfig))  # the task's parameters, in TrialConfig's order


def check(params: dict[str, Any]) -> dict[str, Any]:
    """The parameters as `TrialConfig.to_dict` writes them (its defaults left out), checked by
    `TrialConfig`; UsageError naming a bad or unknown one, or an operator that needs a person."""
    from sitrobot.interaction.operators import is_interactive

    unknown = sorted(set(params) - set(PARAMS))
    if unknown:
        raise UsageError(f"task {NAME!r}: unknown parameter(s) {unknown}; known: {', '.join(PARAMS)}")
    try:
        config = TrialConfig(**params)
    except UsageError as error:
        raise UsageError(f"task {NAME!r}: {error}") from None
    if is_interactive(config.operator):
        raise UsageError(f"task {NAME!r}: operator {config.operator!r} is a person, who needs the console of "
                         f"`sitrobot trial` or `sitrobot experiment cleanup`")
    checked = config.to_dict()
    if checked.get("partner_prior") is not None:
        # as given: normalising a normalised prior again moves it by a rounding error, and the trial must
        # hold the very prior TrialConfig(**params) holds
        checked["partner_prior"] = dict(params["partner_prior"])
    return checked


def run_trial(params: dict[str, Any], seed: np.random.SeedSequence | int, recorder=None) -> dict[str, Any]:
    """One interaction from `seed`: the result of `sitrobot trial` for `TrialConfig(**params)`; `recorder`,
    a `VideoRecorder`, captures every control step."""
    from sitrobot.tasks.cleanup_rescue.trial import run_trial as run

    return run(TrialConfig(**check(dict(params))), seed, recorder)


def describe(result: dict[str, Any]) -> str:
    """One trial's result in a line for people (`sitrobot trial` prints the whole of it)."""
    delivered, outcome = result["delivered"], result["outcome"]
    return (f"{result['condition']} condition, strategy {result['strategy']}: {result['location']} -> "
            f"{result['transformation']}; robot {result['robot_action']}, "
            f"operator {result['operator_action']}; "
            f"delivered: victims {delivered['victims']}, hazards {delivered['hazards']}; outcome robot "
            f"{outcome['robot']:g}, operator {outcome['operator']:g}; status {result['status']}")


def totals(records: list[dict[str, Any]]) -> dict[str, float]:
    """Victims rescued, hazards cleaned and both robots' net outcome, summed over the trials (each trial's
    every round: its `totals` when it played more than one)."""
    whole = [r.get("totals", r) for r in records]
    return {
        "victims_rescued": sum(int(r["delivered"]["victims"]) for r in whole),
        "hazards_cleaned": sum(int(r["delivered"]["hazards"]) for r in whole),
        "net_outcome": sum(float(r["outcome"]["robot"]) + float(r["outcome"]["operator"]) for r in whole),
    }


__all__ = ["NAME", "PARAMS", "check", "describe", "run_trial", "totals"]
