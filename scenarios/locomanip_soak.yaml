# Loco-manipulation soak (issue 10): 600 s of a nervous operator in every mode. Every 3-12 s the
# mode changes (stand, manipulation, loco-manipulation; with each loco-manipulation an arm
# target: joints, world or heading); throughout, seeded random hand twists (0.08 m/s, 0.25 rad/s)
# and base velocities (vx -0.2..0.3 m/s, vy and yaw rate within 0.2 m/s and 0.4 rad/s), each
# held 0.3-2 s with stops and let-gos, and 80 N x 0.1 s pushes on the trunk or 10 N on the hand
# every 4-10 s. `--seed N` gives another operator; the suite runs 20 s of it.
format_version: 1
name: locomanip_soak
description: 600 s of seeded random input in all modes, with mode switches and pushes
scene: flat
duration_s: 600.0
initial: {mode: manipulation}
controller: {type: wbc}
timeline:
  - at_s: 0.5
    for_s: 599.5
    random_teleop:
      seed: 1
      max_linear_m_s: 0.08
      max_angular_rad_s: 0.25
      hold_s: [0.3, 2.0]
      base_vx_m_s: [-0.2, 0.3]
      base_vy_max_m_s: 0.2
      base_yaw_rate_max_rad_s: 0.4
      push_force_N: 10.0
      push_trunk_force_N: 80.0
      push_s: 0.1
      push_every_s: [4.0, 10.0]
      mode_every_s: [3.0, 12.0]
expect:
  fell: false
  leg_terrain_contact_ticks: {max: 0}
  # Planned falls: none in 600 s at this seed (11 before the swings down peaked early), 0-8 in
  # 120 s at seeds 41-44 (docs/wbc.md, "Swings that peak early"): a guard.
  planned_fall_ticks: {max: 20}
  qp_fallback_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
  torque_clipped_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
