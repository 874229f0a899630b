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
  SwingShape shape;
  shape.swing_height_m = params_.swing_height_m;
  return start(liftoff_m, foothold_m, duration_s, shape);
}

bool SwingTrajectory::start(const Eigen::Vector3d& liftoff_m, const Eigen::Vector3d& foothold_m,
                            double duration_s, const SwingShape& shape) {
  const bool retreat = shape.retreat_m.squaredNorm() > 0.0;
  const bool phase_ok =
      retreat ? shape.retreat_phase > 0.0 && shape.retreat_phase < params_.horizontal_end_phase
              : shape.retreat_phase == 0.0;
  if (!liftoff_m.allFinite() || !foothold_m.allFinite() || !std::isfinite(duration_s) ||
      duration_s <= 0.0 || !std::isfinite(shape.swing_height_m) || shape.swing_height_m < 0.0 ||
      !shape.retreat_m.allFinite() || !phase_ok ||
      !(shape.apex_phase_min >= 0.1 && shape.apex_phase_min <= 0.5)) {
    return false;
  }
  liftoff_ = liftoff_m;
  foothold_ = foothold_m;
  via_ = liftoff_m.head<2>() + shape.retreat_m;
  retreat_phase_ = retreat ? shape.retreat_phase : 0.0;
  duration_s_ = duration_s;
  apex_z_ = std::max(liftoff_m.z(), foothold_m.z()) + shape.swing_height_m;
  end_z_ = foothold_m.z() - params_.touchdown_depth_m;
  // Equal peak vertical speeds on the rise and the descent (header comment), never past
  // mid-swing: a later apex would lift a foot stepping up more slowly toward the riser's edge.
  const double rise_m = apex_z_ - liftoff_m.z();
  const double descent_m = apex_z_ - end_z_;
  apex_phase_ = rise_m + descent_m > 0.0
                    ? std::clamp(rise_m / (rise_m + descent_m), shape.apex_phase_min, 0.5)
                    : 0.5;
  return true;
}

SwingSample SwingTrajectory::sample(double phi) const {
  const double T = duration_s_;
  SwingSample out;
  // Horizontally: back over [0, r] (r the retreat phase, 0 without), then on over [r, e], each
  // over u = (phi - phi0) / span: du/dt = 1 / (span T).
  const bool backing = retreat_phase_ > 0.0 && phi < retreat_phase_;
  const double phi0 = backing ? 0.0 : retreat_phase_;
  const double span = backing ? retreat_phase_ : params_.horizontal_end_phase - retreat_phase_;
  const Eigen::Vector2d from = backing ? Eigen::Vector2d(liftoff_.head<2>()) : via_;
  const Eigen::Vector2d to = backing ? via_ : Eigen::Vector2d(foothold_.head<2>());
  const double Th = span * T;
  const Blend h = quinticBlend((phi - phi0) / span);
  const Eigen::Vector2d delta = to - from;
  out.pos_m.head<2>() = from + delta * h.s;
  out.vel_m_s.head<2>() = delta * (h.ds / Th);
  out.acc_m_s2.head<2>() = delta * (h.dds / (Th * Th));

  // The rise runs the blend over u = phi / a, the descent over u = (phi - a) / (1 - a):
  // du/dt = 1 / (a T) and 1 / ((1 - a) T).
  const double a = apex_phase_;
  const bool rising = phi < a;
  const double z0 = rising ? liftoff_.z() : apex_z_;
  const double z1 = rising ? apex_z_ : end_z_;
  const Blend v = quinticBlend(rising ? phi / a : (phi - a) / (1.0 - a));
  const double rate = rising ? 1.0 / (a * T) : 1.0 / ((1.0 - a) * T);
  out.pos_m.z() = z0 + (z1 - z0) * v.s;
  out.vel_m_s.z() = (z1 - z0) * v.ds * rate;
  out.acc_m_s2.z() = (z1 - z0) * v.dds * rate * rate;
  return out;
}

}  // namespace quadarm::plan
