"""Random, non-overlapping, upright placements of props inside a zone (the disaster area).

Each prop's footprint is its rectangle seen from above (handles included, from `prop_geometry`),
turned by a random yaw and grown by half the clearance on every side; rectangles must lie inside the
zone and not intersect (separating-axis test). Props are placed largest first by rejection sampling;
a dead end restarts the whole arrangement. Every random number comes from the given `random_state`
(numpy RandomState or Generator), so a seed fixes the arrangement.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sitrobot.errors import SitrobotError
from sitrobot.world.arena import Zone, zone

DEFAULT_CLEARANCE_M = 0.3  # [m] free space between neighbouring footprints (room for a gripper)


@dataclass(frozen=True)
class Placement:
    """An upright pose on the floor: x, y [m], yaw [rad] about +z."""

    x: float
    y: float
    yaw: float

    @property
    def quaternion(self) -> np.ndarray:
        """(w, x, y, z) of the yaw rotation."""
        return np.array([math.cos(0.5 * self.yaw), 0.0, 0.0, math.sin(0.5 * self.yaw)])


def _corners(half: tuple[float, float], p: Placement) -> np.ndarray:
    c, s = math.cos(p.yaw), math.sin(p.yaw)
    local = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]], dtype=float) * np.asarray(half)
    return local @ np.array([[c, s], [-s, c]]) + np.array([p.x, p.y])


def _overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two convex quadrilaterals (4x2 corners) intersect (separating axis theorem)."""
    for poly in (a, b):
        for k in range(2):
            edge = poly[k + 1] - poly[k]
            axis = np.array([-edge[1], edge[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def sample_placements(
    half_extents: Sequence[tuple[float, float]],
    random_state,
    area: Zone | str = "disaster",
    clearance: float = DEFAULT_CLEARANCE_M,
    attempts_per_prop: int = 500,
    restarts: int = 30,
) -> list[Placement]:
    """Placements for footprints of the given half extents (x, y) [m], in the input order.

    random_state: numpy RandomState or Generator (its `uniform` is used). Raises SitrobotError when no
    arrangement is found, or at once when the footprints' area exceeds the zone's.
    """
    region = zone(area) if isinstance(area, str) else area
    if clearance < 0:
        raise SitrobotError(f"clearance must be >= 0 m, got {clearance}")
    grown = [(hx + 0.5 * clearance, hy + 0.5 * clearance) for hx, hy in half_extents]
    needed = sum(4 * hx * hy for hx, hy in grown)
    if needed > region.area:
        raise SitrobotError(
            f"{len(grown)} objects need {needed:.1f} m^2 with {clearance} m clearance but the {region.name} "
            f"area is {region.area:.1f} m^2: ask for fewer objects or less clearance"
        )
    order = sorted(range(len(grown)), key=lambda i: -grown[i][0] * grown[i][1])
    for _ in range(restarts):
        placed: dict[int, tuple[Placement, np.ndarray]] = {}
        for index in order:
            found = _place_one(grown[index], region, placed.values(), random_state, attempts_per_prop)
            if found is None:
                break
            placed[index] = found
        else:
            return [placed[i][0] for i in range(len(grown))]
    raise SitrobotError(
        f"could not fit {len(grown)} objects in the {region.name} area ({region.area:.1f} m^2) with "
        f"{clearance} m clearance after {restarts} tries: ask for fewer objects or less clearance"
    )


def _place_one(half, region: Zone, placed, random_state, attempts: int, batch: int = 64):
    """The first of up to `attempts` random candidates that fits, tested `batch` at a time (vectorised)."""
    width, height = region.x_max - region.x_min, region.y_max - region.y_min
    local = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]], dtype=float) * np.asarray(half)
    others = [q for _, q in placed]
    for _ in range(max(1, math.ceil(attempts / batch))):
        yaw = np.asarray(random_state.uniform(-math.pi, math.pi, size=batch))
        u = np.asarray(random_state.uniform(0.0, 1.0, size=(batch, 2)))
        c, s = np.cos(yaw), np.sin(yaw)
        # Centres where the turned rectangle's bounding box lies inside the zone.
        bx = half[0] * np.abs(c) + half[1] * np.abs(s)
        by = half[0] * np.abs(s) + half[1] * np.abs(c)
        ok = (2 * bx <= width) & (2 * by <= height)
        x = region.x_min + bx + u[:, 0] * np.maximum(width - 2 * bx, 0.0)
        y = region.y_min + by + u[:, 1] * np.maximum(height - 2 * by, 0.0)
        rotation = np.stack([np.stack([c, s], -1), np.stack([-s, c], -1)], -2)  # (batch, 2, 2)
        corners = local @ rotation + np.stack([x, y], -1)[:, None, :]  # (batch, 4, 2)
        for q in others:
            ok &= ~_overlap_many(corners, q)
        hits = np.flatnonzero(ok)
        if hits.size:
            k = int(hits[0])
            return Placement(float(x[k]), float(y[k]), float(yaw[k])), corners[k]
    return None


def _overlap_many(candidates: np.ndarray, other: np.ndarray) -> np.ndarray:
    """Per candidate (batch x 4 x 2 corners), whether it intersects the quadrilateral `other` (4 x 2)."""
    edges = [candidates[:, 1] - candidates[:, 0], candidates[:, 2] - candidates[:, 1],
             np.broadcast_to(other[1] - other[0], candidates[:, 0].shape),
             np.broadcast_to(other[2] - other[1], candidates[:, 0].shape)]
    separated = np.zeros(len(candidates), dtype=bool)
    for edge in edges:
        axis = np.stack([-edge[:, 1], edge[:, 0]], -1)  # (batch, 2)
        pa = np.einsum("bkj,bj->bk", candidates, axis)
        pb = other @ axis.T  # (4, batch)
        separated |= (pa.max(1) < pb.min(0)) | (pb.max(0) < pa.min(1))
    return ~separated


def spawn(physics, props: Sequence, random_state, area: Zone | str = "disaster",
          clearance: float = DEFAULT_CLEARANCE_M) -> list[Placement]:
    """Place composer props (with `.geometry`, attached as free entities) at rest in `area`."""
    placements = sample_placements(
        [(p.geometry.half_x_m, p.geometry.half_y_m) for p in props], random_state, area, clearance
    )
    for prop, placement in zip(props, placements, strict=True):
        prop.set_pose(physics, position=(placement.x, placement.y, 0.0), quaternion=placement.quaternion)
        prop.set_velocity(physics, velocity=np.zeros(3), angular_velocity=np.zeros(3))
    return placements
