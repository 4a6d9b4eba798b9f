"""Situation analysis (Wagner & Arkin): outcome matrices, their deconstruction, their location in
interdependence space, the nine transformations, the mapping f and the whole decide() process.

numpy only: importing this package loads no MuJoCo, dm_control or scipy.

    >>> from sitrobot.situation import figure1, decide
    >>> d = decide(figure1("dependent", victims=4, hazards=2))
    >>> d.area, d.transformation, d.action_label
    ('l_hh', 'max_joint', 'rescue')
"""

from sitrobot.situation.batch import (
    BatchAnalysis,
    BatchDecision,
    analyze_batch,
    decide_batch,
    partner_actions,
)
from sitrobot.situation.conventions import CONVENTIONS, Convention, get_convention
from sitrobot.situation.decomposition import (
    Components2x2,
    Moments,
    PersonDecomposition,
    components_2x2,
    decompose,
    moments_from_components,
    moments_general,
)
from sitrobot.situation.figure1 import ACTIONS, CONDITIONS, figure1
from sitrobot.situation.location import LOCATION_FIELDS, Location, LocationArrays, location_arrays
from sitrobot.situation.mapping import AREA_NAMES, DEFAULT_MAPPING, Mapping
from sitrobot.situation.matrix import OutcomeMatrix
from sitrobot.situation.partner import PARTNER_TYPES, PartnerBelief
from sitrobot.situation.process import Decision, analyze, decide, transform
from sitrobot.situation.transformations import (
    TRANSFORMATION_NAMES,
    get_transformation,
    known_transformations,
    register_transformation,
    select_action,
    select_actions,
)

__all__ = [
    "ACTIONS", "AREA_NAMES", "CONDITIONS", "CONVENTIONS", "DEFAULT_MAPPING", "LOCATION_FIELDS",
    "PARTNER_TYPES", "TRANSFORMATION_NAMES", "BatchAnalysis", "BatchDecision", "Components2x2",
    "Convention", "Decision", "Location", "LocationArrays", "Mapping", "Moments", "OutcomeMatrix",
    "PartnerBelief", "PersonDecomposition", "analyze", "analyze_batch", "components_2x2", "decide",
    "decide_batch", "decompose", "figure1", "get_convention", "get_transformation",
    "known_transformations", "location_arrays", "moments_from_components", "moments_general",
    "partner_actions", "register_transformation", "select_action", "select_actions", "transform",
]
