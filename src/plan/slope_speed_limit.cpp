#include "quadarm/plan/slope_speed_limit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "param_check.h"

namespace quadarm::plan {

using detail::failParam;
using detail::requireNonNegative;
using detail::requirePositive;

SlopeSpeedLimit::SlopeSpeedLimit(const SlopeSpeedLimitParams& params) : params_(params) {
  requirePositive("SlopeSpeedLimitParams.mu", params.mu);
  if (params.mu > 2.0) failParam("SlopeSpeedLimitParams.mu", "a value <= 2", params.mu);
  requirePositive("SlopeSpeedLimitParams.com_height_m", params.com_height_m);
  requirePositive("SlopeSpeedLimitParams.step_duration_s", params.step_duration_s);
  requirePositive("SlopeSpeedLimitParams.allowance", params.allowance);
  requirePositive("SlopeSpeedLimitParams.speed_min_m_s", params.speed_min_m_s);
  requirePositive("SlopeSpeedLimitParams.memory_m", params.memory_m);
  requireNonNegative("SlopeSpeedLimitParams.level_rad", params.level_rad);
  reset();
}

void SlopeSpeedLimit::reset() {
  remembered_rad_ = 0.0;
  level_walked_m_ = 0.0;
  limit_m_s_ = std::numeric_limits<double>::infinity();
}

double SlopeSpeedLimit::limitOnSlope_m_s(double slope_rad) const {
  const double lean_rad = std::atan(params_.mu) - slope_rad;
  const double brake_m_s =
      2.0 * params_.com_height_m * std::tan(std::max(0.0, lean_rad)) / params_.step_duration_s;
  return std::max(params_.speed_min_m_s, params_.allowance * brake_m_s);
}

void SlopeSpeedLimit::update(const Eigen::Vector2d& gradient, double speed_m_s, double dt_s) {
  if (!gradient.allFinite() || !std::isfinite(speed_m_s) || !std::isfinite(dt_s)) return;
  const double slope_rad = std::atan(gradient.norm());
  if (slope_rad > params_.level_rad) {
    // On a slope: the steepest so far is remembered, and the level walk starts again after it.
    remembered_rad_ = std::max(remembered_rad_, slope_rad);
    level_walked_m_ = 0.0;
  } else if (remembered_rad_ > 0.0) {
    level_walked_m_ += std::abs(speed_m_s) * std::max(0.0, dt_s);
    if (level_walked_m_ >= params_.memory_m) reset();
  }
  if (remembered_rad_ > 0.0) limit_m_s_ = limitOnSlope_m_s(remembered_rad_);
}

}  // namespace quadarm::plan
