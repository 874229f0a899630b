# Paper Fig. 3c-d and Fig. 4: the end effector goes forward beyond what the arm alone reaches, up
# to the reference's position bound (0.50 m ahead of where manipulation began), holds, and
# returns. Past the arm's fixed-base reach the end-effector task (level 2) takes the base's
# freedom: the torso leans toward the target (level 3 gives way), and comes back with the hand.
format_version: 1
name: manip_reach_far
description: EE forward past the arm's reach up to the bound; the torso adapts; return
scene: flat
duration_s: 25.0
initial: {mode: manipulation}
controller:
  type: wbc
  wbc:
    ee_bound_half_extent_m: [0.50, 0.30, 0.30]
timeline:
  - {at_s: 0.5, for_s: 10.0, ee_twist: {linear_m_s: [0.05, 0, 0]}}   # 0.50 m: up to the bound
  - {at_s: 13.5, for_s: 10.0, ee_twist: {linear_m_s: [-0.05, 0, 0]}}
# Speed is measured, not asserted: tick_us_median is in the metrics and bench/wbc_bench (these
# scenarios also run in the test suite, where a timing threshold would only measure the machine).
expect:
  fell: false
  base_shift_toward_target_m: {min: 0.05}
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
  # set changes as the hind feet unload near the arm's reach. Measured 17; the limit is a
  # regression guard, with room for other machines.
  torque_step_bound_ticks: {max: 100}
  foot_slip_path_m: {max: 0.01}
  ee_cmd_refused_max_m: {max: 0.001}
