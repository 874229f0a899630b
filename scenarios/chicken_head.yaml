# Paper section 3.2, Fig. 5-6 (issue 10): the "chicken head". The hand's target is fixed in the
# world where the hand is at 0.5 s, and the base trots around it: forward, back past the start,
# forward to it, then right, left past the start and right to it, at 0.1 m/s (scaled down to
# what the arm can follow), with stops between. The arm's joints track the IK of the target
# relative to the measured base by joint PD; the legs balance the arm.
format_version: 1
name: chicken_head
description: The hand held at a world point while the base trots forward, back, right and left around it
scene: flat
duration_s: 24.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - {at_s: 0.5, arm_target: world}
  - {at_s: 1.0, for_s: 1.5, base_velocity: {vx_m_s: 0.1}}
  - {at_s: 3.5, for_s: 3.0, base_velocity: {vx_m_s: -0.1}}
  - {at_s: 7.5, for_s: 1.5, base_velocity: {vx_m_s: 0.1}}
  - {at_s: 10.0, for_s: 1.5, base_velocity: {vy_m_s: -0.1}}
  - {at_s: 12.5, for_s: 3.0, base_velocity: {vy_m_s: 0.1}}
  - {at_s: 16.5, for_s: 1.5, base_velocity: {vy_m_s: -0.1}}
  - {at_s: 19.0, for_s: 1.5, base_velocity: {vx_m_s: 0.1, yaw_rate_rad_s: 0.2}}
  - {at_s: 21.0, for_s: 1.5, base_velocity: {vx_m_s: -0.1, yaw_rate_rad_s: -0.2}}
expect:
  fell: false
  leg_terrain_contact_ticks: {max: 0}
  planned_fall_ticks: {max: 0}
  ee_pos_dev_max_m: {max: 0.02}
  ee_pos_dev_rms_m: {max: 0.005}
  ee_pos_dev_ticks: {min: 2000}
  base_travel_m: {min: 1.0}
  qp_fallback_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
  torque_clipped_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
