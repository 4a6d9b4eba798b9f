<!-- An adult-sized casualty on a stretcher, 9.0 kg in all: too heavy for one robot (see README.md).
     Frame: origin on the floor below the centre of the footprint; x = the stretcher's long axis,
     which is also the handle axis (handle_0 at +x, handle_1 at -x); z up. -->
<mujoco model="victim_heavy">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="victim_heavy">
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
    <material name="canvas" rgba="0.25 0.45 0.22 1"/>
    <material name="pole" rgba="0.75 0.75 0.78 1"/>
    <material name="suit" rgba="0.92 0.92 0.88 1"/>
    <material name="skin" rgba="0.85 0.64 0.5 1"/>
    <material name="grip" rgba="0.95 0.8 0.1 1"/>
  </asset>

  <worldbody>
    <body name="victim_heavy" childclass="victim_heavy">
      <freejoint name="root"/>
      <!-- Stretcher: bed 1.40 x 0.50 m, top 0.22 m above the floor (2.09 kg), four solid legs (0.92 kg
           each). The heavy legs below and the light foam mannequin above put the centre of mass
           0.19 m above the floor, 1 cm below the handle axis: held by both handles the victim hangs from
           the bars instead of rolling about them (with the centre of mass 5 cm above the axis, a bump
           rolled it out of the grips). -->
      <geom name="bed" class="collision" type="box" size="0.70 0.25 0.02" pos="0 0 0.20" mass="2.0935"/>
      <geom class="visual" type="box" size="0.70 0.25 0.02" pos="0 0 0.20" material="canvas"/>
      <geom class="collision" type="box" size="0.02 0.02 0.09" pos="0.62 0.21 0.09" mass="0.9204"/>
      <geom class="collision" type="box" size="0.02 0.02 0.09" pos="0.62 -0.21 0.09" mass="0.9204"/>
      <geom class="collision" type="box" size="0.02 0.02 0.09" pos="-0.62 0.21 0.09" mass="0.9204"/>
      <geom class="collision" type="box" size="0.02 0.02 0.09" pos="-0.62 -0.21 0.09" mass="0.9204"/>
      <geom class="visual" type="box" size="0.02 0.02 0.09" pos="0.62 0.21 0.09" material="pole"/>
      <geom class="visual" type="box" size="0.02 0.02 0.09" pos="0.62 -0.21 0.09" material="pole"/>
      <geom class="visual" type="box" size="0.02 0.02 0.09" pos="-0.62 0.21 0.09" material="pole"/>
      <geom class="visual" type="box" size="0.02 0.02 0.09" pos="-0.62 -0.21 0.09" material="pole"/>
      <!-- Handles: bars along x sticking 0.15 m out of each end of the bed, centre 0.20 m high. -->
      <geom name="handle_0" class="handle" fromto="0.69 0 0.20 0.84 0 0.20" mass="0.1125"/>
      <geom name="handle_1" class="handle" fromto="-0.69 0 0.20 -0.84 0 0.20" mass="0.1125"/>
      <geom class="visual" type="capsule" size="0.015" fromto="0.69 0 0.20 0.84 0 0.20" material="grip"/>
      <geom class="visual" type="capsule" size="0.015" fromto="-0.69 0 0.20 -0.84 0 0.20" material="grip"/>
      <site name="handle_0" class="handle_site" pos="0.78 0 0.20"/>
      <site name="handle_1" class="handle_site" pos="-0.78 0 0.20" quat="0 0 0 1"/>
      <!-- Mannequin, 1.3 m long, lying on its back with the head toward +x: 3.0 kg. -->
      <geom name="torso" class="collision" type="capsule" size="0.11" fromto="0.05 0 0.33 0.33 0 0.33" mass="1.3636"/>
      <geom class="visual" type="capsule" size="0.11" fromto="0.05 0 0.33 0.33 0 0.33" material="suit"/>
      <geom name="head" class="collision" type="sphere" size="0.09" pos="0.54 0 0.31" mass="0.3409"/>
      <geom class="visual" type="sphere" size="0.09" pos="0.54 0 0.31" material="skin"/>
      <geom class="collision" type="capsule" size="0.06" fromto="-0.60 0.07 0.28 -0.02 0.07 0.28" mass="0.4772"/>
      <geom class="collision" type="capsule" size="0.06" fromto="-0.60 -0.07 0.28 -0.02 -0.07 0.28" mass="0.4772"/>
      <geom class="visual" type="capsule" size="0.06" fromto="-0.60 0.07 0.28 -0.02 0.07 0.28" material="suit"/>
      <geom class="visual" type="capsule" size="0.06" fromto="-0.60 -0.07 0.28 -0.02 -0.07 0.28" material="suit"/>
      <geom class="collision" type="capsule" size="0.04" fromto="-0.05 0.17 0.27 0.36 0.17 0.27" mass="0.1705"/>
      <geom class="collision" type="capsule" size="0.04" fromto="-0.05 -0.17 0.27 0.36 -0.17 0.27" mass="0.1705"/>
      <geom class="visual" type="capsule" size="0.04" fromto="-0.05 0.17 0.27 0.36 0.17 0.27" material="skin"/>
      <geom class="visual" type="capsule" size="0.04" fromto="-0.05 -0.17 0.27 0.36 -0.17 0.27" material="skin"/>
    </body>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0"/>
  </keyframe>
</mujoco>
