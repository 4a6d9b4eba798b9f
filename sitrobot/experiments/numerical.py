"""What the numerical experiments (Table 3, Figure 9, finer mappings) share: random matrices and the
robot's outcome of an action pair.

Random matrices follow section 3.4: both persons' outcomes are random integers "between 0 and 24"; the
published numbers come from the 24 values 0..23 (as Java's nextInt(24) gives), so that is the default.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sitrobot.errors import UsageError

VALUES = 24  # outcomes are integers 0 .. VALUES - 1


def random_matrices(rng: np.random.Generator, n: int, values: int = VALUES) -> tuple[np.ndarray, np.ndarray]:
    """n random 2x2 situations: (robot, human) float arrays (n, 2, 2) of integers 0 .. values - 1."""
    cells = rng.integers(0, values, size=(2, n, 2, 2))
    return cells[0].astype(np.float64), cells[1].astype(np.float64)


def outcome(values: np.ndarray, robot_actions: np.ndarray, human_actions: np.ndarray) -> np.ndarray:
    """values[k, robot_actions[k], human_actions[k]] for every k: one person's outcome of each pair."""
    k = np.arange(values.shape[0])
    return values[k, robot_actions, human_actions]


def best_response(robot: np.ndarray, human_actions: np.ndarray) -> np.ndarray:
    """The robot's greatest outcome given the partner's actual action (complete a priori knowledge)."""
    k = np.arange(robot.shape[0])
    return robot[k, :, human_actions].max(axis=-1)


# The most random matrices one experiment holds at once (~300 bytes each with their outcomes): beyond
# it a run would exhaust a machine like this one's memory, so such sizes are refused as bad input.
MAX_MATRICES = 5_000_000


def at_most(count: int, what: str, limit: int = MAX_MATRICES) -> None:
    """UsageError when `count` matrices (described by `what`) exceed `limit`."""
    if count > limit:
        raise UsageError(f"{what} = {count:,} matrices, more than the {limit:,} that fit in memory at once")


def positive_int(value: object, name: str, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise UsageError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return value


def seed_value(value: object, name: str = "seed") -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise UsageError(f"{name} must be a non-negative integer, got {value!r}")
    return value


def convention_name(value: object, name: str = "convention") -> str:
    """The name of a known convention (or of a Convention); UsageError naming `name` otherwise."""
    from sitrobot.situation.conventions import CONVENTIONS, Convention

    if isinstance(value, Convention):
        return value.name
    if not isinstance(value, str) or value not in CONVENTIONS:
        raise UsageError(f"unknown {name} {value!r}; known: {', '.join(CONVENTIONS)}")
    return value


def same_name(name: str) -> str:
    """How a checked argument is named in messages by default: its own (spec) name."""
    return name


def output_folder(out: str | Path) -> Path:
    """`out` as a folder that exists (made if missing); UsageError naming it when it cannot be."""
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise UsageError(f"output folder {out} exists and is not a folder") from None
    except OSError as error:
        raise UsageError(f"cannot make output folder {out}: {error.strerror or error}") from None
    return out
