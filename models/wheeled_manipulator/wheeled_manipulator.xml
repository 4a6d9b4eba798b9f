<!-- A small differential-drive mobile manipulator, written for sitrobot (see README.md).
     Frame of the base body "base": x forward, y left, z up; origin on the floor midway between the
     wheel contact points, so the free joint's position is the robot's ground position. -->
<mujoco model="wheeled_manipulator">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="wheeled_manipulator">
      <joint damping="0.05" armature="0.005"/>
      <default class="visual">
        <geom type="box" contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom group="3" density="0" friction="1.0 0.005 0.0001" solref="0.004 1"/>
        <default class="caster">
          <!-- A sprung ball caster: a passive, frictionless support (condim 1: normal force only). Its
               contact (priority 1: its own solref) is 0.010 s, ~6x softer than a wheel's 0.004 s: a
               light suspension, so the wheels carry the weight (rest: wheels 75 N each, casters 13 +
               32 N of 196 N; the arm is gravity-compensated) and both casters stay loaded (>= 3 N)
               through the behaviours' 1 m/s^2 drive ramps (0.012 s lets the front one lift off). -->
          <geom type="sphere" size="0.03" condim="1" priority="1" solref="0.010 1"/>
        </default>
        <default class="wheel">
          <!-- A sphere touches the floor at one point straight below the axle, so the wheel rolls
               without the edge chatter of a cylinder on a plane. priority 1: the tyre's contact uses
               its own stiff solref (0.004 s, from `collision`); at equal priority it was mixed with the
               floor's default 0.02 s into a ~9x softer contact and the stiff casters took the weight
               (wheels 5.5 N each: ~5 N of traction). -->
          <geom type="sphere" size="0.08" condim="3" friction="1.0 0.005 0.0001" priority="1"/>
        </default>
        <default class="finger_pad">
          <!-- Friction 1.5 with an elliptic cone and impratio 10 (the arena's options) holds friction grasps.
               solimp near 1 makes the pad contacts hard: with the default 0.9/0.95 a held 1.5 kg prop
               crept round the bar at ~1 deg/s (tilting 30-50 deg over a carry); with 0.99/0.999, < 5 deg. -->
          <geom type="box" condim="4" friction="1.5 0.02 0.001" solref="0.004 1" solimp="0.99 0.999 0.001"
                priority="1"/>
        </default>
      </default>
      <default class="self_contact">
        <pair margin="0.01" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.004 1"/>
      </default>
      <default class="wheel_joint">
        <joint type="hinge" axis="0 1 0" damping="0.01" armature="0.002"/>
      </default>
      <default class="arm_joint">
        <joint type="hinge" damping="1.0" armature="0.05"/>
      </default>
      <default class="finger_joint">
        <joint type="slide" axis="0 1 0" range="0 0.045" damping="2" armature="0.01"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="paint" rgba="0.15 0.35 0.8 1"/>
    <material name="dark" rgba="0.12 0.12 0.14 1"/>
    <material name="metal" rgba="0.6 0.62 0.65 1"/>
    <material name="rubber" rgba="0.05 0.05 0.05 1"/>
  </asset>

  <worldbody>
    <body name="base" childclass="wheeled_manipulator">
      <freejoint name="root"/>
      <!-- Chassis: 0.50 x 0.38 x 0.14 m, 18 kg (battery low in the chassis). -->
      <inertial pos="-0.02 0 0.11" mass="18" diaginertia="0.33 0.45 0.66"/>
      <geom name="chassis" class="collision" type="box" size="0.25 0.19 0.07" pos="0 0 0.13"/>
      <geom class="visual" size="0.25 0.19 0.07" pos="0 0 0.13" material="paint"/>
      <geom class="visual" size="0.252 0.192 0.01" pos="0 0 0.075" material="dark"/>
      <geom class="visual" type="cylinder" size="0.04 0.005" pos="-0.15 0 0.205" material="dark"/>
      <geom name="caster_front" class="caster" pos="0.19 0 0.03"/>
      <geom name="caster_rear" class="caster" pos="-0.19 0 0.03"/>
      <geom class="visual" type="sphere" size="0.03" pos="0.19 0 0.03" material="metal"/>
      <geom class="visual" type="sphere" size="0.03" pos="-0.19 0 0.03" material="metal"/>
      <site name="base_site" pos="0 0 0" size="0.01" group="4"/>
      <camera name="robot_camera" pos="0.25 0 0.24" xyaxes="0 -1 0 0.34 0 0.94" fovy="70"/>
      <geom class="visual" size="0.015 0.04 0.02" pos="0.245 0 0.23" material="dark"/>

      <body name="left_wheel" pos="0 0.23 0.08">
        <inertial pos="0 0 0" mass="1.0" diaginertia="0.0017 0.0032 0.0017"/>
        <joint name="left_wheel" class="wheel_joint"/>
        <geom name="left_wheel" class="wheel"/>
        <geom class="visual" type="cylinder" size="0.08 0.02" zaxis="0 1 0" material="rubber"/>
        <geom class="visual" type="cylinder" size="0.04 0.021" zaxis="0 1 0" material="metal"/>
      </body>
      <body name="right_wheel" pos="0 -0.23 0.08">
        <inertial pos="0 0 0" mass="1.0" diaginertia="0.0017 0.0032 0.0017"/>
        <joint name="right_wheel" class="wheel_joint"/>
        <geom name="right_wheel" class="wheel"/>
        <geom class="visual" type="cylinder" size="0.08 0.02" zaxis="0 1 0" material="rubber"/>
        <geom class="visual" type="cylinder" size="0.04 0.021" zaxis="0 1 0" material="metal"/>
      </body>

      <!-- Arm: yaw, shoulder pitch, elbow pitch, wrist pitch, wrist roll. At zero it points straight up.
           Link lengths: shoulder->elbow 0.30, elbow->wrist 0.26, wrist->grasp_site 0.12 m. -->
      <body name="arm_base" pos="0.12 0 0.20" gravcomp="1">
        <inertial pos="0 0 0.05" mass="1.2" diaginertia="0.003 0.003 0.002"/>
        <joint name="arm_yaw" class="arm_joint" axis="0 0 1" range="-2.6 2.6"/>
        <geom name="arm_column" class="collision" type="cylinder" size="0.05 0.05" pos="0 0 0.05"/>
        <geom class="visual" type="cylinder" size="0.05 0.05" pos="0 0 0.05" material="dark"/>
        <body name="upper_arm" pos="0 0 0.10" gravcomp="1">
          <inertial pos="0 0 0.15" mass="1.0" diaginertia="0.008 0.008 0.0006"/>
          <joint name="shoulder" class="arm_joint" axis="0 1 0" range="-1.2 2.3"/>
          <geom name="upper_arm" class="collision" type="capsule" size="0.035" fromto="0 0 0.02 0 0 0.28"/>
          <geom class="visual" type="capsule" size="0.035" fromto="0 0 0.02 0 0 0.28" material="paint"/>
          <geom class="visual" type="cylinder" size="0.042 0.04" zaxis="0 1 0" material="dark"/>
          <body name="forearm" pos="0 0 0.30" gravcomp="1">
            <inertial pos="0 0 0.12" mass="0.7" diaginertia="0.004 0.004 0.0003"/>
            <joint name="elbow" class="arm_joint" axis="0 1 0" range="-0.3 2.6"/>
            <geom name="forearm" class="collision" type="capsule" size="0.03" fromto="0 0 0.02 0 0 0.24"/>
            <geom class="visual" type="capsule" size="0.03" fromto="0 0 0.02 0 0 0.24" material="paint"/>
            <geom class="visual" type="cylinder" size="0.036 0.035" zaxis="0 1 0" material="dark"/>
            <body name="wrist" pos="0 0 0.26" gravcomp="1">
              <inertial pos="0 0 0.02" mass="0.3" diaginertia="0.0004 0.0004 0.0002"/>
              <joint name="wrist_pitch" class="arm_joint" axis="0 1 0" range="-2.0 2.0"/>
              <geom class="visual" type="cylinder" size="0.03 0.03" zaxis="0 1 0" material="dark"/>
              <body name="gripper" pos="0 0 0.02" gravcomp="1">
                <!-- Gripper frame: z = approach direction (out of the palm), y = finger closing axis. -->
                <inertial pos="0 0 0.02" mass="0.35" diaginertia="0.0005 0.0004 0.0003"/>
                <joint name="wrist_roll" class="arm_joint" axis="0 0 1" range="-2.9 2.9"/>
                <geom name="palm" class="collision" size="0.025 0.06 0.015" pos="0 0 0.025"/>
                <geom class="visual" size="0.025 0.06 0.015" pos="0 0 0.025" material="metal"/>
                <site name="grasp_site" pos="0 0 0.09" size="0.008" rgba="1 0.2 0.2 1" group="4"/>
                <body name="left_finger" pos="0 0 0.04" gravcomp="1">
                  <inertial pos="0 0.006 0.04" mass="0.05" diaginertia="2e-5 2e-5 5e-6"/>
                  <joint name="left_finger" class="finger_joint"/>
                  <geom name="left_pad" class="finger_pad" size="0.05 0.006 0.04" pos="0 0.006 0.04"/>
                  <geom class="visual" size="0.05 0.006 0.04" pos="0 0.006 0.04" material="dark"/>
                  <site name="left_pad" type="box" size="0.051 0.007 0.041" pos="0 0.006 0.04" group="4"/>
                </body>
                <body name="right_finger" pos="0 0 0.04" gravcomp="1">
                  <inertial pos="0 -0.006 0.04" mass="0.05" diaginertia="2e-5 2e-5 5e-6"/>
                  <joint name="right_finger" class="finger_joint" axis="0 -1 0"/>
                  <geom name="right_pad" class="finger_pad" size="0.05 0.006 0.04" pos="0 -0.006 0.04"/>
                  <geom class="visual" size="0.05 0.006 0.04" pos="0 -0.006 0.04" material="dark"/>
                  <site name="right_pad" type="box" size="0.051 0.007 0.041" pos="0 -0.006 0.04" group="4"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="base" body2="arm_base"/>
    <!-- the palm touched the forearm's capsule end at wrist pitch ~1 rad (a ~900 N internal contact) -->
    <exclude body1="forearm" body2="gripper"/>
    <exclude body1="left_finger" body2="right_finger"/>
    <exclude body1="gripper" body2="left_finger"/>
    <exclude body1="gripper" body2="right_finger"/>
    <!-- The arm against the base: explicit pairs (they replace the dynamic ones) with a 10 mm margin, so
         the contact pushes back from 10 mm out and a link driven at the base by the arm's servos stops
         at the surface instead of sinking into it (without: 11-15 mm of pad in the chassis under random
         controls; tests/world/test_models.py). Stiff like the collision class's contacts. -->
    <pair class="self_contact" geom1="chassis" geom2="upper_arm"/>
    <pair class="self_contact" geom1="chassis" geom2="forearm"/>
    <pair class="self_contact" geom1="chassis" geom2="palm"/>
    <pair class="self_contact" geom1="chassis" geom2="left_pad"/>
    <pair class="self_contact" geom1="chassis" geom2="right_pad"/>
    <pair class="self_contact" geom1="left_wheel" geom2="upper_arm"/>
    <pair class="self_contact" geom1="left_wheel" geom2="forearm"/>
    <pair class="self_contact" geom1="left_wheel" geom2="palm"/>
    <pair class="self_contact" geom1="left_wheel" geom2="left_pad"/>
    <pair class="self_contact" geom1="left_wheel" geom2="right_pad"/>
    <pair class="self_contact" geom1="right_wheel" geom2="upper_arm"/>
    <pair class="self_contact" geom1="right_wheel" geom2="forearm"/>
    <pair class="self_contact" geom1="right_wheel" geom2="palm"/>
    <pair class="self_contact" geom1="right_wheel" geom2="left_pad"/>
    <pair class="self_contact" geom1="right_wheel" geom2="right_pad"/>
    <pair class="self_contact" geom1="caster_front" geom2="upper_arm"/>
    <pair class="self_contact" geom1="caster_front" geom2="forearm"/>
    <pair class="self_contact" geom1="caster_front" geom2="palm"/>
    <pair class="self_contact" geom1="caster_front" geom2="left_pad"/>
    <pair class="self_contact" geom1="caster_front" geom2="right_pad"/>
    <pair class="self_contact" geom1="caster_rear" geom2="upper_arm"/>
    <pair class="self_contact" geom1="caster_rear" geom2="forearm"/>
    <pair class="self_contact" geom1="caster_rear" geom2="palm"/>
    <pair class="self_contact" geom1="caster_rear" geom2="left_pad"/>
    <pair class="self_contact" geom1="caster_rear" geom2="right_pad"/>
    <pair class="self_contact" geom1="arm_column" geom2="forearm"/>
    <pair class="self_contact" geom1="arm_column" geom2="palm"/>
    <pair class="self_contact" geom1="arm_column" geom2="left_pad"/>
    <pair class="self_contact" geom1="arm_column" geom2="right_pad"/>
  </contact>

  <tendon>
    <!-- Mean finger opening [m]: one actuator drives both fingers; the equality keeps them symmetric. -->
    <fixed name="gripper">
      <joint joint="left_finger" coef="0.5"/>
      <joint joint="right_finger" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="left_finger" joint2="right_finger" solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- Wheels: velocity servo [rad/s], torque limit 8 N m (about 100 N of traction at r = 0.08 m). -->
    <velocity name="left_wheel" joint="left_wheel" kv="8" ctrlrange="-10 10" forcerange="-8 8"/>
    <velocity name="right_wheel" joint="right_wheel" kv="8" ctrlrange="-10 10" forcerange="-8 8"/>
    <!-- Arm: position servos [rad] with torque limits [N m]. -->
    <position name="arm_yaw" joint="arm_yaw" kp="300" dampratio="1" ctrlrange="-2.6 2.6" forcerange="-20 20"/>
    <position name="shoulder" joint="shoulder" kp="800" dampratio="1" ctrlrange="-1.2 2.3" forcerange="-45 45"/>
    <position name="elbow" joint="elbow" kp="600" dampratio="1" ctrlrange="-0.3 2.6" forcerange="-30 30"/>
    <position name="wrist_pitch" joint="wrist_pitch" kp="200" dampratio="1" ctrlrange="-2.0 2.0" forcerange="-15 15"/>
    <position name="wrist_roll" joint="wrist_roll" kp="50" dampratio="1" ctrlrange="-2.9 2.9" forcerange="-5 5"/>
    <!-- Gripper: commanded mean finger opening [m] (0 closed, 0.045 open: a 9 cm gap). Closed on a 3 cm
         handle the tendon force is min(kp x 0.015, 52) = 52 N: a 26 N squeeze per pad. That squeeze sets
         the robot's lift capacity C: friction carries at most 2 x 1.5 x 26 N = 78 N (8 kg) on a handle in
         theory, C = 5.8 kg measured (models/victim/README.md): between M/2 and M for the 9 kg heavy
         props. A one-handle lift of a light prop (1.0 kg) must also hold its weight moment about the
         closing axis (m g d = 2.2-2.5 N m) by the pads' friction couple (~2 x 1.5 x 26 N x 0.045 m =
         3.5 N m with 10 cm pads). -->
    <position name="gripper" tendon="gripper" kp="6000" dampratio="1" ctrlrange="0 0.045" forcerange="-52 52"/>
  </actuator>

  <sensor>
    <framepos name="base_pos" objtype="site" objname="base_site"/>
    <framequat name="base_quat" objtype="site" objname="base_site"/>
    <framelinvel name="base_linvel" objtype="site" objname="base_site"/>
    <frameangvel name="base_angvel" objtype="site" objname="base_site"/>
    <touch name="left_touch" site="left_pad"/>
    <touch name="right_touch" site="right_pad"/>
  </sensor>

  <keyframe>
    <!-- Arm folded over the base, gripper open. qpos: free joint (7), wheels (2), arm (5), fingers (2). -->
    <key name="home" qpos="0 0 0 1 0 0 0  0 0  0 -0.6 2.4 1.2 0  0.045 0.045"
         ctrl="0 0  0 -0.6 2.4 1.2 0  0.045"/>
  </keyframe>
</mujoco>
