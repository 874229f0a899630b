# Paper section 3.2 / Table 2: trotting on flat ground with the arm held at its joint angles.
# Forward at 0.5 m/s, backward at 0.3, sideways at 0.3 each way, turning in place at 0.6 rad/s
# each way, and diagonally while turning, each for 4 s with a 2 s stop after it (the gait stops
# back to four feet and starts again).
format_version: 1
name: trot_flat
description: Trot forward, backward, sideways, turning in place and diagonally, with stops
scene: flat
duration_s: 49.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - {at_s: 1.0, for_s: 4.0, base_velocity: {vx_m_s: 0.5}}
  - {at_s: 7.0, for_s: 4.0, base_velocity: {vx_m_s: -0.3}}
  - {at_s: 13.0, for_s: 4.0, base_velocity: {vy_m_s: 0.3}}
  - {at_s: 19.0, for_s: 4.0, base_velocity: {vy_m_s: -0.3}}
  - {at_s: 25.0, for_s: 4.0, base_velocity: {yaw_rate_rad_s: 0.6}}
  - {at_s: 31.0, for_s: 4.0, base_velocity: {yaw_rate_rad_s: -0.6}}
  - {at_s: 37.0, for_s: 4.0, base_velocity: {vx_m_s: 0.3, vy_m_s: 0.2, yaw_rate_rad_s: 0.3}}
  - {at_s: 43.0, for_s: 4.0, base_velocity: {vx_m_s: -0.2, vy_m_s: -0.2, yaw_rate_rad_s: -0.4}}
expect:
  fell: false
  leg_terrain_contact_ticks: {max: 0}
  planned_fall_ticks: {max: 0}
  qp_fallback_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
  torque_clipped_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
  # issue 9's must-show: the commanded velocities tracked, the stance feet at rest, chatter
  # under 1 % of the 24500 ticks
  vel_track_err_mean_m_s: {max: 0.05}
  yaw_rate_track_err_mean_rad_s: {max: 0.05}
  stance_slip_max_m: {max: 0.01}
  torque_chatter_ticks: {max: 245}
