"""A raised platform in the arena: a long static shelf whose props only a robot that reaches high enough
can take (the unequal-robots variant of cleanup and rescue, docs/symmetry.md).

The shelf is one static box geom on the floor (collision and visual), a strip along x, with a low rim
round its top's edges: four thin static boxes inside its footprint, `rim_height_m` high, so a prop that
an arm nudges stops against the rim instead of sliding off (without it the base arm's tries pushed
light props off to the floor, where it took them; a steady push past what friction holds, about 10 N
on the 1 kg props, still tips one over it). Props put on it stand upright across it (yaw
+-pi/2: their handles overhang its two long edges, so a robot parks in front of it as it would beside a
prop on the floor; the shelf is 0.36 m deep inside the rim, the light props' legs and walls 0.28-0.31
m, their handles 0.20 m above their base, well above the rim) at random places along it inside the
rim, apart by a clearance;
every random number comes from the given random_state. The props on the floor spawn in the zone the
scene names minus a lane in front of the shelf (`floor_zone`), so they never stand on or against it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sitrobot.errors import SitrobotError
from sitrobot.world.arena import Zone


@dataclass(frozen=True)
class Platform:
    """A shelf [m]: x_min..x_max along x, y_min..y_max across, top `height_m` above the floor.

    lane_m: free floor kept between the floor props' zone and the shelf's front (-y) edge.
    capacity: the most props it holds at once.
    rim_height_m, rim_width_m: the lip round the top's edges, above the top and inward from the edges.
    """

    x_min: float = -2.7
    x_max: float = 1.7
    y_min: float = 3.1
    y_max: float = 3.5
    height_m: float = 0.30
    lane_m: float = 0.9
    capacity: int = 4
    rim_height_m: float = 0.06
    rim_width_m: float = 0.02

    @property
    def center(self) -> tuple[float, float]:
        return 0.5 * (self.x_min + self.x_max), 0.5 * (self.y_min + self.y_max)

    @property
    def half_extents(self) -> tuple[float, float]:
        return 0.5 * (self.x_max - self.x_min), 0.5 * (self.y_max - self.y_min)

    def footprint(self, grow: float = 0.0) -> tuple[float, float, float, float, float]:
        """(x, y, yaw, half_x, half_y) [m, rad] of its footprint grown by `grow` [m] on every side: a
        planning obstacle's rectangle (`sitrobot.skills.planner.Rect`)."""
        (x, y), (hx, hy) = self.center, self.half_extents
        return (x, y, 0.0, hx + grow, hy + grow)

    def holds(self, point: Sequence[float] | np.ndarray) -> bool:
        """Whether a prop frame at `point` (x, y, z) [m] rests on the shelf: above its footprint, its
        frame at least half the shelf's height up."""
        x, y, z = (float(v) for v in point[:3])
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max and z > 0.5 * self.height_m

    def floor_zone(self, zone: Zone) -> Zone:
        """`zone` cut short in front of the shelf (y below y_min - lane_m), where floor props spawn."""
        y_max = min(zone.y_max, self.y_min - self.lane_m)
        if y_max <= zone.y_min:
            raise SitrobotError(f"the platform leaves no floor in the {zone.name} area")
        return Zone(f"{zone.name}_floor", zone.x_min, zone.x_max, zone.y_min, y_max)

    def add_to(self, mjcf_root) -> None:
        """Attach the shelf to an arena's MJCF (a collision box in class `wall`, a visual twin) and its
        rim (four collision boxes on the top's edges, each with a visual twin)."""
        (x, y), (hx, hy) = self.center, self.half_extents
        half_z = 0.5 * self.height_m
        friction = (1.0, 0.005, 0.0001)
        mjcf_root.worldbody.add("geom", name="platform", dclass="wall", type="box", pos=(x, y, half_z),
                                size=(hx, hy, half_z), friction=friction)
        mjcf_root.worldbody.add("geom", name="platform_visual", dclass="wall_visual", type="box",
                                pos=(x, y, half_z), size=(hx, hy, half_z), rgba=(0.45, 0.36, 0.28, 1))
        for name, pos, size in self._rim_boxes():
            mjcf_root.worldbody.add("geom", name=name, dclass="wall", type="box", pos=pos, size=size,
                                    friction=friction)
            mjcf_root.worldbody.add("geom", name=f"{name}_visual", dclass="wall_visual", type="box",
                                    pos=pos, size=size, rgba=(0.36, 0.28, 0.21, 1))

    def _rim_boxes(self) -> list[tuple[str, tuple[float, float, float], tuple[float, float, float]]]:
        """(name, centre, half sizes) [m] of the rim's four boxes: the long (front, back) sides the
        shelf's full length, the ends between them."""
        (x, y), (hx, hy) = self.center, self.half_extents
        w, half_h = 0.5 * self.rim_width_m, 0.5 * self.rim_height_m
        z = self.height_m + half_h
        return [("platform_rim_front", (x, self.y_min + w, z), (hx, w, half_h)),
                ("platform_rim_back", (x, self.y_max - w, z), (hx, w, half_h)),
                ("platform_rim_left", (self.x_min + w, y, z), (w, hy - 2 * w, half_h)),
                ("platform_rim_right", (self.x_max - w, y, z), (w, hy - 2 * w, half_h))]

    def placements(self, half_extents: Sequence[tuple[float, float]], random_state,
                   clearance: float) -> list[tuple[float, float, float]]:
        """(x, y, yaw) on the shelf for props of the given half extents (along their handles, across)
        [m], in the input order: upright across the shelf, apart by `clearance` along it.

        random_state: numpy RandomState or Generator (its `uniform` is used). SitrobotError when they do
        not fit (too many for `capacity`, too long for the shelf, too deep for it)."""
        if len(half_extents) > self.capacity:
            raise SitrobotError(f"the platform holds {self.capacity} props, not {len(half_extents)}")
        widths = [2.0 * hy for _, hy in half_extents]  # along the shelf (x) when turned across it
        x_min, x_max = self.x_min + self.rim_width_m, self.x_max - self.rim_width_m  # inside the rim
        free = (x_max - x_min) - sum(widths) - clearance * max(len(widths) - 1, 0)
        if free < 0:
            raise SitrobotError(f"{len(widths)} props with {clearance} m clearance do not fit on the "
                                f"{x_max - x_min:.2f} m inside the platform's rim")
        # random gaps: the free length split at sorted uniform cuts, props in a random order
        order = np.argsort(np.asarray(random_state.uniform(0.0, 1.0, size=len(widths))))
        cuts = np.sort(np.asarray(random_state.uniform(0.0, free, size=len(widths))))
        flips = np.asarray(random_state.uniform(0.0, 1.0, size=len(widths))) < 0.5
        out: list[tuple[float, float, float]] = [(0.0, 0.0, 0.0)] * len(widths)
        x, used = x_min, 0.0
        for rank, index in enumerate(order):
            x += float(cuts[rank]) - used
            used = float(cuts[rank])
            yaw = 0.5 * math.pi if flips[rank] else -0.5 * math.pi
            out[int(index)] = (x + 0.5 * widths[index], self.center[1], yaw)
            x += widths[index] + clearance
        return out


PLATFORM = Platform()  # the variant's shelf: along the disaster area's far (+y) edge

__all__ = ["PLATFORM", "Platform"]
