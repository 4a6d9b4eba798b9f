"""The JSON of a trial's rounds: what each round perceived, chose, delivered and earned.

A round's record is frozen when the round ends (both robots back at staging, or the time limit), so a
later round cannot change it; its outcomes come from where the round's objects lay at that moment.
A one-round trial of a strategy that learns nothing keeps the paper's single-interaction result: its
top-level keys are round 1's and no `rounds` list is added; every other trial adds `rounds` (one record
per round), `totals` (summed over the rounds) and `ended` (why no further round was played).
"""

from __future__ import annotations

import math
from typing import Any

# The top-level keys of a trial's result that describe its first round, as a one-round trial always had.
FIRST_ROUND_KEYS = (
    "perceived", "matrices", "location_tuple", "location", "transformation", "robot_action",
    "operator_action", "joint_carry", "targets", "delivered", "arrived", "outcome", "failures", "behaviours",
)
OPTIONAL_FIRST_ROUND_KEYS = ("capabilities",)  # at the top level too, when round 1 has them


def round_record(task, physics, state) -> dict[str, Any]:
    """The JSON of round `state` of `task`, its outcomes as the objects lie now.

    task: a physical task with `roles` (its robots' names), `outcomes`, `delivered`, `target`,
        `arrived` and `failures` (as `sitrobot.tasks.cleanup_rescue.task.CleanupRescue` has)."""
    roles = tuple(task.roles)
    chosen = state.chosen
    choice = chosen.choice if chosen is not None else None
    decision = choice.decision if choice is not None else None
    outcomes = task.outcomes(physics, state)
    in_zones = task.delivered(physics)
    record: dict[str, Any] = {
        "round": state.number,
        "started_s": state.started_s,
        "ended_s": float(physics.data.time),
        "perceived": {"victims": state.perceived.get("victim"), "hazards": state.perceived.get("hazard")},
        "matrices": {
            "figure1": choice.matrix.to_dict() if choice else None,
            "effective": decision.effective.tolist() if decision is not None else None,
        },
        "location_tuple": decision.location.to_dict() if decision is not None else None,
        "location": decision.area if decision is not None else None,
        "transformation": decision.transformation if decision is not None else None,
        "robot_action": choice.robot_action if choice else None,
        "operator_action": choice.operator_action if choice else None,
        "operator_type": chosen.operator_type if chosen is not None else None,
        "joint_carry": state.joint_carry,
        "targets": {name: _name(task.target(name, state)) for name in roles},
        # what this round brought into the goal zones (objects already there stay there)
        "delivered": {k: in_zones[k] - state.in_zones.get(k, 0) for k in in_zones},
        "arrived": {name: task.arrived(physics, name, state) for name in roles},
        "outcome": {name: outcomes[name] for name in roles},
        "failures": task.failures(state),
        "behaviours": {name: behaviour_summary(state.behaviours.get(name)) for name in roles},
    }
    if chosen is not None and chosen.belief is not None:
        record["belief"] = chosen.belief
    if state.view is not None and state.view.capabilities is not None:
        record["capabilities"] = state.view.capabilities  # what each robot could do (robots that differ)
    return record


def lists_rounds(config) -> bool:
    """Whether a trial of `config` reports its rounds (all but the paper's single interactions)."""
    from sitrobot.interaction.strategies import PARTNER_MODELS

    return config.rounds > 1 or config.strategy in PARTNER_MODELS


def totals(records: list[dict[str, Any]]) -> dict[str, Any]:
    """Deliveries and outcomes summed over the rounds."""
    return {
        "rounds": len(records),
        "delivered": {k: sum(int(r["delivered"][k]) for r in records) for k in ("victims", "hazards")},
        "outcome": {k: sum(float(r["outcome"][k]) for r in records) for k in ("robot", "operator")},
    }


def trial_rounds(result: dict[str, Any]) -> list[dict[str, Any]]:
    """The round records of a trial's result; a one-round result without a `rounds` list gives its
    top-level keys as its one round."""
    if "rounds" in result:
        return list(result["rounds"])
    return [{"round": 1, **{k: result.get(k) for k in FIRST_ROUND_KEYS},
             **{k: result[k] for k in OPTIONAL_FIRST_ROUND_KEYS if k in result}}]


def _name(prop) -> str | None:
    """A prop entity's name in the scene (its attachment prefix), or None."""
    return None if prop is None else str(prop.mjcf_model.model)


def behaviour_summary(behaviour) -> dict[str, Any] | None:
    """The behaviour's own JSON summary (object, success, failure, attempts, slip, transitions)."""
    return None if behaviour is None else strict_json(behaviour.summary())


def strict_json(value: Any) -> Any:
    """`value` with NaN and infinities as None (strict JSON has no NaN; e.g. an unfinished time)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: strict_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict_json(v) for v in value]
    return value
