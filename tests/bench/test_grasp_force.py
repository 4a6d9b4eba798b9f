"""The grasp-force monitor reads contact forces where they belong to the solve (after mj_step2): a box
resting on a "pad" shows its weight, and stepping through the monitor is bit-identical to
physics.step(). (Read after physics.step(), i.e. after mj_step1, the same call returns whatever memory
lies under the new constraint rows: the once-reported 69 kN spike, docs/behaviours.md; being undefined,
that is not tested.)"""

import numpy as np
import pytest
from dm_control import mujoco as dm_mujoco

from sitrobot.bench.grasp_force import GraspForceMonitor, grasp_force_bound_n

XML = """<mujoco><option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
<worldbody><geom name="floor" type="plane" size="1 1 0.1"/>
<body name="pad" pos="0 0 0.05"><freejoint/><geom name="pad" type="box" size="0.1 0.1 0.05" mass="2"/></body>
<body name="prop" pos="0.01 0 0.15"><freejoint/><geom name="prop" type="box" size="0.05 0.05 0.05" mass="1"/>
</body></worldbody></mujoco>"""


def _physics():
    physics = dm_mujoco.Physics.from_xml_string(XML)
    return physics, GraspForceMonitor(physics, np.array([physics.model.name2id("pad", "geom")]),
                                      np.array([physics.model.name2id("prop", "geom")]))


def test_a_resting_box_weighs_its_weight_and_stepping_is_unchanged():
    physics, monitor = _physics()
    reference = dm_mujoco.Physics.from_xml_string(XML)
    for _ in range(500):
        monitor.step()
        reference.step()
    np.testing.assert_array_equal(physics.data.qpos, reference.data.qpos)
    np.testing.assert_array_equal(physics.data.qvel, reference.data.qvel)
    assert monitor.measure() == pytest.approx(9.81, rel=0.02)  # 1 kg at rest on the pad [N]


def test_the_bound_is_the_gripper_limit_plus_the_heaviest_weight():
    assert grasp_force_bound_n(9.0) == pytest.approx(52.0 + 9.0 * 9.81)
