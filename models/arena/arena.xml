<!-- The cleanup-and-rescue arena of the paper's Figure 6: a 12 m x 10 m walled floor with four zones
     drawn on it. World frame: x to the right and y up in the overhead camera's image, z up; origin at
     the floor's centre. The zones' rectangles are also data in sitrobot/sim/arena.py (ZONES): keep the
     two in step (a test checks it). -->
<mujoco model="arena">
  <compiler angle="radian" autolimits="true"/>

  <!-- An elliptic friction cone with impratio 10 is what holds friction grasps: under the default
       pyramidal cone (impratio 1) a parallel-jaw gripper dropped a 1 kg box during a 0.5 m/s carry. -->
  <!-- Dense constraint Jacobians: with 102 dofs MuJoCo's "auto" picks sparse ones, but with a median of
       8 contacts (21 rows) and most trees asleep the sparse bookkeeping costs more than it saves: dense
       steps a Figure 8 trial ~11 % faster, on the same model (docs/benchmarks.md, issue 28). -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10" jacobian="dense"/>

  <visual>
    <!-- Rendering quality lives here and on the lights (castshadow): shadows and multisampling are
         what make software rendering slow (with MuJoCo's defaults a small two-robot scene renders at
         ~6 fps at 640x480 through Mesa's llvmpipe, at ~50 fps without shadows and multisampling). -->
    <quality shadowsize="2048" offsamples="4"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
    <map znear="0.01" zfar="60"/>
    <global offwidth="1280" offheight="960" azimuth="90" elevation="-50"/>
  </visual>

  <default>
    <!-- As in MuJoCo Menagerie: visual geoms (group 2) never collide; collision geoms (group 3, hidden
         in renders) carry the contacts. The floor is both, like a Menagerie scene's floor. -->
    <default class="arena">
      <default class="visual">
        <geom type="box" contype="0" conaffinity="0" group="2"/>
        <default class="zone">
          <!-- Zones are paint on the floor, a hair above it. -->
        </default>
        <default class="wall_visual">
          <geom rgba="0.55 0.55 0.58 1"/>
        </default>
      </default>
      <default class="collision">
        <geom type="box" group="3"/>
        <default class="wall">
          <geom friction="0.5 0.005 0.0001" rgba="0.55 0.55 0.58 1"/>
        </default>
      </default>
    </default>
  </default>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.4 0.55 0.7" rgb2="0.05 0.05 0.1" width="256" height="1536"/>
    <texture type="2d" name="floor" builtin="checker" mark="edge" rgb1="0.42 0.42 0.42"
             rgb2="0.38 0.38 0.38" markrgb="0.5 0.5 0.5" width="200" height="200"/>
    <material name="floor" texture="floor" texuniform="true" texrepeat="2 2"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 -2 9" dir="0 0.2 -1" directional="true" castshadow="true"
           diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
    <light name="fill" pos="0 0 6" dir="0 0 -1" directional="true" castshadow="false" diffuse="0.25 0.25 0.25"/>
    <geom name="floor" type="plane" size="6 5 0.05" material="floor" friction="1.0 0.005 0.0001"/>

    <!-- Zones (x_min..x_max, y_min..y_max in m). -->
    <geom name="zone_disaster" class="zone" pos="-0.25 1.3 0.0005" size="2.75 2.5 0.0005" rgba="0.85 0.55 0.2 0.35"/>
    <geom name="zone_disposal" class="zone" pos="-0.25 -3.85 0.0005" size="2.25 0.85 0.0005" rgba="0.12 0.12 0.12 0.75"/>
    <geom name="zone_triage" class="zone" pos="4.6 1.3 0.0005" size="1.1 2.5 0.0005" rgba="0.9 0.2 0.2 0.35"/>
    <geom name="zone_staging" class="zone" pos="-4.85 -3.45 0.0005" size="0.85 1.25 0.0005" rgba="0.2 0.5 0.9 0.35"/>

    <!-- Walls: 0.3 m high, 0.1 m thick, around the 12 m x 10 m floor; each a collision box and its
         visual twin. -->
    <geom name="wall_north" class="wall" pos="0 5.05 0.15" size="6.1 0.05 0.15"/>
    <geom name="wall_south" class="wall" pos="0 -5.05 0.15" size="6.1 0.05 0.15"/>
    <geom name="wall_east" class="wall" pos="6.05 0 0.15" size="0.05 5.0 0.15"/>
    <geom name="wall_west" class="wall" pos="-6.05 0 0.15" size="0.05 5.0 0.15"/>
    <geom class="wall_visual" pos="0 5.05 0.15" size="6.1 0.05 0.15"/>
    <geom class="wall_visual" pos="0 -5.05 0.15" size="6.1 0.05 0.15"/>
    <geom class="wall_visual" pos="6.05 0 0.15" size="0.05 5.0 0.15"/>
    <geom class="wall_visual" pos="-6.05 0 0.15" size="0.05 5.0 0.15"/>

    <!-- Overhead camera: straight down, image x = world x, image up = world y; fovy 45 frames the whole
         12 m x 10 m arena at 4:3. The angled camera looks from the south-west corner. -->
    <camera name="overhead" pos="0 0 12.6" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="angled" pos="-3.5 -10 8" xyaxes="0.951 -0.31 0 0.19 0.583 0.79" fovy="50"/>
  </worldbody>
</mujoco>
