#include "quadarm/plan/swing_trajectory.h"

#include <algorithm>
#include <cmath>

#include "param_check.h"

namespace quadarm::plan {

Blend quinticBlend(double phi) {
  const double u = std::clamp(phi, 0.0, 1.0);
  const double v = 1.0 - u;
  // s = 10u^3 - 15u^4 + 6u^5, s' = 30u^2 (1-u)^2, s'' = 60u (1-u)(1-2u)
  return Blend{u * u * u * (10.0 - 15.0 * u + 6.0 * u * u), 30.0 * u * u * v * v,
               60.0 * u * v * (1.0 - 2.0 * u)};
}

SwingTrajectory::SwingTrajectory(const SwingParams& params) : params_(params) {
  detail::requireNonNegative("SwingParams.swing_height_m", params.swing_height_m);
  detail::requireNonNegative("SwingParams.touchdown_depth_m", params.touchdown_depth_m);
  const double e = params.horizontal_end_phase;
  if (!(e > 0.0 && e <= 1.0)) {
    detail::failParam("SwingParams.horizontal_end_phase", "a finite value in (0, 1]", e);
  }
}

bool SwingTrajectory::start(const Eigen::Vector3d& liftoff_m, const Eigen::Vector3d& foothold_m,
                            double duration_s) {
  if (!liftoff_m.allFinite() || !foothold_m.allFinite() || !std::isfinite(duration_s) ||
      duration_s <= 0.0) {
    return false;
  }
  liftoff_ = liftoff_m;
  foothold_ = foothold_m;
  duration_s_ = duration_s;
  apex_z_ = std::max(liftoff_m.z(), foothold_m.z()) + params_.swing_height_m;
  end_z_ = foothold_m.z() - params_.touchdown_depth_m;
  return true;
}

SwingSample SwingTrajectory::sample(double phi) const {
  const double T = duration_s_;
  SwingSample out;
  // Horizontally over u = phi / e: du/dt = 1 / (e T).
  const double Th = params_.horizontal_end_phase * T;
  const Blend h = quinticBlend(phi / params_.horizontal_end_phase);
  const Eigen::Vector2d delta = foothold_.head<2>() - liftoff_.head<2>();
  out.pos_m.head<2>() = liftoff_.head<2>() + delta * h.s;
  out.vel_m_s.head<2>() = delta * (h.ds / Th);
  out.acc_m_s2.head<2>() = delta * (h.dds / (Th * Th));

  // Each half runs the blend over u = 2 phi (rise) or 2 phi - 1 (descent): du/dt = 2 / T.
  const bool rising = phi < 0.5;
  const double z0 = rising ? liftoff_.z() : apex_z_;
  const double z1 = rising ? apex_z_ : end_z_;
  const Blend v = quinticBlend(rising ? 2.0 * phi : 2.0 * phi - 1.0);
  const double rate = 2.0 / T;
  out.pos_m.z() = z0 + (z1 - z0) * v.s;
  out.vel_m_s.z() = (z1 - z0) * v.ds * rate;
  out.acc_m_s2.z() = (z1 - z0) * v.dds * rate * rate;
  return out;
}

}  // namespace quadarm::plan
