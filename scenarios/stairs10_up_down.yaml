# Issue 11: blind trot up the four 10 cm steps (30 cm treads, friction 0.6) onto the 0.5 m
# landing, across it and down the four steps on its far side, onto the floor beyond (the base
# past x = 5.2 m: the last riser is at 4.9), at 0.2 m/s, the hand held in the heading frame. The
# controller block is the flat scenarios' own. The toes meet the risers (riser hits restart the
# swings over them), and from the first one on the ground counts as stepped: higher swings,
# level treads, swings aimed below the tread going down (docs/wbc.md, "Blind terrain",
# "Stairs"); those swings track relative to the trunk's planned motion (docs/wbc.md, "Swings
# relative to the trunk"). The slip and chatter bounds are regression guards at about 1.6-1.9
# times today's (0.042 m, 273 ticks: 1.6 % of the run; before the trunk-relative swings 749),
# not claims of quality: feet that land on a tread's edge slide off it, and the touchdowns on
# the treads still step the torques.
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
  stance_slip_max_m: {max: 0.08}
  torque_chatter_ticks: {max: 450}
  # Shins on the treads' noses going down (1505 periods, docs/wbc.md "Stairs"): a guard, not a goal.
  leg_terrain_contact_ticks: {max: 1800}
  # Planned falls going down (121 ticks, docs/wbc.md "Stairs"): a guard, not a goal.
  planned_fall_ticks: {max: 200}
