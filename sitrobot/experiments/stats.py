"""Small statistics helpers of the numerical experiments: t-intervals and paired tests.

Student's t distribution comes from scipy.special (stdtrit: quantile, stdtr: distribution function),
which imports in a third of the time scipy.stats takes; the values are scipy.stats' own.
"""

from __future__ import annotations

import numpy as np


def mean_ci95(values: np.ndarray) -> tuple[float, float, int]:
    """(mean, half-width of the two-sided 95% Student-t interval, n) of a 1-D sample."""
    from scipy.special import stdtrit

    values = np.asarray(values, dtype=np.float64)
    n = int(values.size)
    if n == 0:
        raise ValueError("a confidence interval needs at least one value")
    mean = float(values.mean())
    if n == 1:
        return mean, float("nan"), 1
    sem = float(values.std(ddof=1)) / np.sqrt(n)
    return mean, float(stdtrit(n - 1, 0.975) * sem), n


def paired_p(a: np.ndarray, b: np.ndarray) -> float:
    """Two-tailed p-value of the paired t-test of equal means (1.0 when the pairs never differ)."""
    from scipy.special import stdtr

    diff = np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64)
    if np.all(diff == diff[0]):
        return 1.0 if diff[0] == 0 else 0.0
    n = diff.size
    t = diff.mean() / (diff.std(ddof=1) / np.sqrt(n))
    return float(2.0 * stdtr(n - 1, -abs(t)))  # as scipy.stats.ttest_rel(a, b).pvalue


def stat_dict(values: np.ndarray) -> dict[str, float | int]:
    mean, ci, n = mean_ci95(values)
    return {"mean": mean, "ci95": ci, "n": n}


def means_ci95(values: np.ndarray, axis: int = -1) -> tuple[np.ndarray, np.ndarray]:
    """(means, 95% Student-t half-widths) of many samples at once, each along `axis` (n >= 2 there)."""
    from scipy.special import stdtrit

    values = np.asarray(values, dtype=np.float64)
    n = values.shape[axis]
    if n < 2:
        raise ValueError(f"a confidence interval of a sample needs at least two values, got {n}")
    sem = values.std(axis=axis, ddof=1) / np.sqrt(n)
    return values.mean(axis=axis), stdtrit(n - 1, 0.975) * sem
