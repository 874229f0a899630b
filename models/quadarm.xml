<!--
  quadarm: a 24-DoF arm-mounted quadruped (Aliengo-class legs and trunk + Kinova Jaco 2 j2n6s300 arm).
  Numbers from shared/ROBOT.md; every number ROBOT.md does not give is chosen here and commented.
  MuJoCo 2.2.2. Units SI, angles radians. nq = 25, nv = 24, nu = 18.

  qpos layout: [0:3] base position, [3:7] base quaternion (w x y z) (free joint "root"),
               [7:19] legs FL, FR, HL, HR x (hip, thigh, calf), [19:25] arm_j1..arm_j6.
  Leg sign convention (Unitree/Aliengo): hip about +x, thigh and calf about +y; positive thigh swings
  the foot backward, the knee points backward (calf angle negative).

  Mass budget (kg):
    trunk                                                        11.640
    4 legs x 3.319 (hip 1.993 + thigh 0.639 + calf 0.207 + foot 0.060
      + 3 motor rotors x 0.14 lumped: HAA and HFE rotors in the
      hip body, KFE rotor in the thigh body)                     13.276
    arm: base 0.468, links 0.748 0.990 0.676 0.426 0.426          3.734
    hand 0.99 + fingers 0.06 (rigid)                              1.050
    mounting plate (chosen so that the total is 30 kg)            0.300
    total                                                        30.000
  (arm_link6 is massless: in the URDF link 6 is the hand, modelled here as the rigid child body arm_hand.)

  Leg link inertias: the Aliengo URDF's link values (COM and principal moments, products neglected),
  combined with the lumped rotors (point masses with 5e-5 kg m^2 isotropic inertia) and, for the calf,
  the foot (0.06 kg sphere, 2/5 m r^2) by the parallel-axis theorem -> fullinertia below.
  Arm link inertias: solid-cylinder approximations of each link (dimensions in the comments).

  Joint armature/damping (chosen): legs armature 0.002 (hip) / 0.015 (thigh, calf) kg m^2 = reflected
  rotor inertia of the Aliengo drives (gear about 8.9); damping 0.1 N m s/rad (drive friction).
  Arm armature 0.01 kg m^2 (harmonic-drive actuators, reflected rotor inertia), damping 0.1 N m s/rad.

  Contacts: robot geoms collide only with the terrain, never with each other: robot contype 1,
  conaffinity 0; terrain (scenes) contype 1, conaffinity 1. Terrain geoms also have priority 1, so the
  contact takes the terrain's friction (0.6 flat and stairs, 0.5 slope) and condim 3. As a second guard,
  robot geoms have friction 0.4, at or below every terrain's, so MuJoCo's default max() rule would give
  the terrain's friction too.

  Keyframe "stand": legs (0, 0.67, -1.30), trunk origin z = 0.0265 + 0.25 cos(0.67) + 0.25 cos(0.63)
  = 0.424462 (foot spheres touch z = 0), trunk top = 0.480462. Feet are 0.008 m behind the hips.
  Arm (arm_j1..6) = (3.4486, 3.3899, 0.8528, 3.1892, 1.1712, 2.6156): end effector 0.48 m in front of and 0.43 m
  above the arm base frame, i.e. at (0.580, 0, 0.491) in the trunk frame (0.435 m above the trunk top) and
  (0.580, 0, 0.915) in the world; hand pointing forward (ee z = +x, ee y = up); elbow (j3 = 48.9 deg)
  and wrist (j5 = 67 deg) away from their limits and from the wrist singularity at j5 = 0; +-0.1 m moves in
  x, y, z at fixed orientation stay within limits (j3 >= 34 deg, j5 >= 35 deg).
-->
<mujoco model="quadarm">
  <compiler angle="radian" inertiafromgeom="auto"/>
  <!-- Elliptic friction cones: the physical (circular) Coulomb cone, not MuJoCo's default pyramid
       |f1| + |f2| <= mu f_n (a diamond that a square controller pyramid overreaches at its corners).
       impratio 10 makes the frictional constraints ten times stiffer than the normal ones, so a
       foot below its friction limit sticks instead of creeping (at impratio 1 the soft friction
       constraint trades slip for force); the slide limit itself is unchanged. -->
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10"/>

  <visual>
    <global offwidth="1280" offheight="720"/>
    <quality shadowsize="4096"/>
  </visual>

  <asset>
    <material name="body" rgba="0.25 0.27 0.30 1"/>
    <material name="leg" rgba="0.35 0.37 0.40 1"/>
    <material name="calf" rgba="0.15 0.15 0.15 1"/>
    <material name="foot" rgba="0.05 0.05 0.05 1"/>
    <material name="plate" rgba="0.7 0.7 0.72 1"/>
    <material name="arm" rgba="0.12 0.12 0.14 1"/>
    <material name="hand" rgba="0.55 0.55 0.6 1"/>
  </asset>

  <default>
    <!-- robot geoms: collide with the terrain only (see header). Group 1: the terrain is in group 0,
         so ray casts for the ground height (fall detection) see the terrain alone. -->
    <geom contype="1" conaffinity="0" condim="3" friction="0.4 0.005 0.0001" group="1"/>
    <site rgba="0.9 0.1 0.1 1" group="3"/>
    <joint type="hinge" damping="0.1"/>
    <motor ctrllimited="true" gear="1"/>
    <default class="hip">
      <joint axis="1 0 0" limited="true" armature="0.002"/>
    </default>
    <default class="thigh">
      <joint axis="0 1 0" limited="true" armature="0.015" range="-0.5235988 3.926991"/>
    </default>
    <default class="calf">
      <joint axis="0 1 0" limited="true" armature="0.015" range="-2.775074 -0.6108652"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.0265" pos="0 0 -0.25" condim="3" friction="0.4 0.005 0.0001" material="foot"/>
    </default>
    <default class="arm">
      <joint axis="0 0 1" armature="0.01" damping="0.1"/>
    </default>
  </default>

  <worldbody>
    <body name="trunk" pos="0 0 0.4244622935">
      <freejoint name="root"/>
      <!-- ROBOT.md: 11.64 kg, COM and principal inertia of the Aliengo trunk -->
      <inertial pos="0.0088 0.0038 0.0003" mass="11.64" diaginertia="0.0519 0.2469 0.2709"/>
      <geom name="trunk" type="box" size="0.3235 0.075 0.056" material="body"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <camera name="track" mode="trackcom" pos="0.2 -2.4 0.45" xyaxes="1 0 0 0 0.259 0.966"/>
      <camera name="track_oblique" mode="trackcom" pos="1.6 -1.9 0.8" xyaxes="0.766 0.643 0 -0.15 0.178 0.972"/>
      <light name="track_light" mode="trackcom" pos="0 0 3" dir="0 0 -1" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1" castshadow="true"/>
      <!-- Legs. Hip (HAA) at (+-0.2407, +-0.051, 0), thigh (HFE) +-0.0868 lateral from the hip, thigh and calf
           0.25 m straight down at zero angles, foot sphere r 0.0265 at the calf end.
           Hip range -50..60 deg on the left legs, mirrored to -60..50 deg on the right legs (positive hip
           angle moves a left foot outward); thigh -30..225 deg; calf -159..-35 deg. -->
      <body name="FL_hip" pos="0.2407 0.051 0">
        <inertial pos="-0.0194574 0.0186247 -1.31522e-05" mass="2.273" fullinertia="0.0037273 0.00512842 0.00653125 -0.000153941 -8.17211e-08 -1.04056e-07"/>
        <joint name="FL_hip_joint" class="hip" range="-0.8726646 1.047198"/>
        <geom name="FL_hip_geom" type="cylinder" size="0.046 0.02" pos="0 0.045 0" quat="0.707107 0.707107 0 0" material="leg"/>
        <body name="FL_thigh" pos="0 0.0868 0">
          <inertial pos="-0.00459932 -0.00318023 -0.0395368" mass="0.779" fullinertia="0.00598532 0.00616763 0.000425148 -2.49642e-06 -3.10356e-05 -2.14598e-05"/>
          <joint name="FL_thigh_joint" class="thigh"/>
          <geom name="FL_thigh_geom" type="box" size="0.0245 0.017 0.11" pos="0 0 -0.125" material="leg"/>
          <body name="FL_calf" pos="0 0 -0.25">
            <inertial pos="0.00215606 0 -0.166671" mass="0.267" fullinertia="0.0068956 0.00690975 5.64018e-05 0 -1.39042e-05 0"/>
            <joint name="FL_calf_joint" class="calf"/>
            <geom name="FL_calf_geom" type="capsule" size="0.016" fromto="0 0 -0.02 0 0 -0.21" material="calf"/>
            <geom name="FL_foot" class="foot"/>
            <site name="FL_foot" pos="0 0 -0.25" size="0.01"/>
          </body>
        </body>
      </body>
      <body name="FR_hip" pos="0.2407 -0.051 0">
        <inertial pos="-0.0194574 -0.0186247 -1.31522e-05" mass="2.273" fullinertia="0.0037273 0.00512842 0.00653125 0.000153941 -8.17211e-08 1.04056e-07"/>
        <joint name="FR_hip_joint" class="hip" range="-1.047198 0.8726646"/>
        <geom name="FR_hip_geom" type="cylinder" size="0.046 0.02" pos="0 -0.045 0" quat="0.707107 0.707107 0 0" material="leg"/>
        <body name="FR_thigh" pos="0 -0.0868 0">
          <inertial pos="-0.00459932 0.00318023 -0.0395368" mass="0.779" fullinertia="0.00598532 0.00616763 0.000425148 2.49642e-06 -3.10356e-05 2.14598e-05"/>
          <joint name="FR_thigh_joint" class="thigh"/>
          <geom name="FR_thigh_geom" type="box" size="0.0245 0.017 0.11" pos="0 0 -0.125" material="leg"/>
          <body name="FR_calf" pos="0 0 -0.25">
            <inertial pos="0.00215606 0 -0.166671" mass="0.267" fullinertia="0.0068956 0.00690975 5.64018e-05 0 -1.39042e-05 0"/>
            <joint name="FR_calf_joint" class="calf"/>
            <geom name="FR_calf_geom" type="capsule" size="0.016" fromto="0 0 -0.02 0 0 -0.21" material="calf"/>
            <geom name="FR_foot" class="foot"/>
            <site name="FR_foot" pos="0 0 -0.25" size="0.01"/>
          </body>
        </body>
      </body>
      <body name="HL_hip" pos="-0.2407 0.051 0">
        <inertial pos="0.0194574 0.0186247 -1.31522e-05" mass="2.273" fullinertia="0.0037273 0.00512842 0.00653125 0.000153941 8.17211e-08 -1.04056e-07"/>
        <joint name="HL_hip_joint" class="hip" range="-0.8726646 1.047198"/>
        <geom name="HL_hip_geom" type="cylinder" size="0.046 0.02" pos="0 0.045 0" quat="0.707107 0.707107 0 0" material="leg"/>
        <body name="HL_thigh" pos="0 0.0868 0">
          <inertial pos="-0.00459932 -0.00318023 -0.0395368" mass="0.779" fullinertia="0.00598532 0.00616763 0.000425148 -2.49642e-06 -3.10356e-05 -2.14598e-05"/>
          <joint name="HL_thigh_joint" class="thigh"/>
          <geom name="HL_thigh_geom" type="box" size="0.0245 0.017 0.11" pos="0 0 -0.125" material="leg"/>
          <body name="HL_calf" pos="0 0 -0.25">
            <inertial pos="0.00215606 0 -0.166671" mass="0.267" fullinertia="0.0068956 0.00690975 5.64018e-05 0 -1.39042e-05 0"/>
            <joint name="HL_calf_joint" class="calf"/>
            <geom name="HL_calf_geom" type="capsule" size="0.016" fromto="0 0 -0.02 0 0 -0.21" material="calf"/>
            <geom name="HL_foot" class="foot"/>
            <site name="HL_foot" pos="0 0 -0.25" size="0.01"/>
          </body>
        </body>
      </body>
      <body name="HR_hip" pos="-0.2407 -0.051 0">
        <inertial pos="0.0194574 -0.0186247 -1.31522e-05" mass="2.273" fullinertia="0.0037273 0.00512842 0.00653125 -0.000153941 8.17211e-08 1.04056e-07"/>
        <joint name="HR_hip_joint" class="hip" range="-1.047198 0.8726646"/>
        <geom name="HR_hip_geom" type="cylinder" size="0.046 0.02" pos="0 -0.045 0" quat="0.707107 0.707107 0 0" material="leg"/>
        <body name="HR_thigh" pos="0 -0.0868 0">
          <inertial pos="-0.00459932 0.00318023 -0.0395368" mass="0.779" fullinertia="0.00598532 0.00616763 0.000425148 2.49642e-06 -3.10356e-05 2.14598e-05"/>
          <joint name="HR_thigh_joint" class="thigh"/>
          <geom name="HR_thigh_geom" type="box" size="0.0245 0.017 0.11" pos="0 0 -0.125" material="leg"/>
          <body name="HR_calf" pos="0 0 -0.25">
            <inertial pos="0.00215606 0 -0.166671" mass="0.267" fullinertia="0.0068956 0.00690975 5.64018e-05 0 -1.39042e-05 0"/>
            <joint name="HR_calf_joint" class="calf"/>
            <geom name="HR_calf_geom" type="capsule" size="0.016" fromto="0 0 -0.02 0 0 -0.21" material="calf"/>
            <geom name="HR_foot" class="foot"/>
            <site name="HR_foot" pos="0 0 -0.25" size="0.01"/>
          </body>
        </body>
      </body>
      <!-- Jaco 2 j2n6s300. Body frames follow the URDF exactly: each body pos/quat is the URDF joint origin
           (xyz, rpy -> quaternion; URDF rpy = fixed-axis roll X, pitch Y, yaw Z, R = Rz(y) Ry(p) Rx(r)), each hinge
           axis is the local z. URDF joint origins (parent -> child):
             j1: xyz (0 0 0.15675) rpy (0, 3.14159, 0) -> quat (0 0 1 0)
             j2: xyz (0 0.0016 -0.11875) rpy (-1.5708, 0, 3.14159) -> quat (0 0 -0.707107 0.707107)
             j3: xyz (0 -0.41 0) rpy (0, 3.14159, 0) -> quat (0 0 1 0)
             j4: xyz (0 0.2073 -0.0114) rpy (-1.5708, 0, 3.14159) -> quat (0 0 -0.707107 0.707107)
             j5: xyz (0 -0.03703 -0.06414) rpy (1.0472, 0, 3.14159) -> quat (0 0 0.5 0.866025)
             j6: xyz (0 -0.03703 -0.06414) rpy (1.0472, 0, 3.14159) -> quat (0 0 0.5 0.866025)
             end effector: xyz (0 0 -0.16) from link 6, rpy (pi, 0, pi/2) -> quat (0 0.707107 0.707107 0)
           Base on the trunk top (z = 0.056) plus the 5 mm mounting plate: arm base frame at (0.10, 0, 0.061),
           axes aligned with the trunk. -->
      <body name="arm_base" pos="0.10 0 0.061">
        <!-- arm base 0.468 kg (cylinder r 0.045, h 0.157, COM at z 0.1255 where actuator 1 sits)
             + mounting plate 0.300 kg (aluminium 160 x 140 x 5 mm, 2700 kg/m^3 -> 0.302 kg; set to 0.300
             so that the robot totals 30.000 kg) -->
        <inertial pos="0 0 0.0755" mass="0.768" fullinertia="0.00468406 0.00483406 0.00160385 0 0 0"/>
        <geom name="arm_mount" type="box" size="0.08 0.07 0.0025" pos="0 0 -0.0025" material="plate"/>
        <geom name="arm_base_geom" type="cylinder" size="0.045 0.075" pos="0 0 0.075" material="arm"/>
        <body name="arm_link1" pos="0 0 0.15675" quat="0 0 1 0">
          <!-- shoulder housing: solid cylinder r 0.045, h 0.12, along z -->
          <inertial pos="0 -0.002 -0.0605" mass="0.748" fullinertia="0.00127628 0.00127628 0.00075735 0 0 0"/>
          <joint name="arm_j1" class="arm" limited="false"/>
          <geom name="arm_link1_geom" type="capsule" size="0.045" fromto="0 0 -0.005 0 0.0016 -0.1" material="arm"/>
          <body name="arm_link2" pos="0 0.0016 -0.11875" quat="0 0 -0.7071067812 0.7071067812">
            <!-- upper arm: solid cylinder r 0.04, l 0.41, along y -->
            <inertial pos="0 -0.2065 -0.01" mass="0.99" fullinertia="0.0142642 0.000792 0.0142642 0 0 0"/>
            <joint name="arm_j2" class="arm" range="0.8203047 5.462881" limited="true"/>
            <geom name="arm_link2_housing" type="cylinder" size="0.045 0.04" material="arm"/>
            <geom name="arm_link2_geom" type="capsule" size="0.035" fromto="0 -0.03 0 0 -0.38 0" material="arm"/>
            <body name="arm_link3" pos="0 -0.41 0" quat="0 0 1 0">
              <!-- forearm: solid cylinder r 0.03, l 0.2073, along y -->
              <inertial pos="0 0.081 -0.0086" mass="0.676" fullinertia="0.00257293 0.0003042 0.00257293 0 0 0"/>
              <joint name="arm_j3" class="arm" range="0.3316126 5.951573" limited="true"/>
              <geom name="arm_link3_housing" type="cylinder" size="0.04 0.035" material="arm"/>
              <geom name="arm_link3_geom" type="capsule" size="0.03" fromto="0 0.03 -0.002 0 0.2073 -0.0114" material="arm"/>
              <body name="arm_link4" pos="0 0.2073 -0.0114" quat="0 0 -0.7071067812 0.7071067812">
                <!-- wrist 1: near-isotropic, cylinder r 0.035 l 0.074 (COM half-way to joint 5) -->
                <inertial pos="0 -0.0185 -0.0321" mass="0.426" fullinertia="0.00032 0.0003 0.0003 0 0 0"/>
                <joint name="arm_j4" class="arm" limited="false"/>
                <geom name="arm_link4_geom" type="capsule" size="0.033" fromto="0 0 0 0 -0.03703 -0.06414" material="arm"/>
                <body name="arm_link5" pos="0 -0.03703 -0.06414" quat="0 0 0.5 0.8660254038">
                  <!-- wrist 2: same as wrist 1 -->
                  <inertial pos="0 -0.0185 -0.0321" mass="0.426" fullinertia="0.00032 0.0003 0.0003 0 0 0"/>
                  <joint name="arm_j5" class="arm" limited="false"/>
                  <geom name="arm_link5_geom" type="capsule" size="0.033" fromto="0 0 0 0 -0.03703 -0.06414" material="arm"/>
                  <body name="arm_link6" pos="0 -0.03703 -0.06414" quat="0 0 0.5 0.8660254038">
                    <!-- link 6 = the hand in the URDF: its mass is all in the rigid child body arm_hand (welded, no DoF),
                         so this body is massless (its ring geom has mass 0) and arm_j6 moves the hand's inertia. -->
                    <joint name="arm_j6" class="arm" limited="false"/>
                    <geom name="arm_link6_geom" type="cylinder" size="0.035 0.01" mass="0" material="arm"/>
                    <!-- rigid 3-finger hand, no DoF: 0.99 kg hand (cylinder r 0.04, l 0.12, COM 0.06 from the wrist) + 0.06 kg fingers -->
                    <body name="arm_hand">
                      <inertial pos="0 0 -0.0642857" mass="1.05" fullinertia="0.00191221 0.00191221 0.000802 0 0 0"/>
                      <geom name="arm_palm" type="cylinder" size="0.04 0.05" pos="0 0 -0.05" material="hand"/>
                      <geom name="arm_finger1" type="capsule" size="0.009" fromto="0 0.03 -0.1 0 0.012 -0.175" material="hand"/>
                      <geom name="arm_finger2" type="capsule" size="0.009" fromto="0.026 -0.015 -0.1 0.01 -0.006 -0.175" material="hand"/>
                      <geom name="arm_finger3" type="capsule" size="0.009" fromto="-0.026 -0.015 -0.1 -0.01 -0.006 -0.175" material="hand"/>
                      <site name="ee" pos="0 0 -0.16" quat="0 0.7071067812 0.7071067812 0" size="0.012" rgba="1 0.2 0.2 1"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- torque motors, gear 1, limits from ROBOT.md (hip 44, thigh 44, calf 55 N m; arm j1-j3 30.5, j4-j6 6.8 N m);
       order = joint order = qvel[6:24] order -->
  <actuator>
    <motor name="FL_hip_joint_motor" joint="FL_hip_joint" ctrlrange="-44 44"/>
    <motor name="FL_thigh_joint_motor" joint="FL_thigh_joint" ctrlrange="-44 44"/>
    <motor name="FL_calf_joint_motor" joint="FL_calf_joint" ctrlrange="-55 55"/>
    <motor name="FR_hip_joint_motor" joint="FR_hip_joint" ctrlrange="-44 44"/>
    <motor name="FR_thigh_joint_motor" joint="FR_thigh_joint" ctrlrange="-44 44"/>
    <motor name="FR_calf_joint_motor" joint="FR_calf_joint" ctrlrange="-55 55"/>
    <motor name="HL_hip_joint_motor" joint="HL_hip_joint" ctrlrange="-44 44"/>
    <motor name="HL_thigh_joint_motor" joint="HL_thigh_joint" ctrlrange="-44 44"/>
    <motor name="HL_calf_joint_motor" joint="HL_calf_joint" ctrlrange="-55 55"/>
    <motor name="HR_hip_joint_motor" joint="HR_hip_joint" ctrlrange="-44 44"/>
    <motor name="HR_thigh_joint_motor" joint="HR_thigh_joint" ctrlrange="-44 44"/>
    <motor name="HR_calf_joint_motor" joint="HR_calf_joint" ctrlrange="-55 55"/>
    <motor name="arm_j1_motor" joint="arm_j1" ctrlrange="-30.5 30.5"/>
    <motor name="arm_j2_motor" joint="arm_j2" ctrlrange="-30.5 30.5"/>
    <motor name="arm_j3_motor" joint="arm_j3" ctrlrange="-30.5 30.5"/>
    <motor name="arm_j4_motor" joint="arm_j4" ctrlrange="-6.8 6.8"/>
    <motor name="arm_j5_motor" joint="arm_j5" ctrlrange="-6.8 6.8"/>
    <motor name="arm_j6_motor" joint="arm_j6" ctrlrange="-6.8 6.8"/>
  </actuator>

  <custom>
    <!-- Joint speed limits (rad/s), in joint order FL, FR, HL, HR (hip, thigh, calf), arm j1..j6.
         Aliengo: hip and thigh 20, calf 16. Jaco 2 actuator firmware: j1-j3 36 deg/s = 0.628,
         j4-j6 48 deg/s = 0.838. The controller enforces them as joint-acceleration bounds. -->
    <numeric name="joint_velocity_limit_rad_s" size="18"
             data="20 20 16  20 20 16  20 20 16  20 20 16  0.628 0.628 0.628 0.838 0.838 0.838"/>
  </custom>

  <keyframe>
    <!-- trunk upright at z = 0.424462 (feet touch z = 0, trunk top 0.4805); legs (0, 0.67, -1.30); arm folded forward, see header -->
    <key name="stand" qpos="0 0 0.4244622935 1 0 0 0
                            0 0.67 -1.3  0 0.67 -1.3  0 0.67 -1.3  0 0.67 -1.3
                            3.4486 3.3899 0.8528 3.1892 1.1712 2.6156"/>
  </keyframe>
</mujoco>
