#include "quadarm/plan/ee_reference.h"

#include <algorithm>

#include <Eigen/Geometry>

namespace quadarm::plan {

void EeReference::reset(const Eigen::Vector3d& pos_m, const Eigen::Matrix3d& R) {
  start_ = pos_m;
  pos_ = pos_m;
  R_ = R;
  vel_.setZero();
  omega_.setZero();
  at_bound_ = false;
}

void EeReference::integrate(const Eigen::Matrix<double, 6, 1>& twist, double dt_s) {
  at_bound_ = false;
  for (int i = 0; i < 3; ++i) {
    double lo = start_[i] - limits_.box_half_extent_m[i];
    const double hi = start_[i] + limits_.box_half_extent_m[i];
    if (i == 2) lo = std::max(lo, limits_.min_height_m);
    const double wanted = pos_[i] + twist[i] * dt_s;
    const double clamped = std::clamp(wanted, lo, hi);
    at_bound_ = at_bound_ || clamped != wanted;
    vel_[i] = (clamped - pos_[i]) / dt_s;
    pos_[i] = clamped;
  }
  omega_ = twist.tail<3>();
  const double angle = omega_.norm() * dt_s;
  if (angle > 0.0) {
    R_ = (Eigen::AngleAxisd(angle, omega_.normalized()) * R_).eval();
  }
}

}  // namespace quadarm::plan
