"""The compiled batched kernel for 2x2 matrices: formulas.py's functions compiled by numba, one loop.

numba compiles the very Python functions of sitrobot.situation.formulas (no second copy of any
formula); the loop reads the eight cells of each matrix, runs components -> moments -> location ->
area and writes seven results, so nothing but the inputs and outputs touches memory. Single-threaded
(no `parallel`), so the benchmark measures one core. Imported lazily: `import sitrobot.situation` does
not load numba, and without numba the batched path falls back to vectorised numpy.
"""

from __future__ import annotations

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
    the first matrix with a non-finite cell, or -1."""
    for k in range(robot.shape[0]):
        c = _components(robot[k, 0, 0], robot[k, 0, 1], robot[k, 1, 0], robot[k, 1, 1],
                        human[k, 0, 0], human[k, 0, 1], human[k, 1, 0], human[k, 1, 1])
        if not np.isfinite(c[6]):  # a NaN or inf cell makes Sum(sit) non-finite
            return k
        m = _moments(c[0], c[1], c[2], c[3], c[4], c[5], c[6])
        loc = _location(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9])
        for i in range(6):
            out[i, k] = loc[i]
        areas[k] = _area(loc[0], loc[2], alpha_threshold, beta_threshold)
    return -1


def analyze_2x2(robot: np.ndarray, human: np.ndarray, alpha_threshold: float, beta_threshold: float,
                out: np.ndarray, areas: np.ndarray) -> int:
    """Run the kernel on float64 arrays (N, 2, 2) (any strides); see _analyze_2x2."""
    return int(_analyze_2x2(robot, human, float(alpha_threshold), float(beta_threshold), out, areas))
