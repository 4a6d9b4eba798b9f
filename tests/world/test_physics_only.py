"""A scene compiled for physics alone: draw-only geoms left out, the dynamics' constants untouched."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sitrobot.world.physics_only import compile_physics, differences, draw_only_geoms, without_geoms
from sitrobot.world.scene import build_scene

SMALL = """
<mujoco>
  <default><default class="paint"><geom contype="0" conaffinity="0" group="2"/></default></default>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="box" pos="0 0 0.2">
      <freejoint/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
      <geom name="hull" type="box" size="0.1 0.1 0.1" density="0"/>
      <geom name="shell" class="paint" type="box" size="0.12 0.12 0.12" density="0"/>
    </body>
    <body name="drum" pos="1 0 0.2">
      <freejoint/>
      <geom name="core" type="cylinder" size="0.1 0.1"/>
      <geom name="lid" class="paint" type="cylinder" size="0.11 0.02" pos="0 0 0.1"/>
    </body>
  </worldbody>
</mujoco>
"""


class _Root:
    """The two calls `compile_physics` makes of an mjcf.RootElement."""

    def __init__(self, xml: str) -> None:
        self.xml = xml

    def to_xml_string(self) -> str:
        return self.xml

    def get_assets(self) -> dict[str, bytes]:
        return {}


def _names(model: mujoco.MjModel) -> set[str]:
    return {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in range(model.ngeom)}


def test_draw_only_geoms_are_found_through_their_class():
    assert draw_only_geoms(SMALL, {}) == {"shell", "lid"}


def test_without_geoms_takes_out_only_the_named_ones():
    model = mujoco.MjModel.from_xml_string(without_geoms(SMALL, {"shell"}))
    assert _names(model) == {"floor", "hull", "core", "lid"}


def test_a_draw_only_geom_that_gives_its_body_mass_stays():
    # the drum has no inertial: its lid adds mass (default density), so it stays; the box's shell goes
    physics = compile_physics(_Root(SMALL), visuals=False)
    full = mujoco.MjModel.from_xml_string(SMALL)
    assert _names(physics.model.ptr) == {"floor", "hull", "core", "lid"}
    assert differences(full, physics.model.ptr) == []
    assert np.array_equal(physics.model.body_mass, full.body_mass)


def test_a_model_that_names_a_draw_only_geom_is_compiled_whole():
    sensor = '<sensor><framepos objtype="geom" objname="shell"/></sensor>'
    named = SMALL.replace("</worldbody>", "</worldbody>" + sensor)
    assert compile_physics(_Root(named), visuals=False).model.ngeom == 5


def test_the_same_steps_bit_for_bit():
    physics = compile_physics(_Root(SMALL), visuals=False)
    full = mujoco.MjModel.from_xml_string(SMALL)
    data = mujoco.MjData(full)
    mujoco.mj_step(full, data, 300)
    physics.step(300)
    assert np.array_equal(physics.data.qpos, data.qpos) and np.array_equal(physics.data.qvel, data.qvel)


@pytest.mark.parametrize("objects", [{"victim_light": 2, "hazard_light": 2},
                                     {"victim_heavy": 2, "hazard_heavy": 2}])
def test_the_scene_loses_its_paint_and_keeps_its_constants(objects):
    scene = build_scene(objects)
    full = scene.physics()
    physics = compile_physics(scene.mjcf_model, visuals=False)
    assert physics.model.ngeom < full.model.ngeom
    assert differences(full.model.ptr, physics.model.ptr) == []
    model = physics.model.ptr
    kinds = full.model.geom_contype, full.model.geom_conaffinity
    colliding = {mujoco.mj_id2name(full.model.ptr, mujoco.mjtObj.mjOBJ_GEOM, g)
                 for g in range(full.model.ngeom) if kinds[0][g] or kinds[1][g]}
    assert _names(model) >= colliding
    # the robots' tyres and shells go; what is left that only draws gives a body its mass
    for g in range(model.ngeom):
        if model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0:
            assert "hazard_heavy" in mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g)
