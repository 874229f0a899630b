# Unmodelled payload (issue 8): 2 kg in the hand that the controller's model does not know
# (19.6 N down), while the operator moves the end effector +-0.1 m in x, y and z (5 cm/s). The
# controller's payload observer learns the load (docs/wbc.md) and the EE task's integral action
# takes up the transient; the governor refuses nothing it can do.
format_version: 1
name: manip_payload
description: EE moves of +-0.1 m in x, y, z with an unmodelled 2 kg payload in the hand
scene: flat
duration_s: 26.0
initial: {mode: manipulation}
payload: {body: arm_hand, mass_kg: 2.0}
controller: {type: wbc}
timeline:
  - {at_s: 1.5, for_s: 2.0, ee_twist: {linear_m_s: [0.05, 0, 0]}}
  - {at_s: 3.5, for_s: 4.0, ee_twist: {linear_m_s: [-0.05, 0, 0]}}
  - {at_s: 7.5, for_s: 2.0, ee_twist: {linear_m_s: [0.05, 0, 0]}}
  - {at_s: 9.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0.05, 0]}}
  - {at_s: 11.5, for_s: 4.0, ee_twist: {linear_m_s: [0, -0.05, 0]}}
  - {at_s: 15.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0.05, 0]}}
  - {at_s: 17.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0, 0.05]}}
  - {at_s: 19.5, for_s: 4.0, ee_twist: {linear_m_s: [0, 0, -0.05]}}
  - {at_s: 23.5, for_s: 2.0, ee_twist: {linear_m_s: [0, 0, 0.05]}}
expect:
  fell: false
  ee_pos_err_max_m: {max: 0.01}
  ee_cmd_refused_max_m: {max: 0.001}
  qp_fallback_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
  torque_chatter_ticks: {max: 0}
  torque_step_bound_ticks: {max: 0}
