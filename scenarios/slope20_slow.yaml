# Issue 11: slope20 at a third of its speed, 0.1 m/s, the hand held in the heading frame. Steps
# of 5 cm: each foot's own chord needs two of them (TrotConfig::foot_slope_min_step_m), and
# before the chord was carried over short steps a hind foot on the ramp's foot kept the flat's
# cone and pushed 20 deg forward where the ramp allows 7: this file's stance slip was 4.5 cm
# (with the hand circling as in slope20, 4.9 cm, and the robot slid back down the ramp four
# times). The suite and the demo run it whole (62 s of simulation, about 5 s of wall time).
format_version: 1
name: slope20_slow
description: Blind trot up and down the 20 degree slope at 0.1 m/s, hand held
scene: slope20
duration_s: 62.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - {at_s: 0.5, arm_target: heading}
  - {at_s: 1.0, for_s: 60.0, base_velocity: {vx_m_s: 0.1}}
expect:
  fell: false
  leg_terrain_contact_ticks: {max: 0}
  planned_fall_ticks: {max: 0}
  progress_x_m: {min: 5.2}
  climb_z_m: {min: 0.35}
  stance_slip_max_m: {max: 0.02}
  qp_fallback_ticks: {max: 0}
  friction_violation_ticks: {max: 0}
  torque_saturated_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
