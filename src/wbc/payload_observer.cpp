#include "quadarm/wbc/payload_observer.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace quadarm::wbc {
namespace {
constexpr double kGravity_m_s2 = 9.81;
}  // namespace

PayloadObserver::PayloadObserver(const PayloadObserverParams& params) : params_(params) {
  reset();
}

void PayloadObserver::reset() {
  wrench_.setZero();
  slewed_.setZero();
  have_last_ = false;
  M_arm_last_.setZero();
  h_arm_last_.setZero();
  tau_arm_last_.setZero();
  v_last_.setZero();
}

void PayloadObserver::update(const model::RobotDynamics& dyn, const model::VectorV& v,
                             double dt_s) {
  if (!params_.enabled || !have_last_ || !(dt_s > 0.0)) return;
  // At a mechanical stop the residual holds the stop's force too: the estimate is held there.
  for (int i = 0; i < 6; ++i) {
    const model::JointLimits& lim = dyn.model().limits(control::kFirstArmJoint + i);
    const double q = dyn.mjdata().qpos[7 + control::kFirstArmJoint + i];
    if (lim.position_limited && (q < lim.q_min_rad + params_.stop_margin_rad ||
                                 q > lim.q_max_rad - params_.stop_margin_rad)) {
      return;
    }
  }
  const Eigen::Matrix<double, 6, 1> residual =
      M_arm_last_ * (v - v_last_) / dt_s + h_arm_last_ - tau_arm_last_;
  // G = J_a^T B: the arm joints' torques of a unit f_z, m_x and m_y at the hand's site.
  const Eigen::Matrix<double, 6, 3> G =
      dyn.J_ee.block<3, 6>(2, kArmV).transpose();  // rows 2-4 of J_ee: lin z, ang x, ang y
  // min |G w - r|^2 + mu |w - w_now|^2: where the hand's pose hides part of the load from the
  // joints (the hand above the shoulder leaves f_z no lever on j2 and j3), that part is held,
  // not fitted to round-off.
  Eigen::Vector3d now(wrench_[2], wrench_[3], wrench_[4]);
  Eigen::Matrix3d H = G.transpose() * G;
  H.diagonal().array() += params_.fit_damping;
  const Eigen::Vector3d fit = now + H.ldlt().solve(G.transpose() * (residual - G * now));
  if (!fit.allFinite()) return;
  // A load's envelope: it pulls down, no heavier than max_mass_kg, its moment from its weight.
  const double fz = std::clamp(fit[0], -params_.max_mass_kg * kGravity_m_s2, 0.0);
  Eigen::Vector2d moment = fit.tail<2>();
  const double max_moment = std::abs(fz) * params_.max_lever_m;
  if (moment.norm() > max_moment) moment *= max_moment / moment.norm();
  Wrench target = Wrench::Zero();
  target[2] = fz;
  target.segment<2>(3) = moment;
  // The rate limit first (the force's step, the moment's in proportion to the lever it may
  // have), then the low-pass: a push that ends returns at once, and only its ramp is seen.
  const double max_step_N = params_.max_rate_kg_s * kGravity_m_s2 * dt_s;
  slewed_[2] += std::clamp(target[2] - slewed_[2], -max_step_N, max_step_N);
  Eigen::Vector2d moment_step = target.segment<2>(3) - slewed_.segment<2>(3);
  const double max_moment_step = max_step_N * params_.max_lever_m;
  if (moment_step.norm() > max_moment_step) moment_step *= max_moment_step / moment_step.norm();
  slewed_.segment<2>(3) += moment_step;
  const double alpha = dt_s / (params_.time_constant_s + dt_s);
  wrench_ += alpha * (slewed_ - wrench_);
  const double max_moment_now = std::abs(wrench_[2]) * params_.max_lever_m;
  if (wrench_.segment<2>(3).norm() > max_moment_now) {
    wrench_.segment<2>(3) *= max_moment_now / wrench_.segment<2>(3).norm();
  }
}

void PayloadObserver::applyTo(model::RobotDynamics& dyn, const model::VectorV& v) const {
  if (!params_.enabled) return;  // no estimate: the model's quantities as they are
  dyn.h.noalias() -= dyn.J_ee.transpose() * wrench_;
  const double load_kg = massKg();
  if (!(load_kg > 0.0)) return;
  // The load's point, d from the hand's site, fixed to the hand: J_l = J_lin - [d]x J_ang, and
  // its classical acceleration at vdot = 0: Jdot_v_lin - d x Jdot_v_ang + w x (w x d).
  const Eigen::Vector3d d = loadPosition_m(dyn.ee_pos_m) - dyn.ee_pos_m;
  Eigen::Matrix3d d_cross;
  d_cross << 0.0, -d.z(), d.y(), d.z(), 0.0, -d.x(), -d.y(), d.x(), 0.0;
  const model::Matrix3xV J_load = dyn.J_ee.topRows<3>() - d_cross * dyn.J_ee.bottomRows<3>();
  const Eigen::Vector3d w = dyn.J_ee.bottomRows<3>() * v;
  const Eigen::Vector3d load_acc =
      dyn.Jdot_v_ee.head<3>() - d.cross(dyn.Jdot_v_ee.tail<3>()) + w.cross(w.cross(d));
  const double total_kg = dyn.mass_kg + load_kg;
  dyn.com_pos_m = (dyn.mass_kg * dyn.com_pos_m + load_kg * (dyn.ee_pos_m + d)) / total_kg;
  dyn.com_vel_m_s = (dyn.mass_kg * dyn.com_vel_m_s + load_kg * (J_load * v)) / total_kg;
  dyn.A_G.topRows<3>() += load_kg * J_load;
  dyn.Adot_G_v.head<3>() += load_kg * load_acc;
  dyn.mass_kg = total_kg;
}

void PayloadObserver::remember(const model::RobotDynamics& dyn, const model::VectorV& h_model,
                               const model::VectorV& v,
                               const control::JointCommand::JointVector& tau_Nm) {
  if (!params_.enabled) return;
  M_arm_last_ = dyn.M.middleRows<6>(kArmV);
  h_arm_last_ = h_model.segment<6>(kArmV);
  tau_arm_last_ = tau_Nm.tail<6>();
  v_last_ = v;
  have_last_ = v.allFinite() && tau_Nm.allFinite();
}

double PayloadObserver::massKg() const {
  return std::max(0.0, -wrench_[2] / kGravity_m_s2);  // not -0 for an empty hand
}

Eigen::Vector3d PayloadObserver::loadPosition_m(const Eigen::Vector3d& site_m) const {
  // (d x f) = m for f = (0, 0, fz) and d = (dx, dy, 0): m_x = dy fz, m_y = -dx fz.
  const double fz = wrench_[2];
  if (!(fz < -1e-6)) return site_m;
  return site_m + Eigen::Vector3d(-wrench_[4] / fz, wrench_[3] / fz, 0.0);
}

}  // namespace quadarm::wbc
