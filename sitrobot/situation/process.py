"""decide(): the whole process of the paper's Figure 5 for one outcome matrix.

1. the outcome matrix (given), 2. its deconstruction (Figure 3), 3. its location (Table 1),
4. the transformation f(location) (Figure 4), 5. the effective matrix, 6. the robot's action: the row of
the effective matrix's greatest cell (ties by a documented rule, sitrobot.situation.ties).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from sitrobot.situation.conventions import Convention, get_convention
from sitrobot.situation.decomposition import (
    components_2x2,
    components_dict_2x2,
    moments_dict,
    moments_from_components,
    moments_general,
)
from sitrobot.situation.delta_mapping import DeltaMapping
from sitrobot.situation.location import Location, location_arrays
from sitrobot.situation.mapping import DEFAULT_MAPPING, Mapping
from sitrobot.situation.matrix import OutcomeMatrix
from sitrobot.situation.ties import check_tie, select_actions_tied
from sitrobot.situation.transformations import apply


@dataclass(frozen=True)
class Decision:
    """Everything decide() worked out for one situation."""

    matrix: OutcomeMatrix
    convention: str
    components: dict[str, float]  # 2x2: signed bc/pc/jc of robot (_r) and human (_h); else the moments
    location: Location
    area: str
    transformation: str
    effective: np.ndarray  # (n, m) effective matrix of the robot
    action_index: int  # the robot's action (row)
    action_label: str
    tie: str = "first"  # the tie rule the action was chosen by (sitrobot.situation.ties)

    def to_dict(self) -> dict[str, Any]:
        return {
            "convention": self.convention,
            **self.location.to_dict(),
            "location": self.area,
            "transformation": self.transformation,
            "robot_action": self.action_label,
            "robot_action_index": self.action_index,
            "tie": self.tie,
            "components": dict(self.components),
            "effective": self.effective.tolist(),
            "matrix": self.matrix.to_dict(),
        }


def analyze(
    matrix: OutcomeMatrix, convention: str | Convention = "kelley"
) -> tuple[dict[str, float], Location]:
    """Steps 2-3 of Figure 5: the components (or moments) and the location of one situation."""
    conv = get_convention(convention)
    robot, human = conv.orient(matrix.robot[None], matrix.human[None])
    if matrix.shape == (2, 2):
        comps = components_2x2(robot, human)
        moments = moments_from_components(comps)
        components = components_dict_2x2(comps)
    else:
        moments = moments_general(robot, human)
        components = moments_dict(moments)
    return components, Location.from_arrays(location_arrays(moments))


def transform(name: str, matrix: OutcomeMatrix, convention: str | Convention = "kelley") -> np.ndarray:
    """The robot's effective matrix (n, m) under transformation `name`."""
    conv = get_convention(convention)
    return apply(name, matrix.robot, matrix.human, conv.absolute_max_diff)


def decide(
    matrix: OutcomeMatrix,
    convention: str | Convention = "kelley",
    mapping: Mapping | DeltaMapping = DEFAULT_MAPPING,
    transformation: str | None = None,
    rng: np.random.Generator | None = None,
    tie: str = "first",
) -> Decision:
    """Figure 5 for one matrix. transformation=None: f(location) picks it; a name: that fixed control.

    Ties between equally good actions: tie="first" (default) gives the lowest row; tie="partner" the
    tied row best in the column the partner takes acting max_own on this matrix, then the lowest
    (sitrobot.situation.ties). With `rng`, rows still tied are broken at random instead.
    """
    if not isinstance(matrix, OutcomeMatrix):
        raise ValueError(f"decide() needs an OutcomeMatrix, got {type(matrix).__name__}")
    check_tie(tie)
    conv = get_convention(convention)
    components, location = analyze(matrix, conv)
    area = mapping.area(location)
    name = mapping.transformation(area) if transformation is None else transformation
    effective = transform(name, matrix, conv)
    effective.setflags(write=False)
    action = int(select_actions_tied(effective, matrix.robot, matrix.human, tie, rng))
    return Decision(matrix, conv.name, components, location, area, name, effective, action,
                    matrix.robot_actions[action], tie)
