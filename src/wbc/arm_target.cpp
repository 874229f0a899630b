#include "quadarm/wbc/arm_target.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "quadarm/wbc/yaw.h"

#include "quadarm/wbc/var_layout.h"

namespace quadarm::wbc {

using control::kFirstArmJoint;
using control::kNumArmJoints;
using L = VarLayout;

namespace {

// The horizontal offset of p from the base, in the base's heading frame.
Eigen::Vector3d headingOffset(const model::RobotDynamics& dyn, const Eigen::Vector3d& p) {
  const double yaw = yawOf(dyn.base_R);
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d d = p - dyn.base_pos_m;
  return Eigen::Vector3d(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), 0.0);
}

// The largest s in [0, 1] with s * rate <= cap, for a cap >= 0 (a rate <= 0 is not limited).
double scaleToCap(double rate, double cap) {
  return rate > cap ? std::max(0.0, cap) / rate : 1.0;
}

}  // namespace

ArmTarget::ArmTarget(const model::RobotModel& model, const ArmTargetParams& params)
    : model_(model), params_(params), ik_(model, params.ik), governor_(params.governor) {
  shoulder_body_ = mj_name2id(&model.mj(), mjOBJ_BODY, "arm_link2");
  if (shoulder_body_ < 0) throw model::ModelError(model.path() + ": body 'arm_link2' not found");
  for (int i = 0; i < kNumArmJoints; ++i) {
    qd_max_rad_s_[i] = model.limits(kFirstArmJoint + i).qd_max_rad_s;
    governor_in_.arm_speed_limit_rad_s[i] = qd_max_rad_s_[i];
  }
}

void ArmTarget::reset(const model::RobotDynamics& dyn, const model::VectorQ& q) {
  source_ = control::ArmTarget::Joints;
  base_scale_ = 1.0;
  anchor(dyn, q, HeadingFrame{});
}

void ArmTarget::anchor(const model::RobotDynamics& dyn, const model::VectorQ& q,
                       const HeadingFrame& h) {
  q_ref_ = q.segment<kNumArmJoints>(7 + kFirstArmJoint);
  qd_ref_.setZero();
  ik_.reset(q_ref_);
  target_pos_m_ = dyn.ee_pos_m;
  target_R_ = dyn.ee_R;
  anchor_offset_m_ = headingOffset(dyn, dyn.ee_pos_m);
  const Eigen::Vector3d shoulder(dyn.mjdata().xpos + 3 * shoulder_body_);
  if (source_ == control::ArmTarget::Heading) {
    const Eigen::Matrix3d Rt = yawMatrix(h.yaw_rad).transpose();
    governor_.reset(Rt * (dyn.ee_pos_m - h.origin_m), Rt * dyn.ee_R, Rt * (shoulder - h.origin_m));
  } else {
    governor_.reset(dyn.ee_pos_m, dyn.ee_R, shoulder);
  }
}

Eigen::Vector3d ArmTarget::returnVelocity(const model::RobotDynamics& dyn) const {
  const Eigen::Vector3d e = headingOffset(dyn, target_pos_m_) - anchor_offset_m_;
  const double distance = e.norm();
  if (distance <= params_.return_deadband_m) return Eigen::Vector3d::Zero();
  const double speed = std::min(params_.return_speed_max_m_s,
                                params_.return_gain_1_s * (distance - params_.return_deadband_m));
  return e * (speed / distance);
}

Eigen::Vector3d ArmTarget::governBaseVelocity(const model::RobotDynamics& dyn,
                                              double heading_yaw_rad,
                                              const Eigen::Vector3d& operator_velocity) {
  base_scale_ = 1.0;
  if (source_ != control::ArmTarget::World) return operator_velocity;
  const Eigen::Vector3d& base_velocity = operator_velocity;
  // The hand's twist, arm still, when the base moves with the command: v_b + w x (p - p_base).
  const Eigen::Vector3d v_b =
      yawMatrix(heading_yaw_rad) * Eigen::Vector3d(base_velocity.x(), base_velocity.y(), 0.0);
  const Eigen::Vector3d w_b(0.0, 0.0, base_velocity.z());
  Eigen::Matrix<double, 6, 1> carried;
  carried.head<3>() = v_b + w_b.cross(dyn.ee_pos_m - dyn.base_pos_m);
  carried.tail<3>() = w_b;
  // The arm holds the hand still by moving it back: J_arm qd = -carried (damped least squares).
  const Eigen::Matrix<double, 6, kNumArmJoints> J =
      dyn.J_ee.middleCols<kNumArmJoints>(L::jointVdot(kFirstArmJoint));
  const Eigen::Matrix<double, 6, 6> JJt =
      J * J.transpose() + params_.ik.velocity_damping * Eigen::Matrix<double, 6, 6>::Identity();
  const plan::ArmVector qd = -(J.transpose() * JJt.ldlt().solve(carried));
  double scale = 1.0;
  for (int i = 0; i < kNumArmJoints; ++i) {
    scale = std::min(scale,
                     scaleToCap(std::abs(qd[i]), params_.follow_speed_margin * qd_max_rad_s_[i]));
    const double room_rad =
        qd[i] > 0.0 ? ik_.qMax_rad()[i] - q_ref_[i] : q_ref_[i] - ik_.qMin_rad()[i];
    const double brake_rad_s = std::sqrt(2.0 * params_.joint_brake_acc_rad_s2 *
                                         std::max(0.0, room_rad - params_.joint_room_margin_rad));
    scale = std::min(scale, scaleToCap(std::abs(qd[i]), brake_rad_s));
  }
  // Reach: the shoulder moves with the base (v_b + w x r); the target does not. The distance
  // from the shoulder to the target may grow toward reach_max and shrink toward reach_min only
  // as fast as the base can brake over what is left.
  const Eigen::Vector3d shoulder(dyn.mjdata().xpos + 3 * shoulder_body_);
  const Eigen::Vector3d r = target_pos_m_ - shoulder;
  const double distance = r.norm();
  if (distance > 1e-6) {
    const Eigen::Vector3d n = r / distance;
    const Eigen::Vector3d v_shoulder = v_b + w_b.cross(shoulder - dyn.base_pos_m);
    const double growth = -v_shoulder.dot(n);  // d distance / dt
    const double a = params_.base_brake_acc_m_s2;
    scale = std::min(
        scale,
        scaleToCap(growth, std::sqrt(2.0 * a * std::max(0.0, params_.reach_max_m - distance))));
    scale = std::min(
        scale,
        scaleToCap(-growth, std::sqrt(2.0 * a * std::max(0.0, distance - params_.reach_min_m))));
  }
  base_scale_ = scale;
  // The return is added after the scaling: it moves the base back toward the hand, which relaxes
  // the arm, while the linearised joint rates near a stretched elbow can point either way (the
  // scaling held a base 0.35 m from where the hand needed it, j3 on its band, at 0.004 m/s).
  return scale * base_velocity + returnVelocity(dyn);
}

void ArmTarget::fillGovernorInput(const model::RobotDynamics& dyn,
                                  const control::OperatorCommand& op,
                                  const Eigen::Matrix3d& R_frame, const Eigen::Vector3d& origin_m,
                                  bool frozen) {
  const Eigen::Matrix3d Rt = R_frame.transpose();
  governor_in_.twist_cmd.head<3>() = Rt * op.ee_twist.head<3>();
  governor_in_.twist_cmd.tail<3>() = Rt * op.ee_twist.tail<3>();
  // Only the arm moves the hand here: the base walks on its own command, so the governor's
  // speed limit comes from the arm's joints alone.
  governor_in_.J.setZero();
  const Eigen::Matrix<double, 6, kNumArmJoints> J =
      dyn.J_ee.middleCols<kNumArmJoints>(L::jointVdot(kFirstArmJoint));
  governor_in_.J.block<3, kNumArmJoints>(0, L::kBaseDofs) = Rt * J.topRows<3>();
  governor_in_.J.block<3, kNumArmJoints>(3, L::kBaseDofs) = Rt * J.bottomRows<3>();
  governor_in_.base_pos_m = Rt * (dyn.base_pos_m - origin_m);
  governor_in_.base_R = Rt * dyn.base_R;
  governor_in_.ee_pos_m = Rt * (dyn.ee_pos_m - origin_m);
  governor_in_.ee_R = Rt * dyn.ee_R;
  governor_in_.frozen = frozen;
}

void ArmTarget::update(const model::RobotDynamics& dyn, const model::VectorQ& q,
                       const model::VectorV& v, const control::OperatorCommand& op,
                       const HeadingFrame& heading, bool frozen, double dt_s) {
  if (op.arm_target != source_) {
    source_ = op.arm_target;
    anchor(dyn, q, heading);
  }
  if (source_ == control::ArmTarget::Joints) {
    target_pos_m_ = dyn.ee_pos_m;
    target_R_ = dyn.ee_R;
    return;  // q_ref_ holds, qd_ref_ stays 0
  }
  const bool in_heading = source_ == control::ArmTarget::Heading;
  const Eigen::Matrix3d R_frame =
      in_heading ? yawMatrix(heading.yaw_rad) : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d origin = in_heading ? heading.origin_m : Eigen::Vector3d::Zero();
  fillGovernorInput(dyn, op, R_frame, origin, frozen);
  governor_.update(governor_in_, dt_s);
  target_pos_m_ = origin + R_frame * governor_.pos_m();
  target_R_ = R_frame * governor_.R();
  // The target's world twist: its motion within its frame, and a heading target is carried by
  // the frame's (the IK subtracts the measured base's share, so a frame that moves with the base
  // leaves the arm only the sway and the operator's twist to take).
  model::Vector6d twist;
  twist.head<3>() = R_frame * governor_.vel_m_s();
  twist.tail<3>() = R_frame * governor_.omega_rad_s();
  if (in_heading) {
    const Eigen::Vector3d w(0.0, 0.0, heading.yaw_rate_rad_s);
    twist.head<3>() += heading.vel_m_s + w.cross(target_pos_m_ - heading.origin_m);
    twist.tail<3>() += w;
  }
  const plan::ArmReference& ref = ik_.update(q, v, target_pos_m_, target_R_, twist, dt_s);
  q_ref_ = ref.q_rad;
  const double tau_s = params_.qd_ref_filter_s;
  qd_ref_ += (dt_s / (dt_s + tau_s)) * (ref.qd_rad_s - qd_ref_);
}

}  // namespace quadarm::wbc
