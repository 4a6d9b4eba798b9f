"""`sitrobot bench planner`: the lattice planner's compiled search against its pure-Python reference,
on the planning queries of a Figure 8 trial.

The queries are recorded (`sitrobot.skills.lattice_queries.recording`) from one trial of Figure 8 (by
default its costliest: seed 2008, dependent condition, max_own, trial 14, 6 victims and 113 simulated
seconds, a joint carry replanning every few seconds) or read from a file of recorded queries. They are
then planned again, in the order the trial planned them, on fresh planners: by the reference search
and by the compiled one, `repeats` rounds of each, alternating, after one untimed round of each
(imports, numba's load of its cached code, first allocations). The figures are the CPU time
(`time.process_time`) of `LatticePlanner.plan` summed over the queries, per plan and their ratio
`speedup`; and `same_paths`: whether both searches returned the same path for every query, pose
for pose (as tests/skills/test_lattice_search.py asserts).
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

from sitrobot.errors import UsageError

TRIAL = ("dependent-max_own", 14)  # Figure 8's costliest trial at its seed: (condition, index)
# what `sitrobot.skills.lattice_queries.query_record` writes for each query
KEYS = ("planner", "bounds", "resolution", "costs", "rects", "discs", "parts", "start", "goal", "carried",
        "tolerance_m", "escape_m", "near_start_rects", "goal_headings")


def record_trial(condition: str = TRIAL[0], index: int = TRIAL[1], seed: int | None = None,
                 ) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """The lattice queries of trial `index` of Figure 8's `condition` (experiment seed `seed`, default
    Figure 8's), and the trial's result."""
    from sitrobot.experiments.cleanup import DEFAULT_SEED, figure8_conditions
    from sitrobot.experiments.trials import plan
    from sitrobot.skills.lattice_queries import recording
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    conditions = figure8_conditions()
    if condition not in conditions:
        raise UsageError(f"no Figure 8 condition {condition!r} (one of {', '.join(conditions)})")
    trials = plan({condition: conditions[condition]}, index + 1, DEFAULT_SEED if seed is None else seed)
    trial = trials[index]
    with recording() as queries:
        result = run_trial(trial.config, trial.seed)
    return queries, result


def read_queries(path: Path) -> list[dict[str, Any]]:
    """Recorded queries from a JSON file (a list, as `recording` gives them)."""
    try:
        queries = json.loads(path.read_text())
    except (OSError, ValueError) as error:
        raise UsageError(f"cannot read lattice queries from {path}: {error}") from None
    if not isinstance(queries, list) or not all(isinstance(q, dict) for q in queries):
        raise UsageError(f"{path} holds no list of lattice queries")
    for index, query in enumerate(queries):
        missing = [key for key in KEYS if key not in query]
        if missing:
            raise UsageError(f"{path}: lattice query {index} has no {missing[0]!r}")
    return queries


def compare(queries: list[dict[str, Any]], repeats: int = 3) -> dict[str, Any]:
    """Plan `queries` with both searches (see the module doc); the figures as a dict."""
    from sitrobot.skills.lattice_queries import replay

    if repeats < 1:
        raise UsageError(f"--repeats must be at least 1, got {repeats}")
    if not queries:
        raise UsageError("no lattice queries to plan")
    try:
        reference_paths, _ = replay(queries, "reference")  # untimed: imports and first allocations
    except (TypeError, ValueError, IndexError, KeyError) as error:
        raise UsageError(f"a lattice query cannot be planned: {error}") from None
    compiled_paths, _ = replay(queries, "compiled")
    same = reference_paths == compiled_paths
    cpu = {"reference": 0.0, "compiled": 0.0}
    for _ in range(repeats):
        for search in cpu:
            paths, times = replay(queries, search)
            cpu[search] += sum(times)
            same = same and paths == reference_paths
    plans = len(queries) * repeats
    return {
        "queries": len(queries),
        "paths_found": sum(p is not None for p in reference_paths),
        "repeats": repeats,
        "reference_ms_per_plan": 1e3 * cpu["reference"] / plans,
        "compiled_ms_per_plan": 1e3 * cpu["compiled"] / plans,
        "reference_cpu_s": cpu["reference"] / repeats,
        "compiled_cpu_s": cpu["compiled"] / repeats,
        "speedup": cpu["reference"] / cpu["compiled"],
        "same_paths": bool(same),
    }


def planner_figures(queries_file: Path | None = None, repeats: int = 3, save: Path | None = None,
                    ) -> dict[str, Any]:
    """`sitrobot bench planner`'s figures: from `queries_file`, else from Figure 8's costliest trial
    (then also its simulated seconds and, with `save`, the queries written there)."""
    figures: dict[str, Any] = {}
    if queries_file is not None:
        queries = read_queries(queries_file)
        figures["source"] = str(queries_file)
    else:
        cpu = time.process_time()
        queries, result = record_trial()
        figures.update({"source": f"figure8 seed 2008 {TRIAL[0]} trial {TRIAL[1]}",
                        "trial_sim_s": result["sim_time_s"], "trial_cpu_s": time.process_time() - cpu})
        if save is not None:
            save.write_text(json.dumps(queries))
    figures.update(compare(queries, repeats))
    return figures
