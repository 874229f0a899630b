#include "quadarm/app/metrics.h"

#include <algorithm>
#include <cmath>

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
  p.max = samples.back();
  return p;
}

}  // namespace quadarm::app
