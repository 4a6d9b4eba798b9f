"""What every behaviour in one scene shares: the robots' and props' indices, the zones, a path planner,
which props are claimed and which are carried, and the behaviours' parameters.

Built once per physics (`BehaviourContext(scene, physics)`); behaviours made from the same context
see each other's claims, so two robots never go for the same light prop.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from sitrobot.adapters.prop_io import PropIO
from sitrobot.adapters.robot_io import RobotIO
from sitrobot.adapters.views import DataViews
from sitrobot.behaviours.params import BehaviourParams
from sitrobot.errors import SitrobotError
from sitrobot.situation.figure1 import TARGET_CLASS
from sitrobot.skills.planner import Disc, GridPlanner, Rect
from sitrobot.world.arena import FLOOR_HALF_EXTENTS, GOAL_ZONES, ZONES, Zone


class BehaviourContext:
    """The shared view of one built scene for its behaviours.

    Args:
        scene: a `sitrobot.world.scene.Scene` (robots and props attached).
        physics: its Physics.
        params: behaviour parameters shared by every behaviour made from this context.
        errands: what each action sends a robot for, {action: prop category}; default Figure 1's
            (`sitrobot.situation.figure1.TARGET_CLASS`: cleanup -> hazard, rescue -> victim). A task
            passes its own; the behaviours never know which task it is.
        goal_zones: where a prop of each category is brought, {category: zone name}; default the
            arena's (`sitrobot.world.arena.GOAL_ZONES`).
        take_check: a lone robot skips the props it cannot take (`can_take`: heavy, or a handle above
            what its arm reaches) instead of trying; off by default (the paper's robots try and fail).

    The scene's platform (`scene.platform`, if any) is a fixed obstacle of every plan (`obstacles`).
    """

    def __init__(self, scene, physics, params: BehaviourParams | None = None,
                 errands: Mapping[str, str] | None = None, goal_zones: Mapping[str, str] | None = None,
                 take_check: bool = False):
        self.scene = scene
        self.take_check = bool(take_check)
        platform = getattr(scene, "platform", None)
        self.fixtures = [] if platform is None else [platform]  # static obstacles: footprint(grow) each
        self.params = params if params is not None else BehaviourParams()
        self.errands = dict(TARGET_CLASS if errands is None else errands)
        self.goal_zones = dict(GOAL_ZONES if goal_zones is None else goal_zones)
        for action, category in self.errands.items():
            if self.goal_zones.get(category) not in ZONES:
                raise SitrobotError(f"action {action!r} fetches {category!r}, which has no goal zone; "
                                    f"goal zones: {self.goal_zones}")
        self.views = DataViews(physics)  # one contact table per control step for every check
        self.robots = {name: RobotIO(physics, robot, self.views) for name, robot in scene.robots.items()}
        self.props = [PropIO(physics, prop, self.views) for prop in scene.props]
        # where each robot starts and returns (x [m], y [m], yaw [rad]): the scene's start poses
        self.staging = {name: scene.start_poses[name] for name in self.robots}
        half_x, half_y = FLOOR_HALF_EXTENTS
        self.planner = GridPlanner((-half_x, half_x, -half_y, half_y), resolution=0.1)
        self.claims: dict[str, str] = {}  # prop name -> robot name(s) that claimed it
        # robot name -> the prop it moves now (held aloft, or pushed): the traffic rules count it as part
        # of that robot's footprint
        self.carried: dict[str, PropIO] = {}
        # robot name -> the robots it carries with (set by each behaviour for its robots): partners keep
        # clear of touching, not of the traffic gap (they park side by side)
        self.partners: dict[str, frozenset[str]] = {}
        self.floor_geom = int(physics.model.name2id("floor", "geom"))
        all_gripper_geoms = [io.gripper_geoms for io in self.robots.values()]
        self.gripper_geoms = np.concatenate(all_gripper_geoms) if all_gripper_geoms else np.zeros(0, int)
        self.gripper_geoms.flags.writeable = False  # (fixed: the contact checks keep its set by array)

    def robot(self, name: str) -> RobotIO:
        if name not in self.robots:
            raise SitrobotError(f"no robot named {name!r} in the scene; robots: {', '.join(self.robots)}")
        return self.robots[name]

    def action(self, action: str) -> tuple[str, Zone]:
        """(prop category, destination zone) of an action; SitrobotError naming the known actions."""
        if action not in self.errands:
            raise SitrobotError(f"unknown behaviour {action!r}; known: {', '.join(self.errands)}")
        category = self.errands[action]
        return category, ZONES[self.goal_zones[category]]

    def candidates(self, category: str, near: np.ndarray, heavy: bool | None = None) -> list[PropIO]:
        """Unclaimed props of `category` not yet in their destination zone, nearest to `near` first."""
        zone = ZONES[self.goal_zones[category]]
        found = [
            p for p in self.props
            if p.category == category and p.name not in self.claims
            and (heavy is None or p.heavy == heavy) and not zone.contains(p.position())
        ]
        return sorted(found, key=lambda p: float(np.hypot(*(p.position()[:2] - near[:2]))))

    def can_take(self, robot: str, prop: PropIO) -> bool:
        """Whether robot `robot` can take `prop` by itself: it is light, and both of its handles lie no
        higher than the highest handle its arm takes from the closest park a re-park may use
        (`sitrobot.skills.reach`, measured on its compiled model)."""
        from sitrobot.skills.reach import within_reach

        if prop.heavy:
            return False
        io, params = self.robot(robot), self.params
        heights = [float(prop.handle_matrix(h)[2, 3]) for h in (0, 1)]
        return within_reach(self.scene.robots[robot], heights, io.spec.reach_m - params.repark_closer_m,
                            params.pre_grasp_height_m)

    def obstacles(self, exclude_props=(), exclude_robots=(), grow: float = 0.05):
        """(rectangles of props, discs of robots) for planning, leaving out the named ones."""
        rects = [p.rect(grow) for p in self.props if p.name not in exclude_props]
        rects += [Rect(*fixture.footprint(grow)) for fixture in self.fixtures]
        discs = []
        for name, io in self.robots.items():
            if name not in exclude_robots:
                x, y, _ = io.base_pose()
                discs.append(Disc(x, y, io.radius_m))
        return rects, discs

    def drop_point(self, zone: Zone, start: np.ndarray, footprint_m: float,
                   half_extents: tuple[float, float] | None = None) -> np.ndarray:
        """A point in `zone` where a prop of radius `footprint_m` fits, clear of props already lying in
        the zone, nearest to `start` [m]; where none is clear, the one farthest from them.

        The points keep the footprint `zone_margin_m` inside the zone. A prop whose disc with that
        margin is wider than the zone (a heavy victim, 1.8 m across, in the 2.2 m wide triage area) and
        whose `half_extents` (along its handles, across them [m]) are given is placed by its rectangle
        instead (`_slot`), lying along the zone."""
        margin = footprint_m + self.params.zone_margin_m
        yaw = self.slot_yaw(zone, footprint_m)
        if half_extents is not None and yaw is not None:
            slot = self._slot(zone, start, half_extents, yaw)
            if slot is not None:
                return slot

        def along(low: float, high: float) -> np.ndarray:
            if high - low < 2 * margin:
                return np.array([0.5 * (low + high)])  # too narrow: on the centre line
            return np.arange(low + margin, high - margin + 1e-9, 0.2)

        gx, gy = np.meshgrid(along(zone.x_min, zone.x_max), along(zone.y_min, zone.y_max), indexing="ij")
        points = np.stack([gx.ravel(), gy.ravel()], axis=1)
        gap = np.full(len(points), np.inf)  # [m] to the nearest prop lying in the zone
        for prop in self._lying_in(zone):
            radius = math.hypot(prop.half_x, prop.half_y)
            gap = np.minimum(gap, np.hypot(*(points - prop.position()[:2]).T) - radius - footprint_m)
        ok = gap > self.params.drop_spacing_m
        if not ok.any():
            return points[int(np.argmax(gap))]
        points = points[ok]
        distance = np.hypot(*(points - start[:2]).T)
        return points[int(np.argmin(distance))]

    def slot_yaw(self, zone: Zone, footprint_m: float) -> float | None:
        """The yaw [rad] of its handles' axis at which a prop of radius `footprint_m` is put down in
        `zone` (along the zone's long side), where its disc with `zone_margin_m` is wider than the
        zone; None where the disc fits (the prop may lie at any yaw)."""
        width, height = zone.size
        if min(width, height) >= 2 * (footprint_m + self.params.zone_margin_m):
            return None
        return 0.5 * math.pi if height >= width else 0.0

    def _lying_in(self, zone: Zone) -> list[PropIO]:
        return [p for p in self.props if zone.contains(p.position(), -1.0)]

    def _slot(self, zone: Zone, start: np.ndarray, half_extents: tuple[float, float],
              yaw: float) -> np.ndarray | None:
        """Where a long prop goes in a narrow zone, or None where no place is clear: its handles' axis
        at `yaw` (`slot_yaw`: along the zone's long side, as a pair carrying it in from the side holds
        it), its rectangle `zone_margin_m` inside the zone and `slot_spacing_m` clear of the props lying
        there; the place deepest in the zone seen from `start` first (the next is then put down in
        front of it, not carried past it), the nearest to `start` among those as deep."""
        params = self.params
        half_along, half_across = half_extents
        half_x, half_y = (half_across, half_along) if yaw else (half_along, half_across)  # world axes

        def along(low: float, high: float, half: float) -> np.ndarray:
            inset = half + params.zone_margin_m
            return np.arange(low + inset, high - inset + 1e-9, 0.1)

        gx, gy = np.meshgrid(along(zone.x_min, zone.x_max, half_x), along(zone.y_min, zone.y_max, half_y),
                             indexing="ij")
        points = np.stack([gx.ravel(), gy.ravel()], axis=1)
        if len(points) == 0:
            return None
        grow = 0.5 * params.slot_spacing_m
        lying = [p.rect(grow) for p in self._lying_in(zone)]
        shape = [Rect(0.0, 0.0, 0.0, half_along + grow, half_across + grow)]
        poses = np.column_stack([points, np.full(len(points), yaw)])
        points = points[~self.planner.footprint_hits(lying, [], shape, poses, bounds=False)]
        if len(points) == 0:
            return None
        inward = np.asarray(zone.center) - np.asarray(start[:2], dtype=float)
        inward /= max(float(np.hypot(*inward)), 1e-9)
        depth = np.round((points - np.asarray(zone.center)) @ inward, 1)  # [m], to 0.1 m: a row is one
        deepest = points[depth >= depth.max()]
        return deepest[int(np.argmin(np.hypot(*(deepest - start[:2]).T)))]
