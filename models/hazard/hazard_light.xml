<!-- A small chemical drum (r 0.14 m, 0.34 m tall), 1.0 kg in all: one robot lifts it (see README.md).
     Frame: origin on the floor below the drum's axis; x = the handle axis (handle_0 at +x, handle_1 at
     -x); z up along the drum's axis. -->
<mujoco model="hazard_light">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="hazard_light">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom group="3" density="0" friction="1.0 0.005 0.0001" solref="0.004 1"/>
        <default class="handle">
          <geom type="capsule" size="0.015"/>
        </default>
      </default>
      <default class="handle_site">
        <site type="box" size="0.06 0.015 0.015" rgba="1 0.9 0 0.6" group="4"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="drum" rgba="0.95 0.82 0.05 1"/>
    <material name="band" rgba="0.1 0.1 0.1 1"/>
    <material name="grip" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <worldbody>
    <body name="hazard_light" childclass="hazard_light">
      <freejoint name="root"/>
      <geom name="drum" class="collision" type="cylinder" size="0.14 0.17"
            pos="0 0 0.17" mass="0.93334"/>
      <geom class="visual" type="cylinder" size="0.14 0.17" pos="0 0 0.17" material="drum"/>
      <geom class="visual" type="cylinder" size="0.14300000000000002 0.025" pos="0 0 0.272" material="band"/>
      <geom class="visual" type="cylinder" size="0.14300000000000002 0.025" pos="0 0 0.102" material="band"/>
      <!-- Handles: bars along x sticking 0.15 m out of the drum wall, centre 0.20 m high. -->
      <geom name="handle_0" class="handle" fromto="0.13 0 0.20 0.28 0 0.20" mass="0.03333"/>
      <geom name="handle_1" class="handle" fromto="-0.13 0 0.20 -0.28 0 0.20" mass="0.03333"/>
      <geom class="visual" type="capsule" size="0.015" fromto="0.13 0 0.20 0.28 0 0.20" material="grip"/>
      <geom class="visual" type="capsule" size="0.015" fromto="-0.13 0 0.20 -0.28 0 0.20" material="grip"/>
      <site name="handle_0" class="handle_site" pos="0.22 0 0.20"/>
      <site name="handle_1" class="handle_site" pos="-0.22 0 0.20" quat="0 0 0 1"/>
    </body>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0"/>
  </keyframe>
</mujoco>
