"""What a physical trial teaches a delivery posterior: which object each robot went for, and whether it
arrived.

A trial's result holds, per robot, the object its behaviour went for, that object's class (its prop
category) and whether it lies in its class's goal zone at the end (`sent_for`). Nothing else is taken
from the trial: a robot that found no object of its class sent for nothing and teaches nothing, and an
object both robots went for (a joint carry) is one object. The dependence of the dependent condition is
not written anywhere here: a lone robot's heavy object does not arrive because the robot could not lift
it, and a matching pair's does because the two carried it together.

    result = run_trial(config, seed)
    posterior.update(deliveries(result))
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from sitrobot.tasks.cleanup_rescue.domain import ROLES


def sent_for(task: Any, physics: Any, state: Any = None) -> dict[str, dict[str, Any] | None]:
    """Per robot: {"object": its prop's name, "class": "victim" | "hazard", "delivered": arrived in its
    goal zone now}, or None when its behaviour went for no object; in round `state` (a RoundState,
    default the current round)."""
    from sitrobot.tasks.cleanup_rescue.task import prop_name

    out: dict[str, dict[str, Any] | None] = {}
    for role in ROLES:
        prop = task.target(role, state)
        out[role] = None if prop is None else {
            "object": prop_name(prop), "class": prop.category,
            "delivered": bool(task.arrived(physics, role, state)),
        }
    return out


def deliveries(result: dict[str, Any]) -> Any:
    """The `Deliveries` of one trial's result (its condition, both actions and `sent_for`)."""
    from sitrobot.situation import Deliveries

    objects = {role: result["sent_for"][role] for role in ROLES if result["sent_for"].get(role)}
    return Deliveries.from_trial(
        result["condition"], result["robot_action"], result["operator_action"],
        sent_for={key: [(o["object"], o["class"])] for key, o in objects.items()},
        delivered=sorted({o["object"] for o in objects.values() if o["delivered"]}),
    )


def learn(posterior: Any, results: Iterable[dict[str, Any]]) -> int:
    """Update `posterior` with every completed trial of `results`, in order; the number used (a trial
    that failed or stopped with an error is no evidence of what the action pair delivers)."""
    used = 0
    for result in results:
        if result.get("status") == "ok":
            posterior.update(deliveries(result))
            used += 1
    return used
