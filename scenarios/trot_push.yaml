# Push recovery while trotting (issue 9): at 0.3 m/s forward, 100 N for 0.1 s on the trunk from
# the left, then from the right, and 80 N for 0.1 s from the front. Each push changes the LIP
# state; the next replan (at the next touchdown) puts the footholds where they absorb it, and the
# robot takes recovery steps instead of fighting the push at the feet.
format_version: 1
name: trot_push
description: trotting at 0.3 m/s, pushed 100 N x 0.1 s from each side and 80 N x 0.1 s from the front
scene: flat
duration_s: 12.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - {at_s: 1.0, for_s: 10.5, base_velocity: {vx_m_s: 0.3}}
  - {at_s: 3.0, for_s: 0.1, push: {body: trunk, force_N: [0, 100, 0]}}
  - {at_s: 5.5, for_s: 0.1, push: {body: trunk, force_N: [0, -100, 0]}}
  - {at_s: 8.0, for_s: 0.1, push: {body: trunk, force_N: [-80, 0, 0]}}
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
  # issue 9's must-show: the stance feet at rest through the recoveries, chatter under 1 % of
  # the 6000 ticks
  stance_slip_max_m: {max: 0.01}
  torque_chatter_ticks: {max: 60}
