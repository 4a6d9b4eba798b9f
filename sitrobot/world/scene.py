"""The full cleanup-and-rescue scene: arena, two robots, victims and hazards; used by the task and the
benchmarks. `build_scene` makes the MJCF (entities attached); `Scene.reset` puts everything at its
start: robots at home in the staging area, objects spawned in the disaster area (or the zones a task
names). The world knows no task: robot names, start poses and the spawn zone are passed in.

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
from sitrobot.world.arena import SPAWN_ZONE, ZONES, CleanupArena, zone
from sitrobot.world.platform import Platform
from sitrobot.world.props import PROP_KINDS, Prop
from sitrobot.world.robot import ROBOT_PAINTS, WHEELED_MANIPULATOR, RobotSpec, WheeledManipulator
from sitrobot.world.robots import robot_spec
from sitrobot.world.spawner import DEFAULT_CLEARANCE_M, Placement, spawn

Pose = tuple[float, float, float]  # (x [m], y [m], yaw [rad]) of a robot's base on the floor

# Start poses in the staging area, facing the disaster area (+x): the k-th robot of a scene starts at
# the k-th (unless its task gives the poses).
STAGING_SLOTS: tuple[Pose, ...] = ((-4.85, -2.85, 0.0), (-4.85, -4.05, 0.0))
# The robots of a scene unless told otherwise: two, named as the cleanup task's roles name them (the
# task passes its own roles; names are data to the world).
DEFAULT_ROBOTS: tuple[str, ...] = ("robot", "operator")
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
    start_poses: dict[str, Pose] = field(default_factory=dict)  # robot name -> its home pose
    spawn_zone: str = SPAWN_ZONE  # where `reset` spawns the props in play
    platform: Platform | None = None  # a raised shelf in the arena (None: the open arena)
    raised_kinds: tuple[str, ...] = ()  # the prop kinds `reset` puts on the platform

    def raised(self, physics) -> list[Prop]:
        """The props in play that rest on the platform now (none without one)."""
        if self.platform is None:
            return []
        return [p for p in self.props if self.platform.holds(p.position(physics))]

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
        """Robots at home at their `start_poses`; props spawned in `spawn_zone` from random_state."""
        for name, robot in self.robots.items():
            x, y, yaw = self.start_poses[name]
            quaternion = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
            robot.set_pose(physics, position=(x, y, 0.0), quaternion=quaternion)
            robot.set_velocity(physics, velocity=np.zeros(3), angular_velocity=np.zeros(3))
            robot.set_home(physics)
        if self.platform is not None:
            return self._reset_props_with_platform(physics, random_state, clearance)
        placements = (spawn(physics, self.props, random_state, self.spawn_zone, clearance)
                      if self.props else [])
        physics.forward()
        return placements

    def _reset_props_with_platform(self, physics, random_state, clearance: float) -> list[Placement]:
        """The props of `raised_kinds` upright on the platform, the others spawned on the floor in front
        of it (`Platform.floor_zone`), every random number from random_state."""
        assert self.platform is not None
        raised = [p for p in self.props if p.kind in self.raised_kinds]
        floor = [p for p in self.props if p.kind not in self.raised_kinds]
        region = self.platform.floor_zone(zone(self.spawn_zone))
        placements = {id(p): q for p, q in zip(floor, spawn(physics, floor, random_state, region, clearance)
                                                if floor else [], strict=True)}
        spots = self.platform.placements([(p.geometry.half_x_m, p.geometry.half_y_m) for p in raised],
                                         random_state, clearance)
        for prop, (x, y, yaw) in zip(raised, spots, strict=True):
            placement = Placement(x, y, yaw)
            prop.set_pose(physics, position=(x, y, self.platform.height_m), quaternion=placement.quaternion)
            prop.set_velocity(physics, velocity=np.zeros(3), angular_velocity=np.zeros(3))
            placements[id(prop)] = placement
        physics.forward()
        return [placements[id(p)] for p in self.props]


def build_scene(
    objects: Mapping[str, int] | Sequence[str] = DEFAULT_OBJECTS,
    robots: Sequence[str] = DEFAULT_ROBOTS,
    sleep: bool = True,
    start_poses: Sequence[Pose] = STAGING_SLOTS,
    spawn_zone: str = SPAWN_ZONE,
    models: Sequence[RobotSpec | str] | None = None,
    platform: Platform | None = None,
    raised_kinds: Sequence[str] = (),
) -> Scene:
    """The arena with the given robots and objects attached.

    objects: counts per kind ({"victim_light": 2, ...}) or a list of kinds; kinds are PROP_KINDS.
    robots: robot names (attachment prefixes); the k-th is painted `ROBOT_PAINTS[k]` and starts at
        `start_poses[k]`.
    sleep: enable MuJoCo 4 sleeping of bodies at rest (models/arena/README.md: faster resting scenes).
    start_poses: the robots' home poses, in the order of `robots` (x [m], y [m], yaw [rad]).
    spawn_zone: the zone (`sitrobot.world.arena.ZONES`) where `Scene.reset` spawns the props.
    models: each robot's model, in the order of `robots`: a `RobotSpec` or a registered robot's name
        (`sitrobot.world.robots`); default the wheeled manipulator for every robot.
    platform: a raised shelf to build into the arena (`sitrobot.world.platform`); None: none.
    raised_kinds: the prop kinds `Scene.reset` puts on the platform (the others spawn on the floor).
    """
    kinds = _object_kinds(objects)
    if len(set(robots)) != len(robots):
        raise SitrobotError(f"robot names must be distinct: {list(robots)}")
    if len(robots) > len(start_poses):
        raise SitrobotError(f"{len(robots)} robots but {len(start_poses)} start poses; give one per robot")
    specs = [WHEELED_MANIPULATOR] * len(robots) if models is None else [
        robot_spec(m) if isinstance(m, str) else m for m in models]
    if len(specs) != len(robots):
        raise SitrobotError(f"{len(robots)} robots but {len(specs)} robot models; give one per robot")
    if spawn_zone not in ZONES:
        raise SitrobotError(f"unknown spawn zone {spawn_zone!r}; zones: {', '.join(ZONES)}")
    unknown = [k for k in raised_kinds if k not in PROP_KINDS]
    if unknown or (raised_kinds and platform is None):
        raise SitrobotError(f"raised kinds {list(raised_kinds)} need a platform and known kinds "
                            f"({', '.join(PROP_KINDS)})")
    arena = CleanupArena()
    if platform is not None:
        platform.add_to(arena.mjcf_model)
    if sleep:
        arena.mjcf_model.option.flag.sleep = "enable"
    scene = Scene(arena=arena, robots={}, spawn_zone=spawn_zone, platform=platform,
                  raised_kinds=tuple(raised_kinds))
    for k, name in enumerate(robots):
        robot = WheeledManipulator(name=name, rgba=ROBOT_PAINTS[k % len(ROBOT_PAINTS)], spec=specs[k])
        arena.add_free_entity(robot)
        scene.robots[name] = robot
        x, y, yaw = start_poses[k]
        scene.start_poses[name] = (float(x), float(y), float(yaw))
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


__all__ = ["DEFAULT_OBJECTS", "DEFAULT_ROBOTS", "STAGING_SLOTS", "Pose", "Scene", "build_scene",
           "warning_count"]
