# Trotting soak (issue 9): 600 s of a nervous operator in loco mode. Seeded random base velocity
# commands within the speeds of trot_flat (vx -0.3..0.5 m/s, vy within 0.3 m/s, yaw rate within
# 0.6 rad/s), each held 0.3-2 s, a quarter of them stops, with 100 N x 0.1 s pushes on the trunk
# from any horizontal direction every 4-10 s. `--seed N` gives another operator; the suite runs
# 20 s of it.
format_version: 1
name: trot_soak
description: 600 s of seeded random base velocity commands with stops, starts and pushes
scene: flat
duration_s: 600.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - at_s: 0.5
    for_s: 599.5
    random_teleop:
      seed: 1
      max_linear_m_s: 0.0
      max_angular_rad_s: 0.0
      hold_s: [0.3, 2.0]
      base_vx_m_s: [-0.3, 0.5]
      base_vy_max_m_s: 0.3
      base_yaw_rate_max_rad_s: 0.6
      push_trunk_force_N: 100.0
      push_s: 0.1
      push_every_s: [4.0, 10.0]
expect:
  fell: false
  leg_terrain_contact_ticks: {max: 0}
  # Planned falls (31 ticks in 600 s, docs/metrics.md): a guard.
  planned_fall_ticks: {max: 50}
  qp_fallback_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
  torque_clipped_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
  # issue 9's must-show: the stance feet at rest, chatter under 1 % of the 300000 ticks (the
  # suite's 20 s runs keep the same bound)
  stance_slip_max_m: {max: 0.01}
  torque_chatter_ticks: {max: 3000}
