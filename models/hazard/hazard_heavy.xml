<!-- A large chemical drum (r 0.25 m, 0.50 m tall), 9.0 kg in all: too heavy for one robot (see README.md).
     Frame: origin on the floor below the drum's axis; x = the handle axis (handle_0 at +x, handle_1 at
     -x); z up along the drum's axis. -->
<mujoco model="hazard_heavy">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="hazard_heavy">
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
    <material name="drum" rgba="0.7 0.08 0.08 1"/>
    <material name="band" rgba="0.95 0.82 0.05 1"/>
    <material name="grip" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <worldbody>
    <body name="hazard_heavy" childclass="hazard_heavy">
      <freejoint name="root"/>
      <!-- The drum's wall and lid (1.275 kg) and its liquid contents (7.5 kg, filling the bottom
           0.38 m): the centre of mass lies at the handles' height (0.20 m), so the load hangs from the
           handle axis and does not roll the drum about the bars in the grippers. -->
      <geom name="drum" class="collision" type="cylinder" size="0.25 0.25"
            pos="0 0 0.25" mass="1.275"/>
      <geom name="contents" type="cylinder" size="0.24 0.19" pos="0 0 0.19" mass="7.5"
            contype="0" conaffinity="0" group="3"/>
      <geom class="visual" type="cylinder" size="0.25 0.25" pos="0 0 0.25" material="drum"/>
      <geom class="visual" type="cylinder" size="0.253 0.025" pos="0 0 0.4" material="band"/>
      <geom class="visual" type="cylinder" size="0.253 0.025" pos="0 0 0.15" material="band"/>
      <!-- Handles: bars along x sticking 0.15 m out of the drum wall, centre 0.20 m high. -->
      <geom name="handle_0" class="handle" fromto="0.24 0 0.20 0.39 0 0.20" mass="0.1125"/>
      <geom name="handle_1" class="handle" fromto="-0.24 0 0.20 -0.39 0 0.20" mass="0.1125"/>
      <geom class="visual" type="capsule" size="0.015" fromto="0.24 0 0.20 0.39 0 0.20" material="grip"/>
      <geom class="visual" type="capsule" size="0.015" fromto="-0.24 0 0.20 -0.39 0 0.20" material="grip"/>
      <site name="handle_0" class="handle_site" pos="0.33 0 0.20"/>
      <site name="handle_1" class="handle_site" pos="-0.33 0 0.20" quat="0 0 0 1"/>
    </body>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0"/>
  </keyframe>
</mujoco>
