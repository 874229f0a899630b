# Issue 11: blind trot up the 20 degree ramp (friction 0.5), across the 1.5 m top, down the far
# ramp and onto the flat beyond, at 0.3 m/s, while the hand draws circles of radius 0.05 m in the
# heading frame's y-z plane, 10 s a turn (the twist held piecewise constant every 0.25 s: a
# 40-gon), as in trot_ee_moving. The controller block is the flat scenarios' own (the trot's
# friction coefficient 0.45, under the scene's 0.5). docs/wbc.md, "Blind terrain", has what it
# takes and what still falls short (the way down at 0.4 m/s; torque flips at the top edges; the
# hand's tracking on the ramps). The chatter bound is a regression guard at about 1.5 times
# today's 235 ticks (1.8 % of the run, above the 1 % the flat trot meets), not a claim of smooth
# torques.
format_version: 1
name: slope20
description: Blind trot up and down the 20 degree slope at friction 0.5, hand circling
scene: slope20
duration_s: 26.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - {at_s: 0.5, arm_target: heading}
  - {at_s: 1.0, for_s: 24.0, base_velocity: {vx_m_s: 0.3}}
  - {at_s: 2.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.00246, 0.03132]}}
  - {at_s: 2.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.00733, 0.03055]}}
  - {at_s: 2.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.01202, 0.02902]}}
  - {at_s: 2.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.01641, 0.02679]}}
  - {at_s: 3.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02040, 0.02389]}}
  - {at_s: 3.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02389, 0.02040]}}
  - {at_s: 3.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02679, 0.01641]}}
  - {at_s: 3.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02902, 0.01202]}}
  - {at_s: 4.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.03055, 0.00733]}}
  - {at_s: 4.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.03132, 0.00246]}}
  - {at_s: 4.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.03132, -0.00246]}}
  - {at_s: 4.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.03055, -0.00733]}}
  - {at_s: 5.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02902, -0.01202]}}
  - {at_s: 5.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02679, -0.01641]}}
  - {at_s: 5.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02389, -0.02040]}}
  - {at_s: 5.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02040, -0.02389]}}
  - {at_s: 6.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.01641, -0.02679]}}
  - {at_s: 6.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.01202, -0.02902]}}
  - {at_s: 6.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.00733, -0.03055]}}
  - {at_s: 6.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.00246, -0.03132]}}
  - {at_s: 7.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.00246, -0.03132]}}
  - {at_s: 7.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.00733, -0.03055]}}
  - {at_s: 7.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.01202, -0.02902]}}
  - {at_s: 7.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.01641, -0.02679]}}
  - {at_s: 8.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02040, -0.02389]}}
  - {at_s: 8.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02389, -0.02040]}}
  - {at_s: 8.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02679, -0.01641]}}
  - {at_s: 8.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02902, -0.01202]}}
  - {at_s: 9.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.03055, -0.00733]}}
  - {at_s: 9.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.03132, -0.00246]}}
  - {at_s: 9.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.03132, 0.00246]}}
  - {at_s: 9.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.03055, 0.00733]}}
  - {at_s: 10.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02902, 0.01202]}}
  - {at_s: 10.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02679, 0.01641]}}
  - {at_s: 10.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02389, 0.02040]}}
  - {at_s: 10.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02040, 0.02389]}}
  - {at_s: 11.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.01641, 0.02679]}}
  - {at_s: 11.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.01202, 0.02902]}}
  - {at_s: 11.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.00733, 0.03055]}}
  - {at_s: 11.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.00246, 0.03132]}}
  - {at_s: 12.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.00246, 0.03132]}}
  - {at_s: 12.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.00733, 0.03055]}}
  - {at_s: 12.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.01202, 0.02902]}}
  - {at_s: 12.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.01641, 0.02679]}}
  - {at_s: 13.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02040, 0.02389]}}
  - {at_s: 13.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02389, 0.02040]}}
  - {at_s: 13.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02679, 0.01641]}}
  - {at_s: 13.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02902, 0.01202]}}
  - {at_s: 14.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.03055, 0.00733]}}
  - {at_s: 14.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.03132, 0.00246]}}
  - {at_s: 14.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.03132, -0.00246]}}
  - {at_s: 14.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.03055, -0.00733]}}
  - {at_s: 15.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02902, -0.01202]}}
  - {at_s: 15.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02679, -0.01641]}}
  - {at_s: 15.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02389, -0.02040]}}
  - {at_s: 15.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.02040, -0.02389]}}
  - {at_s: 16.00, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.01641, -0.02679]}}
  - {at_s: 16.25, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.01202, -0.02902]}}
  - {at_s: 16.50, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.00733, -0.03055]}}
  - {at_s: 16.75, for_s: 0.25, ee_twist: {linear_m_s: [0, -0.00246, -0.03132]}}
  - {at_s: 17.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.00246, -0.03132]}}
  - {at_s: 17.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.00733, -0.03055]}}
  - {at_s: 17.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.01202, -0.02902]}}
  - {at_s: 17.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.01641, -0.02679]}}
  - {at_s: 18.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02040, -0.02389]}}
  - {at_s: 18.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02389, -0.02040]}}
  - {at_s: 18.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02679, -0.01641]}}
  - {at_s: 18.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02902, -0.01202]}}
  - {at_s: 19.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.03055, -0.00733]}}
  - {at_s: 19.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.03132, -0.00246]}}
  - {at_s: 19.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.03132, 0.00246]}}
  - {at_s: 19.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.03055, 0.00733]}}
  - {at_s: 20.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02902, 0.01202]}}
  - {at_s: 20.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02679, 0.01641]}}
  - {at_s: 20.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02389, 0.02040]}}
  - {at_s: 20.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.02040, 0.02389]}}
  - {at_s: 21.00, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.01641, 0.02679]}}
  - {at_s: 21.25, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.01202, 0.02902]}}
  - {at_s: 21.50, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.00733, 0.03055]}}
  - {at_s: 21.75, for_s: 0.25, ee_twist: {linear_m_s: [0, 0.00246, 0.03132]}}
expect:
  fell: false
  leg_terrain_contact_ticks: {max: 0}
  # The support the controller planned away: 11 ticks (81 before the swings down the ramp peaked
  # early, docs/wbc.md "Blind terrain"). A guard that the mid-swing apex fails.
  planned_fall_ticks: {max: 25}
  progress_x_m: {min: 5.2}
  climb_z_m: {min: 0.35}
  stance_slip_max_m: {max: 0.02}
  torque_chatter_ticks: {max: 350}
  qp_fallback_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
