#include "quadarm/plan/arm_tracking_ik.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "arm_kinematics.h"
#include "param_check.h"
#include "quadarm/model/singular_band.h"

namespace quadarm::plan {

using detail::kArm;
using detail::kArmQpos;

ArmTrackingIk::ArmTrackingIk(const model::RobotModel& model, const ArmTrackingIkSettings& settings)
    : model_(model), settings_(settings), data_(model::makeData(&model.mj())) {
  const ArmTrackingIkSettings& s = settings_;
  if (s.iterations_per_tick < 1) {
    detail::failParam("ArmTrackingIkSettings.iterations_per_tick", "an integer >= 1",
                      s.iterations_per_tick);
  }
  detail::requirePositive("ArmTrackingIkSettings.damping", s.damping);
  detail::requirePositive("ArmTrackingIkSettings.velocity_damping", s.velocity_damping);
  detail::requirePositive("ArmTrackingIkSettings.max_iteration_step_rad", s.max_iteration_step_rad);
  detail::requirePositive("ArmTrackingIkSettings.position_tolerance_m", s.position_tolerance_m);
  detail::requirePositive("ArmTrackingIkSettings.orientation_tolerance_rad",
                          s.orientation_tolerance_rad);
  if (!(s.speed_scale > 0.0 && s.speed_scale <= 1.0)) {
    detail::failParam("ArmTrackingIkSettings.speed_scale", "a value in (0, 1]", s.speed_scale);
  }
  detail::requirePositive("ArmTrackingIkSettings.stop_position_m", s.stop_position_m);
  detail::requirePositive("ArmTrackingIkSettings.stop_orientation_rad", s.stop_orientation_rad);
  detail::requirePositive("ArmTrackingIkSettings.orientation_weight_m_rad",
                          s.orientation_weight_m_rad);
  detail::requireNonNegative("ArmTrackingIkSettings.position_margin_rad", s.position_margin_rad);
  for (int j = 0; j < kArm; ++j) {
    const model::JointLimits& lim = model_.limits(control::kFirstArmJoint + j);
    detail::requirePositive("RobotModel.limits(arm j" + std::to_string(j + 1) + ").qd_max_rad_s",
                            lim.qd_max_rad_s);
    qd_max_rad_s_[j] = s.speed_scale * lim.qd_max_rad_s;
  }
  reset(model_.standPose().segment<kArm>(kArmQpos));
}

void ArmTrackingIk::reset(const ArmVector& q_arm_rad) {
  for (int j = 0; j < kArm; ++j) {
    const model::JointLimits& lim = model_.limits(control::kFirstArmJoint + j);
    q_min_rad_[j] = lim.position_limited ? lim.q_min_rad + settings_.position_margin_rad
                                         : -std::numeric_limits<double>::infinity();
    q_max_rad_[j] = lim.position_limited ? lim.q_max_rad - settings_.position_margin_rad
                                         : std::numeric_limits<double>::infinity();
  }
  for (const model::SingularBand& b : model::kArmSingularBands) {
    const int j = b.joint - control::kFirstArmJoint;
    const model::JointInterval side = model::bandSide(b, q_arm_rad[j]);
    q_min_rad_[j] = std::max(q_min_rad_[j], side.min_rad);
    q_max_rad_[j] = std::min(q_max_rad_[j], side.max_rad);
  }
  ref_ = ArmReference{};
  ref_.q_rad = q_arm_rad;
}

ArmVector ArmTrackingIk::boundedStep(const detail::ArmJacobian& J, const detail::Vector6d& b,
                                     double damping, const ArmVector& q) const {
  // A joint on a bound of the box that the step would push out of it is taken out of the solve
  // (its column zeroed, so its step is exactly 0) and the others solve for the rest: a clamp
  // after the solve would leave the other joints' share computed as if it moved, a step that
  // is no longer a descent direction and makes the reference wander against an unreachable
  // target. At most one pass per joint.
  detail::ArmJacobian J_free = J;
  ArmVector dq = detail::dampedLeastSquares(J_free, b, damping);
  for (int pass = 0; pass < kArm; ++pass) {
    bool removed = false;
    for (int j = 0; j < kArm; ++j) {
      const bool pushes_out =
          (q[j] <= q_min_rad_[j] && dq[j] < 0.0) || (q[j] >= q_max_rad_[j] && dq[j] > 0.0);
      if (pushes_out && !J_free.col(j).isZero()) {
        J_free.col(j).setZero();
        removed = true;
      }
    }
    if (!removed) break;
    dq = detail::dampedLeastSquares(J_free, b, damping);
  }
  return dq;
}

const ArmReference& ArmTrackingIk::update(const model::VectorQ& q, const model::VectorV& v,
                                          const Eigen::Vector3d& target_pos_m,
                                          const Eigen::Matrix3d& target_R,
                                          const model::Vector6d& target_twist, double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) {
    detail::failParam("ArmTrackingIk::update dt_s", "a finite value > 0", dt_s);
  }
  const ArmTrackingIkSettings& s = settings_;
  mjData* d = data_.get();
  // The measured base pose and legs; the arm's angles are the reference's.
  Eigen::Map<model::VectorQ>(d->qpos) = model::withUnitQuaternion(q);
  Eigen::Map<ArmVector> q_arm(d->qpos + kArmQpos);

  const ArmVector q_prev = ref_.q_rad;
  const ArmVector step_max_rad = qd_max_rad_s_ * dt_s;
  // The tick evaluates the hand's pose iterations_per_tick + 1 times at most. Each evaluation
  // either accepts its point (the pose error ||[m; rad]|| did not grow: the best point so far,
  // from which the next step is taken) or, when the last step made the error grow, backs off
  // half way toward the best point. The DLS step is a descent direction only to first order; far
  // from a reachable pose (a large residual, joints on their bounds) a whole step can overshoot,
  // and without this check the reference wanders against an unreachable target instead of
  // settling at the closest pose it can reach.
  ArmVector q_k = q_prev, q_best = q_prev;
  detail::HandPose hand, hand_best;
  detail::Vector6d error = detail::Vector6d::Zero(), error_best = detail::Vector6d::Zero();
  double error_best_norm = std::numeric_limits<double>::infinity();
  bool step_capped = false;  // a step of this tick was scaled down to the speed limit
  bool best_capped = false;  // ... and q_best is on (or half way back along) that step
  for (int eval = 0; eval <= s.iterations_per_tick; ++eval) {
    q_arm = q_k;
    detail::handPose(model_, d, hand);
    error = detail::poseError(target_pos_m, target_R, hand);
    const double error_norm = weighted(error).norm();
    if (error_norm > error_best_norm) {
      q_k = q_best + 0.5 * (q_k - q_best);  // inside the box and the cap, as both ends are
      continue;
    }
    q_best = q_k;
    hand_best = hand;
    error_best = error;
    error_best_norm = error_norm;
    best_capped = step_capped;
    const bool solved = error.head<3>().norm() <= s.stop_position_m &&
                        error.tail<3>().norm() <= s.stop_orientation_rad;
    // A capped step ends the tick once the pose at the capped reference is known: further
    // iterations would refine a step that cannot be taken.
    if (solved || step_capped) break;

    ArmVector dq = boundedStep(weighted(hand.J), weighted(error), s.damping, q_k);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > s.max_iteration_step_rad) dq *= s.max_iteration_step_rad / largest;
    // Projection on the box of limits and bands. With q_prev inside the box every point between
    // it and q_k is inside too, so the rate cap below cannot leave the box (a reset outside it is
    // brought in at the rate limit).
    q_k = (q_k + dq).cwiseMax(q_min_rad_).cwiseMin(q_max_rad_);
    // The tick's whole step, scaled uniformly down to the speed limit: the hand keeps moving
    // toward the target, only slower (a per-joint clamp would bend its path).
    const double rate = ((q_k - q_prev).cwiseAbs().array() / step_max_rad.array()).maxCoeff();
    if (rate > 1.0) {
      q_k = q_prev + (q_k - q_prev) / rate;
      step_capped = true;
    }
  }
  q_k = q_best;
  hand = hand_best;
  error = error_best;
  ref_.q_rad = q_k;
  ref_.position_error_m = error.head<3>().norm();
  ref_.orientation_error_rad = error.tail<3>().norm();
  ref_.reachable = ref_.position_error_m <= s.position_tolerance_m &&
                   ref_.orientation_error_rad <= s.orientation_tolerance_rad;

  // qd_ref: the arm's velocity that keeps the hand on the moving target, J_arm^+ (twist - J_rest
  // v_rest), J_rest v_rest being the hand's twist from the base with the arm still (the legs do
  // not carry the arm, so only the base counts). Free joint: v[0:3] is the trunk origin's world
  // velocity, v[3:6] its angular velocity in trunk axes.
  const int trunk = model_.trunkBody();
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_base(d->xmat + 9 * trunk);
  const Eigen::Map<const Eigen::Vector3d> base_pos_m(d->xpos + 3 * trunk);
  const Eigen::Vector3d omega_base = R_base * v.segment<3>(3);
  detail::Vector6d hand_twist_from_base;
  hand_twist_from_base.head<3>() = v.head<3>() + omega_base.cross(hand.pos_m - base_pos_m);
  hand_twist_from_base.tail<3>() = omega_base;
  ArmVector qd =
      boundedStep(weighted(hand.J), weighted(detail::Vector6d(target_twist - hand_twist_from_base)),
                  s.velocity_damping, q_k);

  // Keep qd_ref the derivative of the q_ref the joints are told to follow, so that the PD's
  // damping term does not brake a joint the position term drives (or the reverse):
  //  - while the step is capped, q_ref moves by its capped step, not along the target's twist
  //    (a target that jumped has a zero twist while q_ref still travels): qd_ref = step / dt,
  //    within the limit by construction;
  //  - a joint held on a bound of the box does not move, whatever the twist asks (boundedStep:
  //    the others do what they can without it);
  //  - otherwise qd_ref is scaled uniformly (the hand's direction kept) to the speed limit.
  bool qd_capped = false;
  if (best_capped) {
    qd = (q_k - q_prev) / dt_s;
  } else {
    const double rate = (qd.cwiseAbs().array() / qd_max_rad_s_.array()).maxCoeff();
    if (rate > 1.0) {
      qd /= rate;
      qd_capped = true;
    }
  }
  ref_.qd_rad_s = qd;
  ref_.rate_limited = best_capped || qd_capped;
  return ref_;
}

}  // namespace quadarm::plan
