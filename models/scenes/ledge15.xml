<mujoco model="quadarm_ledge15">
<!--
  A 15 cm ledge: the robot starts on a platform whose top is at z = 0 (x from -2 to 0.6, 3 m wide; its
  front feet stand 0.37 m before the edge), and beyond it the plane "floor" is at z = -0.15. Friction 0.6
  (torsional 0.005, rolling 0.0001) on both. A step down deeper than a stair's 10 cm, for the late
  touchdown's search (tests/wbc/trot_controller_test.cpp).
  Terrain geoms are static geoms of the world body (no joints: the robot's qpos layout is unchanged), with
  contype 1, conaffinity 1 (the robot's geoms have conaffinity 0, so they collide with the terrain only) and
  priority 1, so each contact takes the terrain's friction and condim (3).
-->
  <!-- the robot: its path is resolved by MuJoCo relative to this (the main) file's directory -->
  <include file="../quadarm.xml"/>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0" width="512" height="3072"/>
    <texture name="groundplane" type="2d" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
             markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.2"/>
    <texture name="terrain" type="2d" builtin="checker" mark="edge" rgb1="0.45 0.42 0.38" rgb2="0.38 0.35 0.32"
             markrgb="0.9 0.9 0.9" width="300" height="300"/>
    <material name="terrain" texture="terrain" texuniform="true" texrepeat="5 5"/>
  </asset>

  <statistic center="0 0 0.5" extent="1.5"/>

  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="0.3 0.2 -1" diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2" castshadow="false"/>
    <geom name="floor" type="plane" size="0 0 0.05" pos="0 0 -0.15" material="groundplane" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="platform" type="box" size="1.3 1.5 0.1" pos="-0.7 0 -0.1" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
  </worldbody>
</mujoco>
