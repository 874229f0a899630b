# A random operator on the 20 degree slope (issue 11): the robustness figure of the blind trot, as
# a family of runs. Not a demo scenario: run it over many seeds with
#   tools/seed_sweep sweeps/slope20_random.yaml --seeds 0-79
# (the --seed mixes into the random_teleop block below). Forward speeds of 0.1 to 0.4 m/s held
# 0.5 to 3 s each, with a little sideways speed and turning, for 39 s: up the ramp, across the top
# and down, often stopping on the way. The scene is 8 m wide, so that a run that turns does not
# walk off a side. Each seed is a pass when the robot stands and the controller's physical
# counters stay at zero.
format_version: 1
name: slope20_random
description: Random operator on the 20 degree slope, hand held in the heading frame
scene: slope20
duration_s: 40.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - {at_s: 0.5, arm_target: heading}
  - at_s: 1.0
    for_s: 39.0
    random_teleop:
      seed: 1
      max_linear_m_s: 0.0
      max_angular_rad_s: 0.0
      hold_s: [0.5, 3.0]
      base_vx_m_s: [0.1, 0.4]
      base_vy_max_m_s: 0.05
      base_yaw_rate_max_rad_s: 0.1
expect:
  fell: false
  qp_fallback_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
