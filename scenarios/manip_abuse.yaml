# Abuse (issue 8): 120 s of random EE twists at the scenario format's own limits (2 m/s, 5 rad/s),
# changing every 0.1-1 s, with pushes. The arm can follow about a tenth of that: the reference
# governor must refuse most of it (ee_cmd_refused_max_m says how much) and the robot must keep
# every physical limit. `--seed N` gives another operator; the suite runs 20 s of it.
format_version: 1
name: manip_abuse
description: 120 s of random EE twists at 2 m/s and 5 rad/s with pushes; the governor refuses
scene: flat
duration_s: 120.0
initial: {mode: manipulation}
controller: {type: wbc}
timeline:
  - at_s: 0.5
    for_s: 119.5
    random_teleop:
      seed: 7
      max_linear_m_s: 2.0
      max_angular_rad_s: 5.0
      hold_s: [0.1, 1.0]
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
  ee_cmd_refused_max_m: {min: 0.1}   # most of the command is refused, and it says so
