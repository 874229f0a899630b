<mujoco model="quadarm_stairs10">
<!--
  Stairs: risers 0.10 m, treads 0.30 m, friction 0.6. Profile along x (y in [-4, 4]: 8 m wide, so that a random operator who turns does not walk off its side):
    x < 1.00        flat floor, z = 0 (the robot starts at x = 0, its front feet at x = 0.23)
    1.00 .. 1.30   step 1 up, top z = 0.10
    1.30 .. 1.60   step 2 up, top z = 0.20
    1.60 .. 1.90   step 3 up, top z = 0.30
    1.90 .. 2.20   step 4 up, top z = 0.40
    2.20 .. 3.70   landing, z = 0.50 (1.5 m long)
    3.70 .. 4.00   step down, top z = 0.40
    4.00 .. 4.30   step down, top z = 0.30
    4.30 .. 4.60   step down, top z = 0.20
    4.60 .. 4.90   step down, top z = 0.10
    x > 4.90        flat floor, z = 0
  i.e. 4 steps (5 risers of 0.10 m) up to a 0.50 m landing, and the same down. Each step is a solid box from
  z = -0.05 up to its tread; neighbouring boxes share their faces exactly (no gaps).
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

  <statistic center="1.5 0 0.5" extent="3"/>

  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="0.3 0.2 -1" diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2" castshadow="false"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="step_up1" type="box" size="0.15 4.0 0.075" pos="1.15 0 0.025" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="step_up2" type="box" size="0.15 4.0 0.125" pos="1.45 0 0.075" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="step_up3" type="box" size="0.15 4.0 0.175" pos="1.75 0 0.125" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="step_up4" type="box" size="0.15 4.0 0.225" pos="2.05 0 0.175" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="landing" type="box" size="0.75 4.0 0.275" pos="2.95 0 0.225" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="step_down1" type="box" size="0.15 4.0 0.225" pos="3.85 0 0.175" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="step_down2" type="box" size="0.15 4.0 0.175" pos="4.15 0 0.125" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="step_down3" type="box" size="0.15 4.0 0.125" pos="4.45 0 0.075" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
    <geom name="step_down4" type="box" size="0.15 4.0 0.075" pos="4.75 0 0.025" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.6 0.005 0.0001"/>
  </worldbody>
</mujoco>
