# Paper Fig. 3b: the end effector goes down in front of the robot until it is 3 cm above the
# ground, holds, and comes back. The hand turns to point down on the way (so its fingers, which
# reach 2.4 cm past the end-effector point, stay off the ground). The target leaves the arm's
# fixed-base reach on the way down: the torso pitches and lowers to follow (lower priority).
format_version: 1
name: manip_reach_ground
description: EE down to 3 cm above the ground in front of the robot, hold, return
scene: flat
duration_s: 24.0
initial: {mode: manipulation}
controller:
  type: wbc
  wbc:
    ee_bound_half_extent_m: [0.35, 0.30, 0.95]
    ee_min_height_m: 0.03          # the reference stops 3 cm above the ground
timeline:
  # One twist at a time: each event replaces the whole 6-D twist.
  - {at_s: 0.5, for_s: 3.0, ee_twist: {linear_m_s: [0, 0, -0.1], angular_rad_s: [0, 0.5236, 0]}}
  - {at_s: 3.5, for_s: 5.8, ee_twist: {linear_m_s: [0, 0, -0.1]}}   # to 3.5 cm; the bound is 3 cm
  - {at_s: 12.0, for_s: 5.8, ee_twist: {linear_m_s: [0, 0, 0.1]}}
  - {at_s: 18.0, for_s: 3.0, ee_twist: {linear_m_s: [0, 0, 0.095], angular_rad_s: [0, -0.5236, 0]}}
# Speed is measured, not asserted: tick_us_median is in the metrics and bench/wbc_bench (these
# scenarios also run in the test suite, where a timing threshold would only measure the machine).
expect:
  fell: false
  ee_min_z_m: {max: 0.05}
  foot_slip_max_m: {max: 0.005}
  ee_pos_err_max_m: {max: 0.02}
  qp_fallback_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
  torque_clipped_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
  torque_chatter_ticks: {max: 0}
  # Ticks where the torque slew-rate bound held a step (docs/wbc.md): where the solve's active
  # set changes as the hind feet unload while the torso leans toward the ground. Measured 32;
  # the limit is a regression guard, with room for other machines.
  torque_step_bound_ticks: {max: 100}
  foot_slip_path_m: {max: 0.01}
  ee_cmd_refused_max_m: {max: 0.001}
