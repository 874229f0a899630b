#pragma once
// The arm's joint reference that keeps the hand on a world target while the base moves under it
// (eq. 27, the loco-manipulation mode's "chicken head"): each control tick, a few damped
// least-squares iterations on the arm's 6x6 Jacobian, warm-started from the last tick's
// reference, give q_ref = IK(target relative to the MEASURED base pose), and J_arm^+ of the
// target's twist minus the base's share of the hand's twist gives qd_ref. The arm's joints then
// track (q_ref, qd_ref) by joint PD.
//
// The reference is governed before it leaves (DESIGN.md, style 12): it stays inside the position
// limits (with a margin) and off the singular bands (model/singular_band.h) on the side it
// started on, and it moves no faster than a fraction of each joint's speed limit, per tick and in
// qd_ref. What was refused is reported (reachable, rate_limited).
//
// Continuous joints (j1, j4, j5, j6): the reference is integrated from bounded increments, never
// set from an absolute angle, so it is continuous and may leave [-pi, pi], like the measured
// joint it is compared with (MuJoCo does not wrap hinge angles). The orientation error's rotation
// vector has an angle in [0, pi], i.e. a wrapped difference: a wrist turning past half a turn
// goes the short way, never unwinds 2 pi.
#include <array>

#include <Eigen/Core>

#include "quadarm/model/robot_dynamics.h"
#include "quadarm/model/robot_model.h"
#include "quadarm/plan/arm_ik.h"

namespace quadarm::plan::detail {
using ArmJacobian = Eigen::Matrix<double, 6, control::kNumArmJoints>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
}  // namespace quadarm::plan::detail

namespace quadarm::plan {

struct ArmTrackingIkSettings {
  // Iterations (pose evaluations, less one) per tick. The target moves about 1 mm a tick (0.5 m/s
  // at 500 Hz), so from the last reference two or three Newton-like steps reach it; the bound keeps
  // the tick cheap.
  int iterations_per_tick = 4;
  double damping = 1e-4;  // DLS damping lambda^2 of the IK steps (m^2)
  // DLS damping lambda^2 of qd_ref = J^+ twist (m^2). Its bias is about lambda^2 / sigma_min^2 of
  // the hand's twist: 0.1 percent at the stand pose's sigma_min of 0.11. The bands keep the arm
  // off its worst singularities; near the others the speed cap scales qd_ref down.
  double velocity_damping = 1e-5;
  double max_iteration_step_rad = 0.2;  // largest joint step of one iteration (scaled uniformly)
  double position_tolerance_m = 1e-3;   // reachable: both errors within these
  double orientation_tolerance_rad = 1e-2;
  // A tick's iterations stop early once both errors are below these, far below the tolerances
  // above: stopping at those would leave the reference still while a slow target drifts up to
  // 1 mm away, then jump, a staircase for the joint PD and for qd_ref's finite differences.
  double stop_position_m = 1e-7;
  double stop_orientation_rad = 1e-6;
  // The weight of the orientation error against the position error (m per rad) in the IK's least
  // squares. Below 1 the hand keeps its position first when a joint's bound (j5's band, with the
  // arm stretched) leaves it only five degrees of freedom.
  double orientation_weight_m_rad = 1.0;
  double speed_scale = 0.9;           // of each joint's speed limit, for the step and qd_ref
  double position_margin_rad = 0.02;  // inside the position limits (j2, j3)
};

struct ArmReference {
  ArmVector q_rad = ArmVector::Zero();
  ArmVector qd_rad_s = ArmVector::Zero();
  // Of the hand at q_rad (the base and legs measured) from the target, this tick.
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  // Both errors within tolerance: the hand at q_rad is on the target. False when the target is
  // out of reach, needs a joint beyond its limits or bands, or jumped and the rate-limited
  // reference has not caught up with it yet (it turns true within the last millimetre of that
  // approach, possibly still rate-limited).
  bool reachable = false;
  // This tick's step of q_rad, or qd_rad_s, was scaled down to the speed limit.
  bool rate_limited = false;
};

class ArmTrackingIk {
 public:
  // Throws std::invalid_argument on a setting out of range (the field, expected and actual).
  explicit ArmTrackingIk(const model::RobotModel& model,
                         const ArmTrackingIkSettings& settings = {});

  // The reference starts at these angles (the measured arm, unwrapped as MuJoCo reports it). The
  // band sides are taken from them.
  void reset(const ArmVector& q_arm_rad);

  // q (25), v (24): the measured configuration and velocity; only the base pose and twist matter
  // (the arm angles in q are ignored: the IK starts from the last reference; the legs do not move
  // the arm). The target's world pose, and its world twist [linear (m/s); angular (rad/s)].
  // dt_s > 0: the control period. Allocates nothing.
  const ArmReference& update(const model::VectorQ& q, const model::VectorV& v,
                             const Eigen::Vector3d& target_pos_m, const Eigen::Matrix3d& target_R,
                             const model::Vector6d& target_twist, double dt_s);

  const ArmReference& reference() const { return ref_; }
  // The box a reference joint stays in (rad): position limits minus the margin, and band sides.
  const ArmVector& qMin_rad() const { return q_min_rad_; }
  const ArmVector& qMax_rad() const { return q_max_rad_; }
  // scale * the joints' speed limits (rad/s).
  const ArmVector& speedLimit_rad_s() const { return qd_max_rad_s_; }

 private:
  // The DLS solution of J dq = b over the joints that may move at q (inside the box, or on a
  // bound and moving inward).
  ArmVector boundedStep(const detail::ArmJacobian& J, const detail::Vector6d& b, double damping,
                        const ArmVector& q) const;

  // Rows 3-5 (the angular ones) scaled by orientation_weight_m_rad.
  detail::Vector6d weighted(detail::Vector6d v) const {
    v.tail<3>() *= settings_.orientation_weight_m_rad;
    return v;
  }
  detail::ArmJacobian weighted(detail::ArmJacobian J) const {
    J.bottomRows<3>() *= settings_.orientation_weight_m_rad;
    return J;
  }

  const model::RobotModel& model_;
  ArmTrackingIkSettings settings_;
  model::MjDataPtr data_;
  ArmVector q_min_rad_, q_max_rad_, qd_max_rad_s_;
  ArmReference ref_;
};

}  // namespace quadarm::plan
