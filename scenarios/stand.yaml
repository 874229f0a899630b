# Stand still for 10 s on flat ground under the baseline stand controller (joint PD to the stand
# keyframe plus gravity feed-forward). The smallest end-to-end check of model, scene and loop.
format_version: 1
name: stand
description: Stand 10 s on flat ground (baseline joint PD + gravity feed-forward)
scene: flat
duration_s: 10.0
physics_rate_hz: 1000
control_rate_hz: 500
controller:
  type: stand_pd
expect:
  fell: false
  sim_time_s: {min: 9.999}
  base_z_min_m: {min: 0.38}
  base_drift_xy_m: {max: 0.02}
  torque_clipped_ticks: {max: 0}
  nonfinite_state_ticks: {max: 0}
  joint_pos_over_limit_ticks: {max: 0}
  joint_speed_over_limit_ticks: {max: 0}
  self_collision_ticks: {max: 0}
  torque_chatter_ticks: {max: 0}
  foot_slip_path_m: {max: 0.005}
