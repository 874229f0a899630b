# Issue 10 item 4: the mode supervisor. Three times: manipulation (the hand moved forward and
# back, then up and down), loco-manipulation (a few trot steps forward, then back), stand (the
# trotting stack on four feet), and manipulation again. Manipulation -> loco waits for the base
# to be back within 2 cm and 3 degrees of its nominal pose; loco -> manipulation waits for all
# four feet to be down. Every switch resets the stack it starts, re-anchored where the robot is.
format_version: 1
name: mode_switch
description: Manipulation, a few trot steps, stand, manipulation, three times
scene: flat
duration_s: 27.0
initial: {mode: manipulation}
controller: {type: wbc}
timeline:
  - {at_s: 0.5, for_s: 1.0, ee_twist: {linear_m_s: [0.05, 0, 0]}}
  - {at_s: 1.5, for_s: 1.0, ee_twist: {linear_m_s: [-0.05, 0, 0.03]}}
  - {at_s: 3.0, mode: locomanipulation}
  - {at_s: 3.5, for_s: 1.2, base_velocity: {vx_m_s: 0.2}}
  - {at_s: 5.0, for_s: 1.2, base_velocity: {vx_m_s: -0.2}}
  - {at_s: 7.0, mode: stand}
  - {at_s: 8.0, mode: manipulation}
  - {at_s: 8.5, for_s: 1.0, ee_twist: {linear_m_s: [0, 0.05, 0]}}
  - {at_s: 9.5, for_s: 1.0, ee_twist: {linear_m_s: [0, -0.05, -0.03]}}
  - {at_s: 11.0, mode: locomanipulation}
  - {at_s: 11.5, for_s: 1.2, base_velocity: {vy_m_s: 0.15}}
  - {at_s: 13.0, for_s: 1.2, base_velocity: {vy_m_s: -0.15}}
  - {at_s: 15.0, mode: stand}
  - {at_s: 16.0, mode: manipulation}
  - {at_s: 16.5, for_s: 1.0, ee_twist: {linear_m_s: [0.04, 0.04, 0], angular_rad_s: [0, 0, 0.2]}}
  - {at_s: 17.5, for_s: 1.0, ee_twist: {linear_m_s: [-0.04, -0.04, 0], angular_rad_s: [0, 0, -0.2]}}
  - {at_s: 19.0, mode: locomanipulation}
  - {at_s: 19.5, for_s: 1.5, base_velocity: {yaw_rate_rad_s: 0.3}}
  - {at_s: 21.5, for_s: 1.5, base_velocity: {yaw_rate_rad_s: -0.3}}
  - {at_s: 24.0, mode: stand}
  - {at_s: 25.0, mode: manipulation}
expect:
  fell: false
  leg_terrain_contact_ticks: {max: 0}
  planned_fall_ticks: {max: 0}
  mode_switches: {min: 6}
  mode_events_refused: {max: 0}
  qp_fallback_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
  torque_clipped_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
