<mujoco model="quadarm_slope20">
<!--
  20 degree slope, friction 0.5 everywhere (floor and ramps). Profile along x (y in [-4, 4]):
    x < 1.00000            flat floor, z = 0 (the robot starts at x = 0, its front feet at x = 0.23)
    1.00000 .. 2.09899    ramp up at 20 deg (horizontal run 1.09899 = 0.4 / tan 20 deg, slope length 1.16952)
    2.09899 .. 3.59899    flat top, z = 0.4, 1.5 m long
    3.59899 .. 4.69798    ramp down at 20 deg
    x > 4.69798            flat floor, z = 0
  Ramps are boxes rotated about y by -/+20 deg: the top face of "ramp_up" runs from 0.2 m (along the slope)
  below the floor to exactly the plateau's top edge (x = 2.09899, z = 0.4); its end face there lies inside the
  plateau box, and it is 0.5257 m thick so that its underside is below z = 0 everywhere (solid, no hollow, no
  step or gap at either joint). "ramp_down" is its mirror image about x = 2.84899. The plateau box spans
  z = -0.1 .. 0.4.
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
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.5 0.005 0.0001"/>
    <geom name="ramp_up" type="box" size="0.68476088 4.0 0.262835554" pos="1.54542128 0 -0.0811866454" quat="0.984807753 0 -0.173648178 0" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.5 0.005 0.0001"/>
    <geom name="plateau" type="box" size="0.75 4.0 0.25" pos="2.84899097 0 0.15" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.5 0.005 0.0001"/>
    <geom name="ramp_down" type="box" size="0.68476088 4.0 0.262835554" pos="4.15256066 0 -0.0811866454" quat="0.984807753 0 0.173648178 0" material="terrain" group="0" contype="1" conaffinity="1" condim="3" priority="1" friction="0.5 0.005 0.0001"/>
  </worldbody>
</mujoco>
