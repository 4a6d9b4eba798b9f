"""The plug-in's controller takes a DeltaMapping (symmetry-aware f) as it takes a Mapping."""

import numpy as np
from dm_env import specs

from sitrobot.plugin import SituationController
from sitrobot.plugin.encoding import area_names
from sitrobot.situation import DeltaMapping, OutcomeMatrix, decide


def test_a_delta_mapping_chooses_by_area_and_delta_bin():
    # only the partner's choice (the columns) moves either outcome: delta = -1, alpha_R = 1, beta = 1
    partner_holds_control = OutcomeMatrix([[10, 2], [10, 2]], [[9, 1], [9, 1]])
    mine = DeltaMapping(delta_edges=(-0.5, 0.0, 0.5), f={"l_hh:d0": "max_own"})
    controller = SituationController(lambda state: partner_holds_control,
                                     [lambda state, i=i: np.array([float(i)]) for i in range(2)],
                                     mapping=mine)
    controller.bind_action_spec(specs.BoundedArray((1,), np.float64, minimum=-2.0, maximum=2.0))
    controller.act(0.0, state=None)
    record = controller.current
    assert (record.area, record.transformation) == ("l_hh:d0", "max_own")
    assert record.action_index == decide(partner_holds_control, mapping=mine).action_index
    assert area_names(mine)[:4] == ("l_l:d0", "l_l:d1", "l_l:d2", "l_l:d3")
