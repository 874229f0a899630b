#include "quadarm/app/metrics.h"

#include <algorithm>
#include <cmath>
#include <ctime>

namespace quadarm::app {

const std::vector<MetricInfo>& metricCatalogue() {
  static const std::vector<MetricInfo> catalogue = {
      {"scenario", MetricType::Text, "scenario name"},
      {"controller", MetricType::Text, "controller type"},
      {"seed", MetricType::Number, "the --seed of the run"},
      {"fell", MetricType::Boolean,
       "the trunk or the arm touched the terrain, or the trunk dropped too low"},
      {"fall_reason", MetricType::Text, "what made the run count as a fall (empty if it did not)"},
      {"sim_time_s", MetricType::Number, "simulated time reached (s)"},
      {"wall_time_s", MetricType::Number, "wall-clock time of the run loop (s)"},
      {"realtime_factor", MetricType::Number, "sim_time_s / wall_time_s"},
      {"control_ticks", MetricType::Number, "controller ticks run"},
      {"tick_us_median", MetricType::Number, "median controller compute time per tick (us)"},
      {"tick_us_p99", MetricType::Number, "99th percentile controller compute time per tick (us)"},
      {"tick_us_max", MetricType::Number, "maximum controller compute time per tick (us)"},
      {"torque_clipped_ticks", MetricType::Number,
       "control ticks in which a joint torque hit its limit"},
      {"nonfinite_state_ticks", MetricType::Number,
       "ticks whose state had NaN/inf (safe command sent)"},
      {"qp_fallback_ticks", MetricType::Number, "ticks where the QP failed and the fallback acted"},
      {"qp_partial_ticks", MetricType::Number,
       "ticks where the solve stopped early below the limit levels and its point was used"},
      {"mode_switches", MetricType::Number,
       "switches between the manipulation and the trotting stacks (wbc/mode_supervisor.h)"},
      {"mode_events_refused", MetricType::Number,
       "mode events the supervisor could not take (a homing that timed out)"},
      {"base_z_min_m", MetricType::Number,
       "lowest trunk-origin height above the terrain below it (m)"},
      {"base_drift_xy_m", MetricType::Number,
       "largest horizontal distance of the trunk from its start (m)"},
      {"base_tilt_max_rad", MetricType::Number, "largest trunk tilt from upright (rad)"},
      {"ee_pos_err_max_m", MetricType::Number, "largest end-effector position error (m)"},
      {"ee_pos_err_rms_m", MetricType::Number, "RMS end-effector position error (m)"},
      {"ee_ori_err_max_rad", MetricType::Number, "largest end-effector orientation error (rad)"},
      {"base_pos_err_max_m", MetricType::Number,
       "largest base position error, target inside fixed-base reach (m)"},
      {"base_ori_err_max_rad", MetricType::Number,
       "largest base orientation error, target inside reach (rad)"},
      {"ee_target_reachable_fraction", MetricType::Number,
       "share of ticks with the target inside fixed-base reach"},
      {"base_shift_toward_target_m", MetricType::Number,
       "base displacement toward a target beyond reach (m)"},
      {"ee_min_z_m", MetricType::Number, "lowest end-effector height (m)"},
      {"foot_slip_max_m", MetricType::Number,
       "largest horizontal sliding of a foot on the ground (m)"},
      {"tick_cpu_us_median", MetricType::Number,
       "median controller time per tick, thread CPU time (us)"},
      {"tick_cpu_us_p99", MetricType::Number,
       "99th percentile controller thread CPU time per tick (us)"},
      {"tick_cpu_us_p999", MetricType::Number,
       "99.9th percentile controller thread CPU time per tick (us)"},
      {"tick_cpu_us_max", MetricType::Number, "maximum controller thread CPU time per tick (us)"},
      {"tick_cpu_us_max_at_s", MetricType::Number,
       "when the slowest tick ran (s of simulated time)"},
      {"hqp_iterations_at_slowest_tick", MetricType::Number,
       "active-set iterations the HQP spent on the slowest tick"},
      {"hqp_iterations_max", MetricType::Number,
       "most active-set iterations the HQP spent on one tick (its budget bounds it)"},
      {"hqp_iterations_max_at_s", MetricType::Number,
       "when the HQP's busiest tick ran (s of simulated time)"},
      {"torque_saturated_ticks", MetricType::Number,
       "ticks where the controller's eq. (11) torque exceeded a motor limit before any clamp"},
      {"friction_violation_ticks", MetricType::Number,
       "ticks where a commanded stance force left the controller's friction polygon or bounds"},
      {"torque_step_bound_ticks", MetricType::Number,
       "ticks where the controller's torque slew-rate bound held a joint's torque step"},
      {"self_collision_ticks", MetricType::Number,
       "control periods in which the arm touched the trunk or a leg"},
      {"self_collision_first", MetricType::Text,
       "the first such contact: which geoms, when (empty: none)"},
      {"leg_terrain_contact_ticks", MetricType::Number,
       "control periods in which a leg touched the terrain other than by its foot (a shin on a "
       "tread's nose)"},
      {"leg_terrain_contact_first", MetricType::Text,
       "the first such contact: which geom, when, where (empty: none)"},
      {"joint_speed_over_limit_ticks", MetricType::Number,
       "ticks with a joint over 105 % of its speed limit (outside push windows)"},
      {"joint_speed_over_limit_push_ticks", MetricType::Number,
       "the same within 0.5 s after a push starts"},
      {"joint_speed_max_frac", MetricType::Number, "largest |qd| / qd_max of any joint"},
      {"joint_pos_over_limit_ticks", MetricType::Number,
       "ticks with a joint beyond its range (outside push windows)"},
      {"joint_pos_over_limit_push_ticks", MetricType::Number,
       "the same within 0.5 s after a push starts"},
      {"torque_chatter_ticks", MetricType::Number,
       "ticks where a joint's torque changed by > 10 % of its limit, no contact change (a "
       "trotting stack: > 15 %, every tick)"},
      {"torque_step_max_frac", MetricType::Number, "largest tick-to-tick torque change / limit"},
      {"foot_slip_path_m", MetricType::Number,
       "largest sliding path length of one foot while touching the ground (m)"},
      {"slack_max_physics", MetricType::Number,
       "largest slack norm of the physics level (scaled rows)"},
      {"slack_max_contacts", MetricType::Number,
       "largest residual of the no-contact-motion level (m/s^2)"},
      {"slack_max_joint_limits", MetricType::Number,
       "largest slack norm of the joint-limit level (scaled)"},
      {"slack_max_safe_set", MetricType::Number, "largest slack norm of the base safe-set level"},
      {"slack_max_end_effector", MetricType::Number,
       "largest slack norm of the end-effector level"},
      {"slack_max_base_pose", MetricType::Number, "largest slack norm of the base-pose level"},
      {"slack_max_regularisation", MetricType::Number,
       "largest slack norm of the regularisation level"},
      {"ee_cmd_refused_max_m", MetricType::Number,
       "largest integral of |v_cmd - v_ref| over one operator command, linear (m)"},
      {"ee_cmd_refused_max_rad", MetricType::Number, "the same for the angular part (rad)"},
      // Trotting (issue 9, LocoMetrics): present only when the controller ran a trotting stack.
      {"base_travel_m", MetricType::Number, "horizontal path length of the trunk origin (m)"},
      {"vel_track_err_mean_m_s", MetricType::Number,
       "mean |v_cmd - v| in steady state, v the base's heading-frame velocity averaged over a gait "
       "period (m/s)"},
      {"vel_track_err_max_m_s", MetricType::Number, "the largest such error in steady state (m/s)"},
      {"yaw_rate_track_err_mean_rad_s", MetricType::Number,
       "mean |yaw rate cmd - yaw rate| in steady state, averaged over a gait period (rad/s)"},
      {"yaw_rate_track_err_max_rad_s", MetricType::Number,
       "the largest such error in steady state (rad/s)"},
      {"steady_state_ticks", MetricType::Number,
       "ticks the tracking errors are over: trotting, settled after a command change"},
      {"stance_slip_max_m", MetricType::Number,
       "largest sliding path of one foot within one stance phase of the schedule (m)"},
      {"touchdown_timing_err_max_s", MetricType::Number,
       "largest time between a scheduled touchdown and the nearest physical one (s)"},
      {"scheduled_touchdown_count", MetricType::Number, "scheduled touchdowns timed"},
      {"early_touchdown_count", MetricType::Number,
       "scheduled touchdowns the foot reached early by more than the contact ramp"},
      {"late_touchdown_count", MetricType::Number,
       "scheduled touchdowns the foot reached late by more than the contact ramp"},
      {"missed_touchdown_count", MetricType::Number,
       "scheduled touchdowns with no physical touchdown within half a swing"},
      {"progress_x_m", MetricType::Number, "the base's furthest x beyond its start (m)"},
      {"climb_z_m", MetricType::Number, "the base's largest height gain over its start (m)"},
      {"terrain_normal_err_max_rad", MetricType::Number,
       "largest angle between a stance foot's estimated and true ground normals (rad)"},
      {"sensed_early_touchdowns", MetricType::Number,
       "swings the contact sensors ended early (a touchdown in the swing's second half)"},
      {"extended_swings", MetricType::Number,
       "swings extended down past their scheduled touchdown (no contact sensed there)"},
      {"riser_hits", MetricType::Number,
       "restarts of a swing over a riser (a contact sensed in the swing's first half)"},
      {"planned_fall_ticks", MetricType::Number,
       "trotting-stack ticks whose planned normal forces summed under 0.3 of the weight"},
      {"ee_pos_dev_max_m", MetricType::Number,
       "largest distance of the simulated hand from its world target while walking (m)"},
      {"ee_pos_dev_rms_m", MetricType::Number,
       "RMS distance of the simulated hand from its world target while walking (m)"},
      {"ee_pos_dev_ticks", MetricType::Number,
       "ticks those are over: a world/heading arm target, gait not Standing"},
      {"ee_pos_dev_all_max_m", MetricType::Number,
       "largest distance of the simulated hand from its world target, standing included (m)"},
  };
  return catalogue;
}

const MetricInfo* findMetric(const std::string& key) {
  for (const MetricInfo& info : metricCatalogue()) {
    if (key == info.key) return &info;
  }
  return nullptr;
}

Percentiles percentiles(std::vector<double> samples) {
  Percentiles p;
  if (samples.empty()) return p;
  std::sort(samples.begin(), samples.end());
  const auto at = [&](double fraction) {
    const std::size_t i = static_cast<std::size_t>(std::ceil(fraction * samples.size())) - 1;
    return samples[std::min(i, samples.size() - 1)];
  };
  p.median = at(0.5);
  p.p99 = at(0.99);
  p.p999 = at(0.999);
  p.max = samples.back();
  return p;
}

double threadCpuTime_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

}  // namespace quadarm::app
