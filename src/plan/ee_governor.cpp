#include "quadarm/plan/ee_governor.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace quadarm::plan {
namespace {

// Moves v toward target by at most step (a vector step, direction kept).
void stepToward(const Eigen::Vector3d& target, double step, Eigen::Vector3d& v) {
  const Eigen::Vector3d delta = target - v;
  const double norm = delta.norm();
  v = norm <= step ? target : Eigen::Vector3d(v + delta * (step / norm));
}

}  // namespace

void EeGovernor::reset(const Eigen::Vector3d& pos_m, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& shoulder_m) {
  start_ = pos_m;
  R_start_ = R;
  shoulder_ = shoulder_m;
  pos_ = pos_m;
  R_ = R;
  vel_.setZero();
  omega_.setZero();
  last_cmd_.setZero();
  speed_scale_ = 1.0;
  refused_m_ = 0.0;
  refused_rad_ = 0.0;
  at_boundary_ = false;
}

double EeGovernor::speedScaleFor(const EeGovernorInput& in) const {
  if (in.twist_cmd.isZero(0.0)) return 1.0;
  // Weighted least-norm rates x = W J^T (J W J^T)^-1 t with W = diag(limit^2): the rates that
  // produce the twist using each degree of freedom in proportion to its limit. The twist is then
  // scaled so that the largest |x_i| / limit_i is speed_margin.
  Eigen::Matrix<double, 12, 1> nominal;
  nominal.head<3>().setConstant(limits_.torso_speed_m_s);
  nominal.segment<3>(3).setConstant(limits_.torso_rate_rad_s);
  nominal.tail<6>() = in.arm_speed_limit_rad_s;
  // A rate's limit on the side it points to: no more than it can brake from within the room left
  // there. A floor keeps the weights positive (a coordinate at its bound then adds a negligible
  // share, and a twist only it could give is refused through its usage).
  const auto sideLimit = [&](int i, double x_i) {
    const bool linear = i < 3, torso = i < 6;
    const double margin = linear  ? limits_.torso_room_margin_m
                          : torso ? limits_.torso_room_margin_rad
                                  : limits_.arm_room_margin_rad;
    const double acc = linear  ? limits_.torso_acc_m_s2
                       : torso ? limits_.torso_alpha_rad_s2
                               : limits_.arm_acc_rad_s2;
    const double room = (x_i >= 0.0 ? in.room_pos[i] : in.room_neg[i]) - margin;
    const double cap = std::sqrt(2.0 * acc * std::max(0.0, room));
    return std::clamp(cap, 1e-3 * nominal[i], nominal[i]);
  };
  const auto leastNorm = [&](const Eigen::Matrix<double, 12, 1>& limit) {
    const Eigen::Matrix<double, 12, 1> w = limit.cwiseProduct(limit);
    const Eigen::Matrix<double, 6, 12> JW = in.J * w.asDiagonal();
    const Eigen::Matrix<double, 6, 6> G = JW * in.J.transpose();
    return Eigen::Matrix<double, 12, 1>(JW.transpose() * G.ldlt().solve(in.twist_cmd));
  };
  // The side each coordinate moves to comes from the nominal solution; the rates are then solved
  // again with the capped limits, and judged against the limit of the side they now take.
  Eigen::Matrix<double, 12, 1> limit = nominal;
  Eigen::Matrix<double, 12, 1> x = leastNorm(limit);
  for (int i = 0; i < 12; ++i) limit[i] = sideLimit(i, x[i]);
  x = leastNorm(limit);
  for (int i = 0; i < 12; ++i) limit[i] = std::min(limit[i], sideLimit(i, x[i]));
  const double usage = x.cwiseQuotient(limit).cwiseAbs().maxCoeff();
  if (!std::isfinite(usage)) return 0.0;
  double scale = usage <= limits_.speed_margin ? 1.0 : limits_.speed_margin / usage;
  // The holding torques: at scale s, |tau_i| grows at s * sign(tau_i) (dtau_i/dx) x, allowed
  // gain (bound - |tau_i|), nothing at or past the bound. A growth under 1e-6 of the bound per
  // second is round-off of a twist that does not load the joint, and does not freeze it.
  for (int i = 0; i < 6; ++i) {
    const double bound = in.hold_torque_max_Nm[i];
    if (!std::isfinite(bound)) continue;
    const double tau = in.hold_torque_Nm[i];
    const double growth = std::copysign(1.0, tau) * in.hold_torque_rate.row(i).dot(x);
    const double allowed = limits_.hold_torque_gain_1_s * std::max(0.0, bound - std::abs(tau));
    if (growth > 1e-6 * bound && growth * scale > allowed) scale = allowed / growth;
  }
  return std::isfinite(scale) ? scale : 0.0;
}

void EeGovernor::capToward(const Eigen::Vector3d& n, double distance, double acc_max,
                           Eigen::Vector3d& v) {
  // The largest speed toward the boundary from which the reference can still stop on it in
  // discrete steps of dt: v dt + v^2 / (2 a) = d (the continuous sqrt(2 a d) overshoots by up
  // to a dt^2 and brakes harder than a in the last ticks).
  const double d = std::max(0.0, distance);
  const double a_dt = acc_max * dt_s_;
  const double cap = -a_dt + std::sqrt(a_dt * a_dt + 2.0 * acc_max * d);
  const double along = v.dot(n);
  if (along > cap) {
    v -= (along - cap) * n;
    at_boundary_ = true;
  }
}

void EeGovernor::applyPositionBounds(const EeGovernorInput& in, Eigen::Vector3d& v) {
  const double a = limits_.acc_max_m_s2;
  // The box around the start, and the floor.
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
    double lo = start_[i] - limits_.box_half_extent_m[i];
    const double hi = start_[i] + limits_.box_half_extent_m[i];
    if (i == 2) lo = std::max(lo, limits_.min_height_m);
    capToward(e, hi - pos_[i], a, v);
    capToward(-e, pos_[i] - lo, a, v);
  }
  // The reach sphere around the shoulder.
  const Eigen::Vector3d from_shoulder = pos_ - shoulder_;
  const double r = from_shoulder.norm();
  if (r > 1e-9) capToward(from_shoulder / r, limits_.reach_radius_m - r, a, v);
  // Keep-out boxes, in the measured base frame: the reference approaches the closest point of
  // each box no faster than it can stop at hand_radius from it.
  const Eigen::Vector3d p_base = in.base_R.transpose() * (pos_ - in.base_pos_m);
  for (const KeepOutBox& box : limits_.keep_out) {
    const Eigen::Vector3d closest = p_base.cwiseMax(box.min_m).cwiseMin(box.max_m);
    const Eigen::Vector3d away = p_base - closest;
    const double gap = away.norm();
    if (gap < 1e-9) {
      // Inside the box (only a push or a start pose there can do this): no motion deeper in
      // along the axis of the nearest face.
      Eigen::Vector3d to_min = p_base - box.min_m, to_max = box.max_m - p_base;
      int axis = 0;
      double best = 1e9, sign = 1.0;
      for (int i = 0; i < 3; ++i) {
        if (to_min[i] < best) best = to_min[i], axis = i, sign = -1.0;
        if (to_max[i] < best) best = to_max[i], axis = i, sign = 1.0;
      }
      capToward(-sign * in.base_R.col(axis), 0.0, a, v);
      continue;
    }
    capToward(-(in.base_R * away) / gap, gap - limits_.hand_radius_m, a, v);
  }
  // Not further ahead of the measured hand than max_tracking_error_m.
  const Eigen::Vector3d ahead = pos_ - in.ee_pos_m;
  const double e = ahead.norm();
  if (e > 1e-9) capToward(ahead / e, limits_.max_tracking_error_m - e, a, v);
}

void EeGovernor::applyOrientationBound(const EeGovernorInput& in, Eigen::Vector3d& w) {
  // Both rotations are world-frame (R = exp(w dt) R), so their axes are world axes like w.
  const Eigen::AngleAxisd from_start(R_ * R_start_.transpose());
  if (from_start.angle() > 1e-9) {
    capToward(from_start.axis(), limits_.max_rotation_rad - from_start.angle(),
              limits_.alpha_max_rad_s2, w);
  }
  const Eigen::AngleAxisd ahead(R_ * in.ee_R.transpose());
  if (ahead.angle() > 1e-9) {
    capToward(ahead.axis(), limits_.max_tracking_error_rad - ahead.angle(),
              limits_.alpha_max_rad_s2, w);
  }
}

void EeGovernor::update(const EeGovernorInput& in, double dt_s) {
  at_boundary_ = false;
  dt_s_ = dt_s;
  if (!in.twist_cmd.isApprox(last_cmd_, 0.0)) {
    last_cmd_ = in.twist_cmd;
    refused_m_ = 0.0;
    refused_rad_ = 0.0;
  }
  if (in.frozen) {
    vel_.setZero();
    omega_.setZero();
    speed_scale_ = 0.0;
  } else {
    speed_scale_ = speedScaleFor(in);
    const Eigen::Matrix<double, 6, 1> target = speed_scale_ * in.twist_cmd;
    stepToward(target.head<3>(), limits_.acc_max_m_s2 * dt_s, vel_);
    stepToward(target.tail<3>(), limits_.alpha_max_rad_s2 * dt_s, omega_);
    applyPositionBounds(in, vel_);
    applyOrientationBound(in, omega_);
    pos_ += vel_ * dt_s;
    const double angle = omega_.norm() * dt_s;
    if (angle > 0.0) R_ = (Eigen::AngleAxisd(angle, omega_.normalized()) * R_).eval();
  }
  refused_m_ += (in.twist_cmd.head<3>() - vel_).norm() * dt_s;
  refused_rad_ += (in.twist_cmd.tail<3>() - omega_).norm() * dt_s;
}

}  // namespace quadarm::plan
