#include "quadarm/wbc/loco_tasks.h"

namespace quadarm::wbc {

using control::kNumFeet;
using L = VarLayout;

void updateSwingFootTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                         const Contacts& contacts, const std::array<PointReference, kNumFeet>& refs,
                         const PointGains& gains, qp::Task& task) {
  updateSwingFootTask(dyn, v, contacts, refs, gains, {false, false, false, false},
                      Eigen::Matrix<double, 6, 1>::Zero(), task);
}

void updateSwingFootTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                         const Contacts& contacts, const std::array<PointReference, kNumFeet>& refs,
                         const PointGains& gains, const std::array<bool, kNumFeet>& trunk_relative,
                         const Eigen::Matrix<double, 6, 1>& trunk_vdot_planned, qp::Task& task) {
  task.A.setZero();
  task.b.setZero();
  for (int f = 0; f < kNumFeet; ++f) {
    if (contacts.stance[f]) continue;
    const Eigen::Vector3d vel = dyn.J_foot[f] * v;
    task.A.block<3, L::kNumVdot>(3 * f, 0) = dyn.J_foot[f];
    task.b.segment<3>(3 * f) = refs[f].acc_m_s2 + gains.kd * (refs[f].vel_m_s - vel) +
                               gains.kp * (refs[f].pos_m - dyn.foot_pos_m[f]) - dyn.Jdot_v_foot[f];
    if (trunk_relative[f]) {
      task.A.block<3, L::kBaseDofs>(3 * f, 0).setZero();
      task.b.segment<3>(3 * f) -= dyn.J_foot[f].leftCols<L::kBaseDofs>() * trunk_vdot_planned;
    }
  }
}

Eigen::Vector3d baseOrientationCommand(const model::RobotDynamics& dyn, const model::VectorV& v,
                                       const PoseReference& ref, const PoseGains& gains) {
  // Eq. (23) is the angular half of the base pose (21): the same commanded acceleration.
  Eigen::Matrix<double, 6, 1> twist;  // world frame
  twist.head<3>() = v.head<3>();
  twist.tail<3>() = dyn.base_R * v.segment<3>(3);
  return poseAcceleration(ref, gains, dyn.base_pos_m, dyn.base_R, twist).tail<3>();
}

void updateBaseOrientationTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                               const PoseReference& ref, const PoseGains& gains, qp::Task& task) {
  const Eigen::Vector3d alpha_world = baseOrientationCommand(dyn, v, ref, gains);
  task.A.setZero();
  task.A.block<3, 3>(0, 3).setIdentity();
  // d/dt (R^T w_world) = R^T wdot_world: the command in v's base-frame coordinates.
  task.b = dyn.base_R.transpose() * alpha_world;
}

Eigen::Vector3d comAccelerationCommand(const model::RobotDynamics& dyn,
                                       const PointReference& com_ref, const MomentumGains& gains) {
  return com_ref.acc_m_s2 + gains.kd_lin * (com_ref.vel_m_s - dyn.com_vel_m_s) +
         gains.kp_lin * (com_ref.pos_m - dyn.com_pos_m);
}

void updateCentroidalMomentumTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                                  const PointReference& com_ref, const MomentumGains& gains,
                                  qp::Task& task) {
  const double m = dyn.mass_kg;
  const double angular_scale = m * kMomentumRadius_m * kMomentumRadius_m;  // kg m^2
  const Eigen::Matrix<double, 6, 1> h_G = dyn.A_G * v;
  Eigen::Matrix<double, 6, 1> hdot_cmd;
  hdot_cmd.head<3>() = m * comAccelerationCommand(dyn, com_ref, gains);
  hdot_cmd.tail<3>() = -gains.kd_ang * h_G.tail<3>();
  task.A.setZero();
  task.A.leftCols<L::kNumVdot>() = dyn.A_G;
  task.b = hdot_cmd - dyn.Adot_G_v;
  task.A.topRows<3>() /= m;
  task.b.head<3>() /= m;
  task.A.bottomRows<3>() *= kMomentumAngularWeight / angular_scale;
  task.b.tail<3>() *= kMomentumAngularWeight / angular_scale;
}

void updateJointPdTask(const model::VectorQ& q, const model::VectorV& v, int first_joint, int count,
                       const Eigen::VectorXd& q_ref_rad, const Eigen::VectorXd& qd_ref_rad_s,
                       const PointGains& gains, qp::Task& task) {
  task.A.setZero();
  for (int i = 0; i < count; ++i) {
    const int j = first_joint + i;
    task.A(i, L::jointVdot(j)) = 1.0;
    task.b[i] =
        gains.kp * (q_ref_rad[i] - q[7 + j]) + gains.kd * (qd_ref_rad_s[i] - v[L::kBaseDofs + j]);
  }
}

}  // namespace quadarm::wbc
