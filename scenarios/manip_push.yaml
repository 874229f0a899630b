# Pushes (issue 8 item 7): 100 N for 0.1 s on the trunk from the front, the back, the left and the
# right; 25 N for 0.2 s on the hand down, up, forward and sideways; 50 N for 0.1 s on the hand
# down and sideways. No fall, and no stance foot slides more than 1 cm in all.
format_version: 1
name: manip_push
description: trunk pushes of 100 N x 0.1 s and hand pushes of 25 N x 0.2 s and 50 N x 0.1 s
scene: flat
duration_s: 21.0
initial: {mode: manipulation}
controller: {type: wbc}
timeline:
  - {at_s: 1.0, for_s: 0.1, push: {body: trunk, force_N: [-100, 0, 0]}}
  - {at_s: 3.0, for_s: 0.1, push: {body: trunk, force_N: [100, 0, 0]}}
  - {at_s: 5.0, for_s: 0.1, push: {body: trunk, force_N: [0, 100, 0]}}
  - {at_s: 7.0, for_s: 0.1, push: {body: trunk, force_N: [0, -100, 0]}}
  - {at_s: 9.0, for_s: 0.2, push: {body: arm_hand, force_N: [0, 0, -25]}}
  - {at_s: 11.0, for_s: 0.2, push: {body: arm_hand, force_N: [0, 0, 25]}}
  - {at_s: 13.0, for_s: 0.2, push: {body: arm_hand, force_N: [25, 0, 0]}}
  - {at_s: 15.0, for_s: 0.2, push: {body: arm_hand, force_N: [0, 25, 0]}}
  - {at_s: 17.0, for_s: 0.1, push: {body: arm_hand, force_N: [0, 0, -50]}}
  - {at_s: 19.0, for_s: 0.1, push: {body: arm_hand, force_N: [0, -50, 0]}}
expect:
  fell: false
  foot_slip_path_m: {max: 0.01}
  qp_fallback_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
  torque_chatter_ticks: {max: 0}
