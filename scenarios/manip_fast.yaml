# Fast moves (issue 8): an operator who pushes the stick hard. Diagonal EE moves at 0.25 m/s while
# turning at 0.5 rad/s (about twice what the arm's joint speed limits allow), a reversal without
# a stop, a long push forward past the arm's reach and the torso's range, one up and one down
# past the reachable set. The governor slows and stops the reference and reports the refusal
# (ee_cmd_refused_max_m); the robot keeps every limit and does not fall.
format_version: 1
name: manip_fast
description: fast diagonal and turning EE moves, reversals, and moves past the reach
scene: flat
duration_s: 24.0
initial: {mode: manipulation}
controller: {type: wbc}
timeline:
  - {at_s: 0.5, for_s: 1.5, ee_twist: {linear_m_s: [0.18, 0.18, 0.0], angular_rad_s: [0, 0, 0.5]}}
  - {at_s: 2.0, for_s: 1.5, ee_twist: {linear_m_s: [-0.18, -0.18, 0.0], angular_rad_s: [0, 0, -0.5]}}
  - {at_s: 4.0, for_s: 1.5, ee_twist: {linear_m_s: [0.0, -0.18, 0.18], angular_rad_s: [0.5, 0, 0]}}
  - {at_s: 5.5, for_s: 1.5, ee_twist: {linear_m_s: [0.0, 0.18, -0.18], angular_rad_s: [-0.5, 0, 0]}}
  - {at_s: 7.5, for_s: 4.0, ee_twist: {linear_m_s: [0.25, 0, 0]}}                # far past the reach
  - {at_s: 11.5, for_s: 4.0, ee_twist: {linear_m_s: [-0.25, 0, 0]}}
  - {at_s: 16.0, for_s: 3.0, ee_twist: {linear_m_s: [0, 0, 0.25], angular_rad_s: [0, 0.5, 0]}}  # up, past the reach
  - {at_s: 19.0, for_s: 4.0, ee_twist: {linear_m_s: [0, 0, -0.25], angular_rad_s: [0, -0.5, 0]}} # down to the floor
expect:
  fell: false
  qp_fallback_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
  torque_chatter_ticks: {max: 0}
  ee_cmd_refused_max_m: {min: 0.05}   # past the reach the governor refuses, and says so
