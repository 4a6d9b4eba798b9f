<!-- A child-sized casualty on a rescue board, 1.0 kg in all: one robot lifts it (see README.md).
     Frame: origin on the floor below the centre of the footprint; x = the handle axis (handle_0 at +x,
     handle_1 at -x, on the board's long sides); the board's long axis is y; z up. -->
<mujoco model="victim_light">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="victim_light">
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
    <material name="board" rgba="0.95 0.45 0.1 1"/>
    <material name="pole" rgba="0.75 0.75 0.78 1"/>
    <material name="suit" rgba="0.92 0.92 0.88 1"/>
    <material name="skin" rgba="0.85 0.64 0.5 1"/>
    <material name="grip" rgba="0.95 0.8 0.1 1"/>
  </asset>

  <worldbody>
    <body name="victim_light" childclass="victim_light">
      <freejoint name="root"/>
      <!-- Rescue board: 0.34 x 0.74 m, top 0.22 m above the floor, four legs. -->
      <geom name="board" class="collision" type="box" size="0.17 0.37 0.02" pos="0 0 0.20" mass="0.19996"/>
      <geom class="visual" type="box" size="0.17 0.37 0.02" pos="0 0 0.20" material="board"/>
      <geom class="collision" type="box" size="0.015 0.015 0.09" pos="0.14 0.33 0.09" mass="0.02667"/>
      <geom class="collision" type="box" size="0.015 0.015 0.09" pos="0.14 -0.33 0.09" mass="0.02667"/>
      <geom class="collision" type="box" size="0.015 0.015 0.09" pos="-0.14 0.33 0.09" mass="0.02667"/>
      <geom class="collision" type="box" size="0.015 0.015 0.09" pos="-0.14 -0.33 0.09" mass="0.02667"/>
      <geom class="visual" type="box" size="0.015 0.015 0.09" pos="0.14 0.33 0.09" material="pole"/>
      <geom class="visual" type="box" size="0.015 0.015 0.09" pos="0.14 -0.33 0.09" material="pole"/>
      <geom class="visual" type="box" size="0.015 0.015 0.09" pos="-0.14 0.33 0.09" material="pole"/>
      <geom class="visual" type="box" size="0.015 0.015 0.09" pos="-0.14 -0.33 0.09" material="pole"/>
      <!-- Handles: bars along x sticking 0.15 m out of the long sides, centre 0.20 m high. -->
      <geom name="handle_0" class="handle" fromto="0.16 0 0.20 0.31 0 0.20" mass="0.03333"/>
      <geom name="handle_1" class="handle" fromto="-0.16 0 0.20 -0.31 0 0.20" mass="0.03333"/>
      <geom class="visual" type="capsule" size="0.015" fromto="0.16 0 0.20 0.31 0 0.20" material="grip"/>
      <geom class="visual" type="capsule" size="0.015" fromto="-0.16 0 0.20 -0.31 0 0.20" material="grip"/>
      <site name="handle_0" class="handle_site" pos="0.25 0 0.20"/>
      <site name="handle_1" class="handle_site" pos="-0.25 0 0.20" quat="0 0 0 1"/>
      <!-- Mannequin, 0.7 m long, lying on its back with the head toward +y: 0.63 kg. -->
      <geom name="torso" class="collision" type="capsule" size="0.065" fromto="0 0.0 0.285 0 0.16 0.285" mass="0.2667"/>
      <geom class="visual" type="capsule" size="0.065" fromto="0 0.0 0.285 0 0.16 0.285" material="suit"/>
      <geom name="head" class="collision" type="sphere" size="0.055" pos="0 0.29 0.275" mass="0.08"/>
      <geom class="visual" type="sphere" size="0.055" pos="0 0.29 0.275" material="skin"/>
      <geom class="collision" type="capsule" size="0.035" fromto="0.04 -0.33 0.255 0.04 -0.02 0.255" mass="0.1"/>
      <geom class="collision" type="capsule" size="0.035" fromto="-0.04 -0.33 0.255 -0.04 -0.02 0.255" mass="0.1"/>
      <geom class="visual" type="capsule" size="0.035" fromto="0.04 -0.33 0.255 0.04 -0.02 0.255" material="suit"/>
      <geom class="visual" type="capsule" size="0.035" fromto="-0.04 -0.33 0.255 -0.04 -0.02 0.255" material="suit"/>
      <geom class="collision" type="capsule" size="0.025" fromto="0.1 -0.04 0.245 0.1 0.2 0.245" mass="0.04"/>
      <geom class="collision" type="capsule" size="0.025" fromto="-0.1 -0.04 0.245 -0.1 0.2 0.245" mass="0.04"/>
      <geom class="visual" type="capsule" size="0.025" fromto="0.1 -0.04 0.245 0.1 0.2 0.245" material="skin"/>
      <geom class="visual" type="capsule" size="0.025" fromto="-0.1 -0.04 0.245 -0.1 0.2 0.245" material="skin"/>
    </body>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0"/>
  </keyframe>
</mujoco>
