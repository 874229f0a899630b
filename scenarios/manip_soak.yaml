# Soak (issue 8): 600 s of a nervous operator in manipulation mode. Seeded random EE twists of
# up to 0.15 m/s and 0.5 rad/s, each held 0.3-2 s (a fifth of them zero: the operator lets go),
# with pushes every 3-8 s, 0.1 s long: 25 N on the hand in any direction or 100 N on the trunk
# in any horizontal direction. `--seed N` gives another operator; the suite runs 20 s of it.
format_version: 1
name: manip_soak
description: 600 s of seeded random EE teleoperation with pushes on the hand and the trunk
scene: flat
duration_s: 600.0
initial: {mode: manipulation}
controller: {type: wbc}
timeline:
  - at_s: 0.5
    for_s: 599.5
    random_teleop:
      seed: 1
      max_linear_m_s: 0.15
      max_angular_rad_s: 0.5
      hold_s: [0.3, 2.0]
      push_force_N: 25.0
      push_trunk_force_N: 100.0
      push_s: 0.1
      push_every_s: [3.0, 8.0]
expect:
  fell: false
  # A hard tick whose infeasible level runs out of the HQP's iteration budget is held by the
  # fallback (the last good solution) and counted here; it must stay rare.
  qp_fallback_ticks: {max: 200}
  nonfinite_state_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
  torque_chatter_ticks: {max: 0}
