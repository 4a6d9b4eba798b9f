"""The full cleanup-and-rescue scene: arena, two robots, victims and hazards; used by the task and the
benchmarks. `build_scene` makes the MJCF (entities attached); `Scene.reset` puts everything at its
start: robots at home in the staging area, objects spawned in the disaster area.

A scene may hold more props (`slots`) than one episode uses (`props`, chosen with `Scene.select`): one
compiled scene then serves episodes with different numbers of objects, the slots out of play parked
(`sitrobot.world.parking`)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from dm_control import mjcf

from sitrobot.errors import SitrobotError
from sitrobot.tasks.cleanup_rescue.domain import OPERATOR, ROBOT, ROLES, SEARCH_ZONE
from sitrobot.world.arena import CleanupArena
from sitrobot.world.props import PROP_KINDS, Prop
from sitrobot.world.robot import WheeledManipulator
from sitrobot.world.spawner import DEFAULT_CLEARANCE_M, Placement, spawn

# Start poses (x [m], y [m], yaw [rad]) in the staging area, by role, facing the disaster area (+x).
STAGING_POSES: dict[str, tuple[float, float, float]] = {
    ROBOT: (-4.85, -2.85, 0.0),
    OPERATOR: (-4.85, -4.05, 0.0),
}
# The scene `sitrobot bench physics` measures: 12 objects, three of each kind.
DEFAULT_OBJECTS: dict[str, int] = {kind: 3 for kind in PROP_KINDS}


@dataclass
class Scene:
    """The entities of one scene. `slots`: every prop attached, in build order, named `<kind>_<k>`;
    `props`: the props in play (all slots unless `select` chose fewer), in slot order."""

    arena: CleanupArena
    robots: dict[str, WheeledManipulator]
    props: list[Prop] = field(default_factory=list)
    slots: list[Prop] = field(default_factory=list)

    def select(self, counts: Mapping[str, int]) -> list[Prop]:
        """Put in play the first `counts[kind]` slots of each kind (in slot order) and no others;
        SitrobotError when the scene holds fewer. Returns the props in play."""
        chosen: set[int] = set()
        for kind, count in counts.items():
            of_kind = [p for p in self.slots if p.kind == kind]
            if int(count) != count or not 0 <= count <= len(of_kind):
                raise SitrobotError(
                    f"the scene holds {len(of_kind)} {kind} slot(s); cannot put {count!r} in play")
            chosen.update(id(p) for p in of_kind[: int(count)])
        self.props = [p for p in self.slots if id(p) in chosen]
        return self.props

    @property
    def parked(self) -> list[Prop]:
        """The slots out of play."""
        playing = {id(p) for p in self.props}
        return [p for p in self.slots if id(p) not in playing]

    @property
    def mjcf_model(self):
        return self.arena.mjcf_model

    def physics(self) -> mjcf.Physics:
        """A fresh Physics of the scene (compiles the MJCF)."""
        return mjcf.Physics.from_mjcf_model(self.arena.mjcf_model)

    def props_of(self, category: str) -> list[Prop]:
        """The props of a category ("victim" or "hazard") or kind ("victim_heavy", ...)."""
        return [p for p in self.props if p.category == category or p.kind == category]

    def reset(self, physics, random_state, clearance: float = DEFAULT_CLEARANCE_M) -> list[Placement]:
        """Robots at home at their STAGING_POSES; props spawned in the disaster area from random_state."""
        for name, robot in self.robots.items():
            x, y, yaw = STAGING_POSES.get(name, STAGING_POSES[ROBOT])
            quaternion = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
            robot.set_pose(physics, position=(x, y, 0.0), quaternion=quaternion)
            robot.set_velocity(physics, velocity=np.zeros(3), angular_velocity=np.zeros(3))
            robot.set_home(physics)
        placements = spawn(physics, self.props, random_state, SEARCH_ZONE, clearance) if self.props else []
        physics.forward()
        return placements


def build_scene(
    objects: Mapping[str, int] | Sequence[str] = DEFAULT_OBJECTS,
    robots: Sequence[str] = ROLES,
    sleep: bool = True,
) -> Scene:
    """The arena with the given robots and objects attached.

    objects: counts per kind ({"victim_light": 2, ...}) or a list of kinds; kinds are PROP_KINDS.
    robots: robot names (attachment prefixes), each painted with its role colour.
    sleep: enable MuJoCo 4 sleeping of bodies at rest (models/arena/README.md: faster resting scenes).
    """
    kinds = _object_kinds(objects)
    if len(set(robots)) != len(robots):
        raise SitrobotError(f"robot names must be distinct: {list(robots)}")
    arena = CleanupArena()
    if sleep:
        arena.mjcf_model.option.flag.sleep = "enable"
    scene = Scene(arena=arena, robots={})
    for name in robots:
        robot = WheeledManipulator(name=name)
        arena.add_free_entity(robot)
        scene.robots[name] = robot
    counters: dict[str, int] = {}
    for kind in kinds:
        k = counters.get(kind, 0)
        counters[kind] = k + 1
        prop = Prop(kind=kind, name=f"{kind}_{k}")
        arena.add_free_entity(prop)
        scene.props.append(prop)
    scene.slots = list(scene.props)
    return scene


def _object_kinds(objects: Mapping[str, int] | Sequence[str]) -> list[str]:
    if isinstance(objects, Mapping):
        kinds: list[str] = []
        for kind, count in objects.items():
            if kind not in PROP_KINDS:
                raise SitrobotError(f"unknown object kind {kind!r}; known: {', '.join(PROP_KINDS)}")
            if int(count) != count or count < 0:
                raise SitrobotError(f"object count for {kind!r} must be a whole number >= 0, got {count!r}")
            kinds.extend([kind] * int(count))
        return kinds
    for kind in objects:
        if kind not in PROP_KINDS:
            raise SitrobotError(f"unknown object kind {kind!r}; known: {', '.join(PROP_KINDS)}")
    return list(objects)


def warning_count(physics) -> int:
    """Total MuJoCo warnings raised so far in this physics (all kinds)."""
    return int(np.sum(physics.data.warning.number))


__all__ = ["Scene", "build_scene", "STAGING_POSES", "DEFAULT_OBJECTS", "warning_count"]
