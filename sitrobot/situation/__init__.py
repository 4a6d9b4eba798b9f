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
from sitrobot.situation.delta_mapping import DeltaMapping
from sitrobot.situation.figure1 import ACTIONS, CONDITIONS, OBJECT_CLASSES, TARGET_CLASS, VALUES, figure1
from sitrobot.situation.learned import Deliveries, DeliveryPosterior
from sitrobot.situation.location import LOCATION_FIELDS, Location, LocationArrays, location_arrays
from sitrobot.situation.mapping import AREA_NAMES, DEFAULT_MAPPING, Mapping
from sitrobot.situation.matrix import OutcomeMatrix
from sitrobot.situation.partner import PARTNER_TYPES, PartnerBelief
from sitrobot.situation.process import Decision, analyze, decide, transform
from sitrobot.situation.ties import TIE_RULES
from sitrobot.situation.transformations import (
    TRANSFORMATION_NAMES,
    get_transformation,
    known_transformations,
    register_transformation,
    select_action,
    select_actions,
)
from sitrobot.situation.uncertainty import (
    DIMENSIONS,
    UNCERTAIN_RULES,
    LocationDistribution,
    UncertainDecision,
    decide_uncertain,
    location_distribution,
)

__all__ = [
    "ACTIONS", "AREA_NAMES", "CONDITIONS", "CONVENTIONS", "DEFAULT_MAPPING", "DIMENSIONS", "LOCATION_FIELDS",
    "OBJECT_CLASSES", "PARTNER_TYPES", "TARGET_CLASS", "TIE_RULES", "TRANSFORMATION_NAMES", "UNCERTAIN_RULES",
    "VALUES", "BatchAnalysis", "BatchDecision", "Components2x2", "Convention", "Decision", "DeltaMapping",
    "Deliveries", "DeliveryPosterior", "Location", "LocationArrays", "LocationDistribution", "Mapping",
    "Moments", "OutcomeMatrix", "PartnerBelief", "PersonDecomposition", "UncertainDecision", "analyze",
    "analyze_batch", "components_2x2", "decide", "decide_batch", "decide_uncertain", "decompose", "figure1",
    "get_convention", "get_transformation", "known_transformations", "location_arrays",
    "location_distribution", "moments_from_components", "moments_general", "partner_actions",
    "register_transformation", "select_action", "select_actions", "transform",
]
