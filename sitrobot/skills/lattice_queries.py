"""Lattice planning queries recorded from a run and replayed: the benchmark's and the tests' inputs.

`recording()` gathers every `LatticePlanner.plan` call made inside it as a JSON-ready dict (the grid,
the costs, every argument; floats as JSON writes them, which read back bit for bit); `replay` runs
them again on fresh planners, one per planner of the run in the same order (a planner keeps the
props' occupancy between its plans, so its queries are replayed in sequence), with the compiled or
the reference search.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from sitrobot.skills import lattice
from sitrobot.skills.lattice import LatticeCosts, LatticePlanner
from sitrobot.skills.lattice_record import query_record  # noqa: F401  (one query as JSON; lattice records)
from sitrobot.skills.planner import Disc, GridPlanner, Rect

Path = list[tuple[float, float, float]] | None


@contextmanager
def recording() -> Iterator[list[dict[str, Any]]]:
    """Record the lattice queries planned inside the block into the list it yields (in call order;
    on leaving, each query's "planner" is the index of its planner in order of first use)."""
    queries: list[dict[str, Any]] = []
    lattice.RECORDERS.append(queries)
    try:
        yield queries
    finally:
        lattice.RECORDERS.remove(queries)
        index: dict[int, int] = {}
        for query in queries:
            query["planner"] = index.setdefault(query["planner"], len(index))


def replay(queries: Sequence[dict[str, Any]], search: str) -> tuple[list[Path], list[float]]:
    """Plan `queries` (as `recording` gives them) again with `search` ("compiled" or "reference"):
    the paths, and each plan's CPU time [s] (`time.process_time`)."""
    planners: dict[int, LatticePlanner] = {}
    paths: list[Path] = []
    times: list[float] = []
    for q in queries:
        planner = planners.get(q["planner"])
        if planner is None:
            grid = GridPlanner(tuple(q["bounds"]), q["resolution"])  # type: ignore[arg-type]
            planner = planners[q["planner"]] = LatticePlanner(
                grid, LatticeCosts(**q["costs"]), search=search,
                wall_clearance_m=q.get("wall_clearance_m", 0.0))  # (recorded before it was: none)
        near = q["near_start_rects"]
        cpu = time.process_time()
        path = planner.plan([Rect(*r) for r in q["rects"]], [Disc(*d) for d in q["discs"]],
                            [Rect(*r) for r in q["parts"]], q["start"], q["goal"], q["carried"],
                            q["tolerance_m"], escape_m=q["escape_m"],
                            near_start_rects=None if near is None else [Rect(*r) for r in near],
                            goal_headings=q["goal_headings"])
        times.append(time.process_time() - cpu)
        paths.append(path)
    return paths, times
