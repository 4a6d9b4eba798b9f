"""Counterbalancing: the order in which one participant meets a study's conditions.

    balanced_latin_square(n, row)   Williams' design: over n participants (2n when n is odd) every
                                    condition comes in every position equally often, and every condition
                                    follows every other equally often (first-order carry-over balanced)
    condition_order(scheme, n, index, seed)
                                    "latin_square" (row = participant index), "fixed" (the spec's
                                    order), "random" (a shuffle seeded by the study's seed and the index)

Participant indices count from 1 (participant 1 gets row 0). Pure Python and numpy: no simulation.
"""

from __future__ import annotations

import numpy as np

from sitrobot.errors import UsageError

SCHEMES = ("latin_square", "fixed", "random")


def latin_square_rows(n: int) -> int:
    """How many participants one full balanced square takes: n when n is even, 2n when odd."""
    return n if n % 2 == 0 else 2 * n


def balanced_latin_square(n: int, row: int) -> list[int]:
    """Row `row` (taken modulo `latin_square_rows(n)`) of the balanced Latin square of n conditions.

    The first row is 0, 1, n-1, 2, n-2, ...; row r adds r to it (mod n). For odd n the rows n..2n-1
    are rows 0..n-1 reversed, which balances the carry-over that one square alone cannot.
    """
    if n < 1:
        raise UsageError(f"a Latin square needs at least one condition, got {n}")
    row %= latin_square_rows(n)
    reverse = row >= n
    row %= n
    first, low, high = [0], 1, n - 1
    while len(first) < n:
        first.append(low)
        low += 1
        if len(first) < n:
            first.append(high)
            high -= 1
    order = [(c + row) % n for c in first]
    return order[::-1] if reverse else order


def condition_order(scheme: str, n: int, index: int, seed: int = 0) -> list[int]:
    """The participant's order of conditions 0..n-1 under `scheme`, for participant `index` (1, 2, ...)."""
    if scheme not in SCHEMES:
        raise UsageError(f"unknown order {scheme!r}; known: {', '.join(SCHEMES)}")
    if isinstance(index, bool) or not isinstance(index, int) or index < 1:
        raise UsageError(f"the participant index must be a whole number >= 1, got {index!r}")
    if scheme == "fixed":
        return list(range(n))
    if scheme == "latin_square":
        return balanced_latin_square(n, index - 1)
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))
    return [int(i) for i in rng.permutation(n)]
