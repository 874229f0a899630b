# A random operator on the stairs (issue 11) with pushes: forward at 0.1 to 0.3 m/s, up to
# 0.05 m/s across and 0.1 rad/s of yaw, each held 0.5 to 3 s, a quarter of them stops, up the
# four 10 cm steps, across the landing and down the far side; 80 N on the trunk for 0.1 s in a
# random horizontal direction every 4 to 10 s; the hand held in the heading frame. stairs10 is
# 8 m wide, so that a turning operator does not walk off its side. Run it over many seeds with
#   tools/seed_sweep sweeps/stairs10_random_push.yaml --seeds 0-39
format_version: 1
name: stairs10_random_push
description: Random forward operator on the 10 cm stairs with 80 N pushes, hand held in the heading frame
scene: stairs10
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
      base_vx_m_s: [0.1, 0.3]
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
