"""The batched path: N outcome matrices analysed (and decided) at once.

Every formula is the one of sitrobot.situation.formulas, which the single-matrix path runs too. 2x2
batches go through the compiled kernel (sitrobot.situation.kernel: those same functions compiled by
numba, one pass over the data) or, with backend="numpy" or without numba, through the same functions
on numpy arrays in cache-sized chunks; n x m batches use the general sums of squares.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sitrobot.situation.conventions import Convention, get_convention
from sitrobot.situation.decomposition import components_2x2, moments_from_components, moments_general
from sitrobot.situation.delta_mapping import DeltaMapping
from sitrobot.situation.formulas import LARGEST_OUTCOME
from sitrobot.situation.location import LOCATION_FIELDS, Location, LocationArrays, location_arrays
from sitrobot.situation.mapping import DEFAULT_MAPPING, Mapping
from sitrobot.situation.ties import check_tie, select_actions_tied
from sitrobot.situation.ties import partner_actions as _partner_actions
from sitrobot.situation.transformations import apply

# numpy backend: matrices per chunk, so the ~40 temporaries of a chunk stay in a core's L2 cache
CHUNK = 4096
BACKENDS = ("auto", "numba", "numpy")


@dataclass(frozen=True)
class BatchAnalysis:
    """Locations (NaN where 0/0) and area codes (indices into area_names) of N matrices."""

    location: LocationArrays
    areas: np.ndarray  # (N,) int8
    area_names: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.areas)

    def location_of(self, k: int) -> Location:
        return Location.from_arrays(self.location, k)

    def area_of(self, k: int) -> str:
        return self.area_names[int(self.areas[k])]


def _check_batch(robot: np.ndarray, human: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    robot = np.asarray(robot, dtype=np.float64)
    human = np.asarray(human, dtype=np.float64)
    if robot.ndim != 3:
        raise ValueError(f"a batch of outcome matrices must be (N, n, m), got robot shape {robot.shape}")
    if robot.shape != human.shape:
        raise ValueError(f"robot batch is {robot.shape} but human batch is {human.shape}")
    if 0 in robot.shape:
        raise ValueError(f"the batch is empty (shape {robot.shape})")
    return robot, human


def _in_range(values: np.ndarray) -> bool:
    """Whether every cell is finite and below LARGEST_OUTCOME in magnitude (NaN compares False)."""
    return bool(values.max() < LARGEST_OUTCOME and values.min() > -LARGEST_OUTCOME)


def _refuse_bad_cells(robot: np.ndarray, human: np.ndarray, offset: int = 0) -> None:
    """Raise naming the first matrix with a non-finite or too large cell (call when there is one)."""
    finite = np.isfinite(robot).all(axis=(-2, -1)) & np.isfinite(human).all(axis=(-2, -1))
    small = ((np.abs(robot) < LARGEST_OUTCOME).all(axis=(-2, -1))
             & (np.abs(human) < LARGEST_OUTCOME).all(axis=(-2, -1)))
    k = int(np.argmax(~(finite & small)))
    what = ("has a non-finite outcome" if not finite[k] else
            f"has an outcome too large to analyse (|outcome| must be below {LARGEST_OUTCOME:g})")
    raise ValueError(f"matrix {offset + k} of the batch {what}")


def numba_available() -> bool:
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _backend(backend: str) -> str:
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; known: {', '.join(BACKENDS)}")
    if backend == "auto":
        return "numba" if numba_available() else "numpy"
    if backend == "numba" and not numba_available():
        raise ValueError("backend 'numba' needs the numba package (pip install numba)")
    return backend


def analyze_batch(
    robot: np.ndarray,
    human: np.ndarray,
    convention: str | Convention = "kelley",
    mapping: Mapping | DeltaMapping = DEFAULT_MAPPING,
    backend: str = "auto",
    chunk: int = CHUNK,
) -> BatchAnalysis:
    """Location and area of N matrices: robot and human outcomes arrays (N, n, m), robot = rows.

    `mapping` must be a sitrobot.situation.Mapping (or a DeltaMapping, whose base's thresholds the kernel
    reads before its delta bins refine the areas) for the compiled kernel; any other object with
    `areas(location)` and `area_names` takes the numpy route for the areas.
    """
    conv = get_convention(convention)
    robot, human = _check_batch(robot, human)
    robot, human = conv.orient(robot, human)
    n_total = robot.shape[0]
    if robot.shape[1:] != (2, 2):
        if not (_in_range(robot) and _in_range(human)):
            _refuse_bad_cells(robot, human)
        location = location_arrays(moments_general(robot, human))
        return BatchAnalysis(location, mapping.areas(location), mapping.area_names)
    backend = _backend(backend)
    base = mapping.base if isinstance(mapping, DeltaMapping) else mapping
    if backend == "numba" and isinstance(base, Mapping):
        from sitrobot.situation import kernel

        out = np.empty((len(LOCATION_FIELDS), n_total))
        areas = np.empty(n_total, dtype=np.int8)
        bad = kernel.analyze_2x2(robot, human, base.alpha_threshold, base.beta_threshold, out, areas)
        if bad >= 0:
            _refuse_bad_cells(robot[bad:bad + 1], human[bad:bad + 1], bad)
        if isinstance(mapping, DeltaMapping):  # the base area of each matrix, cut by its delta
            areas = mapping.refine(areas, out[LOCATION_FIELDS.index("delta")])
        return BatchAnalysis(LocationArrays(*out), areas, mapping.area_names)
    out = np.empty((len(LOCATION_FIELDS), n_total))
    areas = np.empty(n_total, dtype=np.int8)
    for start in range(0, n_total, chunk):
        stop = min(start + chunk, n_total)
        if not (_in_range(robot[start:stop]) and _in_range(human[start:stop])):
            _refuse_bad_cells(robot[start:stop], human[start:stop], start)
        comps = components_2x2(robot[start:stop], human[start:stop])
        location = location_arrays(moments_from_components(comps))
        out[:, start:stop] = location
        areas[start:stop] = mapping.areas(location)
    return BatchAnalysis(LocationArrays(*out), areas, mapping.area_names)


@dataclass(frozen=True)
class BatchDecision:
    """Figure 5 for N matrices: the analysis, the transformation used and the robot's action of each."""

    analysis: BatchAnalysis | None  # None when a fixed transformation made the analysis unnecessary
    transformations: tuple[str, ...]  # names indexed by `transformation_codes`
    transformation_codes: np.ndarray  # (N,) int
    actions: np.ndarray  # (N,) robot action (row) indices


def decide_batch(
    robot: np.ndarray,
    human: np.ndarray,
    convention: str | Convention = "kelley",
    mapping: Mapping | DeltaMapping = DEFAULT_MAPPING,
    transformation: str | None = None,
    rng: np.random.Generator | None = None,
    tie: str = "first",
) -> BatchDecision:
    """decide() for N matrices (N, n, m); transformation=None uses f(location), else that control.

    `tie`: how equally good robot actions are told apart, "first" or "partner" (sitrobot.situation.ties).
    """
    conv = get_convention(convention)
    check_tie(tie)
    robot, human = _check_batch(robot, human)
    if transformation is not None:
        effective = apply(transformation, robot, human, conv.absolute_max_diff)
        codes = np.zeros(robot.shape[0], dtype=np.int64)
        return BatchDecision(None, (transformation,), codes,
                             select_actions_tied(effective, robot, human, tie, rng))
    analysis = analyze_batch(robot, human, conv, mapping)
    names = tuple(dict.fromkeys(mapping.transformation(a) for a in mapping.area_names))
    area_to_code = np.array([names.index(mapping.transformation(a)) for a in mapping.area_names])
    codes = area_to_code[analysis.areas]
    actions = np.empty(robot.shape[0], dtype=np.int64)
    for code, name in enumerate(names):
        chosen = codes == code
        if chosen.any():
            effective = apply(name, robot[chosen], human[chosen], conv.absolute_max_diff)
            actions[chosen] = select_actions_tied(effective, robot[chosen], human[chosen], tie, rng)
    return BatchDecision(analysis, names, codes, actions)


def partner_actions(
    robot: np.ndarray,
    human: np.ndarray,
    transformation: str = "max_own",
    rng: np.random.Generator | None = None,
    convention: str | Convention = "kelley",
) -> np.ndarray:
    """The human's action (column) of N matrices when it acts by a fixed transformation on the
    original matrix, seen from its side (as decide(m.swapped(), transformation=...))."""
    robot, human = _check_batch(robot, human)
    conv = get_convention(convention)
    return _partner_actions(robot, human, transformation, rng, conv.absolute_max_diff)
