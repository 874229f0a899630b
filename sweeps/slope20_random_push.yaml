# The random operator of sweeps/slope20_random.yaml with pushes (issue 11): 80 N on the trunk
# for 0.1 s, in a random horizontal direction, every 4 to 10 s, on the way up, across the top and
# down. Run it over many seeds with
#   tools/seed_sweep sweeps/slope20_random_push.yaml --seeds 0-179
# With the trot as it is (the rolling ZMP off), 156 of seeds 0-179 meet every expectation; with
# the roll at 0.5, 140: the figure that kept it off (docs/wbc.md, "Blind terrain").
format_version: 1
name: slope20_random_push
description: Random operator on the 20 degree slope with 80 N pushes, hand held in the heading frame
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
      push_trunk_force_N: 80.0
      push_s: 0.1
      push_every_s: [4.0, 10.0]
expect:
  fell: false
  qp_fallback_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
