"""The outcome matrix: both persons' outcomes for every pair of actions (robot = rows, human = columns)."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from sitrobot.situation.formulas import LARGEST_OUTCOME


def _as_outcomes(values: Any, who: str) -> np.ndarray:
    """A finite float array (n, m) from nested sequences; ValueError naming the bad part otherwise."""
    if isinstance(values, np.ndarray):
        rows = values.tolist() if values.ndim == 2 else None
        if rows is None:
            raise ValueError(f"{who} outcomes must be 2-D (rows x columns), got {values.ndim}-D")
    else:
        if isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
            raise ValueError(f"{who} outcomes must be a list of rows, got {type(values).__name__}")
        rows = list(values)
    if not rows:
        raise ValueError(f"{who} outcomes are empty")
    width = None
    for i, row in enumerate(rows):
        if isinstance(row, (str, bytes)) or not isinstance(row, Sequence):
            raise ValueError(f"{who} outcomes row {i} is not a list of numbers")
        if len(row) == 0:
            raise ValueError(f"{who} outcomes row {i} is empty")
        if width is None:
            width = len(row)
        elif len(row) != width:
            raise ValueError(f"{who} outcomes are ragged: row 0 has {width} cells, row {i} has {len(row)}")
        for j, cell in enumerate(row):
            # bool is an int subclass but never an outcome
            if isinstance(cell, bool) or not isinstance(cell, (int, float, np.integer, np.floating)):
                raise ValueError(f"{who} outcome [{i}][{j}] is not a number: {cell!r}")
            if not math.isfinite(float(cell)):
                raise ValueError(f"{who} outcome [{i}][{j}] is not finite: {cell!r}")
            if abs(float(cell)) >= LARGEST_OUTCOME:
                raise ValueError(f"{who} outcome [{i}][{j}] is too large to analyse: {cell!r} (|outcome| "
                                 f"must be below {LARGEST_OUTCOME:g}; rescale, no location value changes)")
    array = np.array(rows, dtype=np.float64)
    array.setflags(write=False)
    return array


def _as_labels(labels: Sequence[str] | None, count: int, who: str) -> tuple[str, ...]:
    if labels is None:
        return tuple(str(k) for k in range(count))
    if isinstance(labels, str):
        labels = [part.strip() for part in labels.split(",")]
    labels = tuple(labels)
    if len(labels) != count:
        raise ValueError(f"{who} has {count} actions but {len(labels)} labels were given")
    for label in labels:
        if not isinstance(label, str) or not label:
            raise ValueError(f"{who} action labels must be non-empty strings, got {label!r}")
    if len(set(labels)) != len(labels):
        duplicates = sorted({lab for lab in labels if labels.count(lab) > 1})
        raise ValueError(f"{who} action labels are duplicated: {', '.join(duplicates)}")
    return labels


@dataclass(frozen=True, init=False, eq=False)
class OutcomeMatrix:
    """An immutable two-person outcome matrix.

    ``robot[i, j]`` and ``human[i, j]`` are the robot's and the human's outcomes (any utility unit) when
    the robot takes action i (row) and the human action j (column). Both arrays are read-only float64 of
    shape (n robot actions, m human actions). Labels default to "0", "1", ...
    """

    robot: np.ndarray
    human: np.ndarray
    robot_actions: tuple[str, ...]
    human_actions: tuple[str, ...]

    def __init__(
        self,
        robot: Any,
        human: Any,
        robot_actions: Sequence[str] | None = None,
        human_actions: Sequence[str] | None = None,
    ) -> None:
        r = _as_outcomes(robot, "robot")
        h = _as_outcomes(human, "human")
        if r.shape != h.shape:
            raise ValueError(f"robot outcomes are {r.shape[0]}x{r.shape[1]} but human outcomes are "
                             f"{h.shape[0]}x{h.shape[1]}; both must be (robot actions x human actions)")
        object.__setattr__(self, "robot", r)
        object.__setattr__(self, "human", h)
        object.__setattr__(self, "robot_actions", _as_labels(robot_actions, r.shape[0], "robot"))
        object.__setattr__(self, "human_actions", _as_labels(human_actions, r.shape[1], "human"))

    @property
    def shape(self) -> tuple[int, int]:
        """(n robot actions, m human actions)."""
        return self.robot.shape  # type: ignore[return-value]

    def swapped(self) -> OutcomeMatrix:
        """The same situation seen by the human: the human becomes the row chooser ("robot" role)."""
        return OutcomeMatrix(self.human.T, self.robot.T, self.human_actions, self.robot_actions)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, OutcomeMatrix):
            return NotImplemented
        return (np.array_equal(self.robot, other.robot) and np.array_equal(self.human, other.human)
                and self.robot_actions == other.robot_actions and self.human_actions == other.human_actions)

    def __hash__(self) -> int:
        return hash((self.robot.tobytes(), self.human.tobytes(), self.robot_actions, self.human_actions))

    def __repr__(self) -> str:
        return (f"OutcomeMatrix(robot={self.robot.tolist()}, human={self.human.tolist()}, "
                f"robot_actions={self.robot_actions}, human_actions={self.human_actions})")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: {"robot": rows, "human": rows, "robot_actions": [..], "human_actions": [..]}."""
        return {"robot": self.robot.tolist(), "human": self.human.tolist(),
                "robot_actions": list(self.robot_actions), "human_actions": list(self.human_actions)}

    @classmethod
    def from_dict(cls, data: Any) -> OutcomeMatrix:
        if not isinstance(data, dict):
            raise ValueError(f"an outcome matrix must be a JSON object, got {type(data).__name__}")
        missing = [key for key in ("robot", "human") if key not in data]
        if missing:
            raise ValueError(f"outcome matrix lacks {' and '.join(repr(k) for k in missing)}")
        unknown = set(data) - {"robot", "human", "robot_actions", "human_actions"}
        if unknown:
            raise ValueError(f"outcome matrix has unknown key(s) {sorted(unknown)}; "
                             "known: robot, human, robot_actions, human_actions")
        return cls(data["robot"], data["human"], data.get("robot_actions"), data.get("human_actions"))

    def to_json(self) -> str:
        return json.dumps(self.to_dict())

    @classmethod
    def from_json(cls, text: str) -> OutcomeMatrix:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise ValueError(f"outcome matrix is not valid JSON: {error}") from None
        return cls.from_dict(data)
