"""The cleanup-and-rescue arena (paper Figure 6) as a composer Arena, with its zones as data.

World frame: x to the right and y up in the overhead camera's image, z up, origin at the floor's
centre. Zones are axis-aligned rectangles on the floor: the disaster area where objects are spawned,
the disposal area for hazards toward the bottom (-y), the triage area for victims to the right (+x)
and the staging area where the robots start and return (bottom left).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from dm_control import composer

from sitrobot.errors import SitrobotError
from sitrobot.world.assets import model_path


@dataclass(frozen=True)
class Zone:
    """A rectangle on the floor [m]: x_min <= x <= x_max, y_min <= y <= y_max."""

    name: str
    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def contains(self, point: Sequence[float] | np.ndarray, margin: float = 0.0) -> bool:
        """Whether (x, y[, z]) lies inside, at least `margin` [m] from the edges (negative: outside ok)."""
        x, y = float(point[0]), float(point[1])
        inside_x = self.x_min + margin <= x <= self.x_max - margin
        return inside_x and self.y_min + margin <= y <= self.y_max - margin

    @property
    def center(self) -> tuple[float, float]:
        return 0.5 * (self.x_min + self.x_max), 0.5 * (self.y_min + self.y_max)

    @property
    def size(self) -> tuple[float, float]:
        """(width along x, height along y) [m]."""
        return self.x_max - self.x_min, self.y_max - self.y_min

    @property
    def area(self) -> float:
        """[m^2]"""
        return (self.x_max - self.x_min) * (self.y_max - self.y_min)


# Keep in step with the zone_* geoms of models/arena/arena.xml (tests/world/test_arena.py checks it).
ZONES: dict[str, Zone] = {
    "disaster": Zone("disaster", -3.0, 2.5, -1.2, 3.8),
    "disposal": Zone("disposal", -2.5, 2.0, -4.7, -3.0),
    "triage": Zone("triage", 3.5, 5.7, -1.2, 3.8),
    "staging": Zone("staging", -5.7, -4.0, -4.7, -2.2),
}
ZONE_NAMES = tuple(ZONES)
SPAWN_ZONE = "disaster"  # where a scene spawns its props unless a task names another zone
STAGING_ZONE = "staging"  # where the robots start and return
# Where a prop of each category belongs: victims are brought to triage, hazards to disposal.
GOAL_ZONES: dict[str, str] = {"victim": "triage", "hazard": "disposal"}
FLOOR_HALF_EXTENTS = (6.0, 5.0)  # [m] the floor inside the walls: x in [-6, 6], y in [-5, 5]


def zone(name: str) -> Zone:
    """The zone called `name`; SitrobotError naming the known zones otherwise."""
    try:
        return ZONES[name]
    except KeyError:
        raise SitrobotError(f"unknown zone {name!r}; known: {', '.join(ZONE_NAMES)}") from None


def zone_of(point: Sequence[float] | np.ndarray) -> str | None:
    """The name of the zone containing the point (x, y[, z]) [m], or None (zones do not overlap)."""
    for z in ZONES.values():
        if z.contains(point):
            return z.name
    return None


class CleanupArena(composer.Arena):
    """Floor, walls, zones, lights, the `overhead` and `angled` cameras; global physics options."""

    def _build(self, name: str = "arena") -> None:
        super()._build(name=name, xml_path=str(model_path("arena", "arena.xml")))

    @property
    def zones(self) -> dict[str, Zone]:
        return ZONES

    def zone_of(self, point: Sequence[float] | np.ndarray) -> str | None:
        """The zone containing the world point (x, y[, z]) [m], or None."""
        return zone_of(point)

    def body_zone(self, physics, body) -> str | None:
        """The zone containing a body's frame origin (an MJCF body element or an Entity's root body)."""
        if isinstance(body, composer.Entity):
            body = body.root_body
        return zone_of(np.asarray(physics.bind(body).xpos))

    @property
    def overhead_camera(self):
        return self._mjcf_root.find("camera", "overhead")

    @property
    def angled_camera(self):
        return self._mjcf_root.find("camera", "angled")
