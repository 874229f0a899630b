# Issue 11 (not passing yet): blind trot up the four 10 cm steps (30 cm treads, friction 0.6) onto
# the 0.5 m landing and down the four steps on its far side, at 0.2 m/s, the hand held in the
# heading frame. The controller block is the flat scenarios' own. Kept out of scenarios/ (which
# the demo and the suite run whole) until it passes; docs/wbc.md, "Blind terrain", "Stairs", has
# its state (today: falls on the first steps, climb_z_m 0.14).
format_version: 1
name: stairs10_up_down
description: Blind trot up four 10 cm steps, across the landing and down four, hand held
scene: stairs10
duration_s: 34.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - {at_s: 0.5, arm_target: heading}
  - {at_s: 1.0, for_s: 32.0, base_velocity: {vx_m_s: 0.2}}
expect:
  fell: false
  climb_z_m: {min: 0.48}
  progress_x_m: {min: 5.2}
  qp_fallback_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
