"""The robot registry: robots by name, and variants of a model declared from it without copying its MJCF.

A robot is a `RobotSpec` (sitrobot.world.robot): its MJCF file, the edit that makes a variant of it, and
the numbers its behaviours depend on. Register one with `register_robot(spec)`; a package outside
sitrobot registers its robots through the entry point group `sitrobot.robots` (each entry point names a
`RobotSpec`, or a function returning one), loaded the first time a name is not found. Trials choose a
robot per role by name (`TrialConfig.robots`, a spec's `robots`, `sitrobot trial --robot`).

    from sitrobot.world.robots import register_robot, variant

    register_robot(variant("my_arm", upper_arm_m=0.40, reach_m=0.60))

`variant` edits the wheeled manipulator's MJCF as loaded (`upper_arm_m`: the shoulder-elbow link, the
forearm moved out with it, the link's mass and inertia scaled with its length); the IK is then solved on
that edited model (`sitrobot.adapters.robot_io.arm_model`), so a variant never needs a copied file.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any

from sitrobot.errors import SitrobotError
from sitrobot.registry import Registry
from sitrobot.world.robot import WHEELED_MANIPULATOR, RobotSpec

ENTRY_POINT_GROUP = "sitrobot.robots"
BASE_UPPER_ARM_M = 0.30  # [m] the wheeled manipulator's shoulder-elbow link (models/wheeled_manipulator)

def _from_entry(entry: Any) -> None:
    """Register an entry point's robot: a RobotSpec, or a function returning one."""
    loaded = entry.load()
    spec = loaded() if callable(loaded) and not isinstance(loaded, RobotSpec) else loaded
    register_robot(spec, replace=True)


_ROBOTS: Registry[RobotSpec] = Registry("robot", ENTRY_POINT_GROUP, _from_entry)


def register_robot(spec: RobotSpec, replace: bool = False) -> RobotSpec:
    """Register `spec` under `spec.name`; SitrobotError if the name is taken (unless `replace`)."""
    if not isinstance(spec, RobotSpec):
        raise SitrobotError(f"a robot is registered as a RobotSpec, got {type(spec).__name__}")
    return _ROBOTS.register(spec.name, spec, replace)


def robot_spec(name: str) -> RobotSpec:
    """The robot registered as `name`; SitrobotError naming the known robots."""
    return _ROBOTS.get(name)


def known_robots() -> tuple[str, ...]:
    """The registered robots' names (entry points included), sorted."""
    return _ROBOTS.names()


def _edit_arm(root: Any, upper_arm_m: float) -> None:
    """The wheeled manipulator's MJCF with its upper arm `upper_arm_m` [m] long (shoulder to elbow)."""
    scale = upper_arm_m / BASE_UPPER_ARM_M
    upper = root.find("body", "upper_arm")
    root.find("body", "forearm").pos = (0.0, 0.0, upper_arm_m)
    for geom in upper.geom:
        if geom.fromto is not None:  # the link's capsules end 2 cm short of the elbow, as the base's do
            start, end = list(geom.fromto[:3]), upper_arm_m - (BASE_UPPER_ARM_M - float(geom.fromto[5]))
            geom.fromto = (*start, 0.0, 0.0, end)
    inertial = upper.inertial
    inertial.pos = (0.0, 0.0, float(inertial.pos[2]) * scale)
    inertial.mass = float(inertial.mass) * scale  # a uniform link: mass with length, inertia with length^3
    ixx, iyy, izz = (float(v) for v in inertial.diaginertia)
    inertial.diaginertia = (ixx * scale**3, iyy * scale**3, izz * scale)


def variant(name: str, upper_arm_m: float = BASE_UPPER_ARM_M, base: RobotSpec = WHEELED_MANIPULATOR,
            card: str | None = None, **numbers: Any) -> RobotSpec:
    """A variant of the wheeled manipulator named `name`: its MJCF edited as loaded (`upper_arm_m` [m],
    0.15..0.60) and any `RobotSpec` numbers replaced (`reach_m=0.62`, ...). Not registered."""
    if not 0.15 <= upper_arm_m <= 0.60:
        raise SitrobotError(f"robot variant {name!r}: upper_arm_m must lie within 0.15..0.60 m, "
                            f"got {upper_arm_m!r}")
    unknown = set(numbers) - {f.name for f in dataclasses.fields(RobotSpec)}
    if unknown:
        raise SitrobotError(f"robot variant {name!r}: unknown robot spec field(s) {sorted(unknown)}")
    edit = None if upper_arm_m == BASE_UPPER_ARM_M else functools.partial(_edit_arm, upper_arm_m=upper_arm_m)
    card = card or f"{base.card}#variant-{name}"
    return dataclasses.replace(base, name=name, edit=edit, card=card, **numbers)


# The wheeled manipulator with a 0.45 m upper arm (models/wheeled_manipulator/README.md, Variant
# long_arm): it parks farther from a handle; beside a heavy prop it parks as the base model does, so
# either robot of a joint carry may be a long arm.
LONG_ARM = variant("long_arm", upper_arm_m=0.45, reach_m=0.62, grasp_window_m=(0.30, 0.85))

register_robot(WHEELED_MANIPULATOR)
register_robot(LONG_ARM)

__all__ = ["ENTRY_POINT_GROUP", "LONG_ARM", "known_robots", "register_robot", "robot_spec", "variant"]
