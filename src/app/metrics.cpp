#include "quadarm/app/metrics.h"

#include <algorithm>
#include <cmath>

namespace quadarm::app {

const std::vector<MetricInfo>& metricCatalogue() {
  static const std::vector<MetricInfo> catalogue = {
      {"scenario", false, "scenario name"},
      {"controller", false, "controller type"},
      {"seed", false, "the --seed of the run"},
      {"fell", true, "the trunk or the arm touched the terrain, or the trunk dropped too low"},
      {"fall_reason", false, "what made the run count as a fall (empty if it did not)"},
      {"sim_time_s", false, "simulated time reached (s)"},
      {"wall_time_s", false, "wall-clock time of the run loop (s)"},
      {"realtime_factor", false, "sim_time_s / wall_time_s"},
      {"control_ticks", false, "controller ticks run"},
      {"tick_us_median", false, "median controller compute time per tick (us)"},
      {"tick_us_p99", false, "99th percentile controller compute time per tick (us)"},
      {"tick_us_max", false, "maximum controller compute time per tick (us)"},
      {"torque_clipped_ticks", false, "control ticks in which a joint torque hit its limit"},
      {"nonfinite_state_ticks", false, "ticks whose state had NaN/inf (safe command sent)"},
      {"qp_fallback_ticks", false, "ticks where the QP failed and the fallback acted"},
      {"base_z_min_m", false, "lowest trunk-origin height above the terrain below it (m)"},
      {"base_drift_xy_m", false, "largest horizontal distance of the trunk from its start (m)"},
      {"base_tilt_max_rad", false, "largest trunk tilt from upright (rad)"},
      {"ee_pos_err_max_m", false, "largest end-effector position error (m)"},
      {"ee_pos_err_rms_m", false, "RMS end-effector position error (m)"},
      {"ee_ori_err_max_rad", false, "largest end-effector orientation error (rad)"},
      {"base_pos_err_max_m", false,
       "largest base position error, target inside fixed-base reach (m)"},
      {"base_ori_err_max_rad", false, "largest base orientation error, target inside reach (rad)"},
      {"ee_target_reachable_fraction", false,
       "share of ticks with the target inside fixed-base reach"},
      {"base_shift_toward_target_m", false, "base displacement toward a target beyond reach (m)"},
      {"ee_min_z_m", false, "lowest end-effector height (m)"},
      {"foot_slip_max_m", false, "largest horizontal sliding of a foot on the ground (m)"},
      {"tick_cpu_us_median", false, "median controller time per tick, thread CPU time (us)"},
      {"tick_cpu_us_p99", false, "99th percentile controller thread CPU time per tick (us)"},
      {"tick_cpu_us_p999", false, "99.9th percentile controller thread CPU time per tick (us)"},
      {"tick_cpu_us_max", false, "maximum controller thread CPU time per tick (us)"},
      {"tick_cpu_us_max_at_s", false, "when the slowest tick ran (s of simulated time)"},
      {"torque_saturated_ticks", false,
       "ticks where the controller's eq. (11) torque exceeded a motor limit before any clamp"},
      {"friction_violation_ticks", false,
       "ticks where a commanded stance force left the controller's friction pyramid or bounds"},
      {"self_collision_ticks", false,
       "control periods in which the arm touched the trunk or a leg"},
      {"self_collision_first", false, "the first such contact: which geoms, when (empty: none)"},
      {"joint_speed_over_limit_ticks", false,
       "ticks with a joint over 105 % of its speed limit (outside push windows)"},
      {"joint_speed_over_limit_push_ticks", false, "the same within 0.5 s after a push starts"},
      {"joint_speed_max_frac", false, "largest |qd| / qd_max of any joint"},
      {"joint_pos_over_limit_ticks", false,
       "ticks with a joint beyond its range (outside push windows)"},
      {"joint_pos_over_limit_push_ticks", false, "the same within 0.5 s after a push starts"},
      {"torque_chatter_ticks", false,
       "ticks where a joint's torque changed by > 10 % of its limit, no contact change"},
      {"torque_step_max_frac", false, "largest tick-to-tick torque change / limit"},
      {"foot_slip_path_m", false,
       "largest sliding path length of one foot while touching the ground (m)"},
      {"slack_max_physics", false, "largest slack norm of the physics level (scaled rows)"},
      {"slack_max_contacts", false, "largest residual of the no-contact-motion level (m/s^2)"},
      {"slack_max_joint_limits", false, "largest slack norm of the joint-limit level (scaled)"},
      {"slack_max_safe_set", false, "largest slack norm of the base safe-set level"},
      {"slack_max_end_effector", false, "largest slack norm of the end-effector level"},
      {"slack_max_base_pose", false, "largest slack norm of the base-pose level"},
      {"slack_max_regularisation", false, "largest slack norm of the regularisation level"},
      {"ee_cmd_refused_max_m", false,
       "largest integral of |v_cmd - v_ref| over one operator command, linear (m)"},
      {"ee_cmd_refused_max_rad", false, "the same for the angular part (rad)"},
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

}  // namespace quadarm::app
