"""The compiled batched kernel for 2x2 matrices: formulas.py's functions compiled by numba, one loop.

numba compiles the very Python functions of sitrobot.situation.formulas (no second copy of any
formula); the loop reads the eight cells of each matrix, runs components -> moments -> location ->
area and writes seven results, so nothing but the inputs and outputs touches memory. Single-threaded
(no `parallel`), so the benchmark measures one core. Imported lazily: `import sitrobot.situation` does
not load numba, and without numba the batched path falls back to vectorised numpy.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numba
import numpy as np

from sitrobot.situation import formulas

_JIT = {"cache": True, "error_model": "numpy", "nogil": True}
_components = numba.njit(**_JIT)(formulas.components_2x2)
_moments = numba.njit(**_JIT)(formulas.moments_2x2)
_location = numba.njit(**_JIT)(formulas.location)
_area = numba.njit(**_JIT)(formulas.area_code)


@numba.njit(**_JIT)
def _analyze_2x2(robot, human, alpha_threshold, beta_threshold, out, areas):  # pragma: no cover
    """out (6, N): the location rows in LOCATION_FIELDS order; areas (N,) int8. Returns the index of
    the first matrix with a cell that is not finite or not below LARGEST_OUTCOME in magnitude, or -1."""
    limit = formulas.LARGEST_OUTCOME
    for k in range(robot.shape[0]):
        r0, r1, r2, r3 = robot[k, 0, 0], robot[k, 0, 1], robot[k, 1, 0], robot[k, 1, 1]
        h0, h1, h2, h3 = human[k, 0, 0], human[k, 0, 1], human[k, 1, 0], human[k, 1, 1]
        # NaN compares False, so this refuses NaN and inf as well as outcomes whose squares overflow
        if not (abs(r0) < limit and abs(r1) < limit and abs(r2) < limit and abs(r3) < limit
                and abs(h0) < limit and abs(h1) < limit and abs(h2) < limit and abs(h3) < limit):
            return k
        c = _components(r0, r1, r2, r3, h0, h1, h2, h3)
        m = _moments(c[0], c[1], c[2], c[3], c[4], c[5], c[6])
        loc = _location(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9])
        for i in range(6):
            out[i, k] = loc[i]
        areas[k] = _area(loc[0], loc[2], alpha_threshold, beta_threshold)
    return -1


def _flush_if_formulas_changed() -> None:
    """numba re-validates a cached function against ITS OWN file only: after an edit of formulas.py
    the cached kernel would still run the old formulas. So a hash of formulas.py is kept beside the
    cache, and the kernel's cached code is dropped when it differs (it recompiles on first use)."""
    cache = getattr(_analyze_2x2, "_cache", None)
    folder = getattr(cache, "_cache_path", None)
    if folder is None or not hasattr(cache, "flush"):
        return
    digest = hashlib.sha256(Path(formulas.__file__).read_bytes()).hexdigest()
    stamp = Path(folder) / "kernel.formulas.sha256"
    try:
        if stamp.read_text() == digest:
            return
    except OSError:
        pass
    try:
        cache.flush()
        stamp.write_text(digest)
    except OSError:  # a read-only install: nothing was cached by this process either
        pass


_flush_if_formulas_changed()


def analyze_2x2(robot: np.ndarray, human: np.ndarray, alpha_threshold: float, beta_threshold: float,
                out: np.ndarray, areas: np.ndarray) -> int:
    """Run the kernel on float64 arrays (N, 2, 2) (any strides); see _analyze_2x2."""
    return int(_analyze_2x2(robot, human, float(alpha_threshold), float(beta_threshold), out, areas))
