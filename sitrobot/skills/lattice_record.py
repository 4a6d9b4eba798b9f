"""One `LatticePlanner.plan` call as a JSON-ready dict, for `sitrobot.skills.lattice_queries.recording`.

Its own module so that the planner (`sitrobot.skills.lattice`), which records its queries while a
recording runs, and the recorder (`lattice_queries`), which replays them on planners, import it without
importing each other.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from sitrobot.skills.planner import Disc, Rect


def _rects(rects: Sequence[Rect]) -> list[list[float]]:
    return [[float(r.x), float(r.y), float(r.yaw), float(r.half_x), float(r.half_y)] for r in rects]


def query_record(planner: Any, rects: Sequence[Rect], discs: Sequence[Disc], parts: Sequence[Rect],
                 start: Sequence[float], goal: Sequence[float], carried: Sequence[float], tolerance_m: float,
                 escape_m: float, near_start_rects: Sequence[Rect] | None,
                 goal_headings: Sequence[int] | None) -> dict[str, Any]:
    """One `LatticePlanner.plan` call as a JSON-ready dict (`planner`: the planner's `id`, which
    `recording` turns into its index among the run's planners)."""
    grid, costs = planner.grid, planner.costs
    return {
        "planner": id(planner), "bounds": [float(b) for b in grid.bounds], "resolution": grid.resolution,
        "costs": {"turn": costs.turn, "reverse": costs.reverse, "weight": costs.weight,
                  "max_expansions": costs.max_expansions},
        "wall_clearance_m": planner.wall_clearance_m,
        "rects": _rects(rects), "discs": [[float(d.x), float(d.y), float(d.radius)] for d in discs],
        "parts": _rects(parts), "start": [float(v) for v in start], "goal": [float(v) for v in goal[:2]],
        "carried": [float(v) for v in carried[:2]], "tolerance_m": float(tolerance_m),
        "escape_m": float(escape_m),
        "near_start_rects": None if near_start_rects is None else _rects(near_start_rects),
        "goal_headings": None if goal_headings is None else [int(k) for k in goal_headings],
    }


__all__ = ["query_record"]
