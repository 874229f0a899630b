# Paper Fig. 3a / Table 1: teleoperation in manipulation mode. The end effector moves along x, y, z
# (+-10 cm each: out at 5 cm/s for 2 s, back, the other way, back) and turns about roll, pitch,
# yaw (+-0.3 rad each at 0.15 rad/s), all inside the arm's reach: the base must not move.
format_version: 1
name: manip_teleop
description: EE teleoperation along/about each world axis inside reach; the base holds still
scene: flat
duration_s: 49.5
initial: {mode: manipulation}
controller: {type: wbc}
timeline:
  - {at_s: 0.5, for_s: 2.0, ee_twist: {linear_m_s: [0.05, 0, 0]}}
  - {at_s: 2.5, for_s: 2.0, ee_twist: {linear_m_s: [-0.05, 0, 0]}}
  - {at_s: 4.5, for_s: 2.0, ee_twist: {linear_m_s: [-0.05, 0, 0]}}
  - {at_s: 6.5, for_s: 2.0, ee_twist: {linear_m_s: [0.05, 0, 0]}}
  - {at_s: 8.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0.05, 0]}}
  - {at_s: 10.5, for_s: 2.0, ee_twist: {linear_m_s: [0, -0.05, 0]}}
  - {at_s: 12.5, for_s: 2.0, ee_twist: {linear_m_s: [0, -0.05, 0]}}
  - {at_s: 14.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0.05, 0]}}
  - {at_s: 16.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0, 0.05]}}
  - {at_s: 18.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0, -0.05]}}
  - {at_s: 20.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0, -0.05]}}
  - {at_s: 22.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0, 0.05]}}
  - {at_s: 24.5, for_s: 2.0, ee_twist: {angular_rad_s: [0.15, 0, 0]}}
  - {at_s: 26.5, for_s: 2.0, ee_twist: {angular_rad_s: [-0.15, 0, 0]}}
  - {at_s: 28.5, for_s: 2.0, ee_twist: {angular_rad_s: [-0.15, 0, 0]}}
  - {at_s: 30.5, for_s: 2.0, ee_twist: {angular_rad_s: [0.15, 0, 0]}}
  - {at_s: 32.5, for_s: 2.0, ee_twist: {angular_rad_s: [0, 0.15, 0]}}
  - {at_s: 34.5, for_s: 2.0, ee_twist: {angular_rad_s: [0, -0.15, 0]}}
  - {at_s: 36.5, for_s: 2.0, ee_twist: {angular_rad_s: [0, -0.15, 0]}}
  - {at_s: 38.5, for_s: 2.0, ee_twist: {angular_rad_s: [0, 0.15, 0]}}
  - {at_s: 40.5, for_s: 2.0, ee_twist: {angular_rad_s: [0, 0, 0.15]}}
  - {at_s: 42.5, for_s: 2.0, ee_twist: {angular_rad_s: [0, 0, -0.15]}}
  - {at_s: 44.5, for_s: 2.0, ee_twist: {angular_rad_s: [0, 0, -0.15]}}
  - {at_s: 46.5, for_s: 2.0, ee_twist: {angular_rad_s: [0, 0, 0.15]}}
# Speed is measured, not asserted: tick_us_median is in the metrics and bench/wbc_bench (these
# scenarios also run in the test suite, where a timing threshold would only measure the machine).
expect:
  fell: false
  ee_pos_err_max_m: {max: 0.01}
  ee_ori_err_max_rad: {max: 0.05}
  base_pos_err_max_m: {max: 0.005}
  base_ori_err_max_rad: {max: 0.02}
  ee_target_reachable_fraction: {min: 1.0}
  qp_fallback_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
  torque_clipped_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
  torque_chatter_ticks: {max: 0}
  torque_step_bound_ticks: {max: 0}
  foot_slip_path_m: {max: 0.005}
  ee_cmd_refused_max_m: {max: 0.001}
