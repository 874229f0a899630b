#include "quadarm/wbc/tasks.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace quadarm::wbc {

using L = VarLayout;
using control::kNumFeet;
using control::kNumJoints;

Eigen::Vector3d orientationError(const Eigen::Matrix3d& R_ref, const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R_ref * R.transpose());
  return aa.angle() * aa.axis();
}

Eigen::Matrix<double, 6, 1> poseAcceleration(const PoseReference& ref, const PoseGains& gains,
                                             const Eigen::Vector3d& pos, const Eigen::Matrix3d& R,
                                             const Eigen::Matrix<double, 6, 1>& twist) {
  Eigen::Matrix<double, 6, 1> acc;
  acc.head<3>() = ref.acc_m_s2 + gains.kd_lin * (ref.vel_m_s - twist.head<3>()) +
                  gains.kp_lin * (ref.pos_m - pos);
  acc.tail<3>() = ref.alpha_rad_s2 + gains.kd_ang * (ref.omega_rad_s - twist.tail<3>()) +
                  gains.kp_ang * orientationError(ref.R, R);
  return acc;
}

qp::Task makeTask(const char* name, int equality_rows, int inequality_rows) {
  qp::Task t;
  t.name = name;
  t.A = Eigen::MatrixXd::Zero(equality_rows, L::kSize);
  t.b = Eigen::VectorXd::Zero(equality_rows);
  t.D = Eigen::MatrixXd::Zero(inequality_rows, L::kSize);
  t.f = Eigen::VectorXd::Zero(inequality_rows);
  return t;
}

void updateDynamicsTask(const model::RobotDynamics& dyn, qp::Task& task) {
  task.A.leftCols<L::kNumVdot>() = dyn.M.topRows<kDynamicsRows>();
  for (int f = 0; f < kNumFeet; ++f) {
    task.A.middleCols<3>(L::forceStart(f)) = -dyn.J_foot[f].leftCols<kDynamicsRows>().transpose();
  }
  task.b = -dyn.h.head<kDynamicsRows>();
}

void updateContactTask(const model::RobotDynamics& dyn, const Contacts& contacts, qp::Task& task) {
  task.A.setZero();
  task.b.setZero();
  for (int f = 0; f < kNumFeet; ++f) {
    if (!contacts.stance[f]) continue;  // swing foot: 0 = 0
    task.A.block<3, L::kNumVdot>(3 * f, L::kVdotStart) = dyn.J_foot[f];
    task.b.segment<3>(3 * f) = -dyn.Jdot_v_foot[f];
  }
}

void updateFrictionTask(const Contacts& contacts, const FrictionParams& params, qp::Task& task) {
  task.D.setZero();
  for (int f = 0; f < kNumFeet; ++f) {
    const int row = kFrictionRowsPerFoot * f;
    const int col = L::forceStart(f);
    if (!contacts.stance[f]) {
      // Swing: -0 <= lambda <= 0, as +-I rows.
      task.D.block<3, 3>(row, col).setIdentity();
      task.D.block<3, 3>(row + 3, col) = -Eigen::Matrix3d::Identity();
      task.f.segment<kFrictionRowsPerFoot>(row).setZero();
      continue;
    }
    const Eigen::Vector3d n = contacts.normal[f].normalized();
    // Tangents: any orthonormal pair perpendicular to n.
    const Eigen::Vector3d helper =
        std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d t1 = n.cross(helper).normalized();
    const Eigen::Vector3d t2 = n.cross(t1);
    const double mu = params.mu;
    task.D.block<1, 3>(row + 0, col) = -n.transpose();  // -n.f <= -f_min
    task.D.block<1, 3>(row + 1, col) = (t1 - mu * n).transpose();
    task.D.block<1, 3>(row + 2, col) = (-t1 - mu * n).transpose();
    task.D.block<1, 3>(row + 3, col) = (t2 - mu * n).transpose();
    task.D.block<1, 3>(row + 4, col) = (-t2 - mu * n).transpose();
    task.D.block<1, 3>(row + 5, col) = n.transpose();  // n.f <= f_max
    task.f.segment<kFrictionRowsPerFoot>(row) << -params.f_min_N, 0, 0, 0, 0, params.f_max_N;
  }
}

void updateTorqueLimitTask(const model::RobotDynamics& dyn, qp::Task& task) {
  // tau = S y + h_j with S = [M_j, -J_cj^T].
  auto upper = task.D.topRows<kNumJoints>();
  upper.leftCols<L::kNumVdot>() = dyn.M.bottomRows<kNumJoints>();
  for (int f = 0; f < kNumFeet; ++f) {
    upper.middleCols<3>(L::forceStart(f)) = -dyn.J_foot[f].rightCols<kNumJoints>().transpose();
  }
  task.D.bottomRows<kNumJoints>() = -task.D.topRows<kNumJoints>();
  const model::RobotModel& model = dyn.model();
  for (int j = 0; j < kNumJoints; ++j) {
    const double tau_max = model.limits(j).tau_max_Nm;
    const double h_j = dyn.h[L::kBaseDofs + j];
    task.f[j] = tau_max - h_j;
    task.f[kNumJoints + j] = tau_max + h_j;
  }
}

void updateJointLimitTask(const model::RobotModel& model, const model::VectorQ& q,
                          const model::VectorV& v, const JointLimitParams& params, qp::Task& task) {
  const double dt = params.lookahead_k * params.control_dt_s;
  task.D.setZero();
  for (int j = 0; j < kNumJoints; ++j) {
    const model::JointLimits& lim = model.limits(j);
    const double qj = q[7 + j];
    const double qdj = v[L::kBaseDofs + j];
    // Speed limits reached within dt.
    double upper = (lim.qd_max_rad_s - qdj) / dt;
    double lower = (-lim.qd_max_rad_s - qdj) / dt;
    if (lim.position_limited) {
      // q + qd dt + qdd dt^2 / 2 stays inside [q_min, q_max] (eq. 14-15).
      upper = std::min(upper, 2.0 / (dt * dt) * (lim.q_max_rad - qj - qdj * dt));
      lower = std::max(lower, 2.0 / (dt * dt) * (lim.q_min_rad - qj - qdj * dt));
    }
    task.D(j, L::jointVdot(j)) = 1.0;
    task.f[j] = upper;
    task.D(kNumJoints + j, L::jointVdot(j)) = -1.0;
    task.f[kNumJoints + j] = -lower;
  }
}

void updateEndEffectorTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                           const PoseReference& ref, const PoseGains& gains, qp::Task& task) {
  const Eigen::Matrix<double, 6, 1> twist = dyn.J_ee * v;
  task.A.leftCols<L::kNumVdot>() = dyn.J_ee;
  task.b = poseAcceleration(ref, gains, dyn.ee_pos_m, dyn.ee_R, twist) - dyn.Jdot_v_ee;
}

void updateBasePoseTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                        const PoseReference& ref, const PoseGains& gains, qp::Task& task) {
  Eigen::Matrix<double, 6, 1> twist;  // world frame
  twist.head<3>() = v.head<3>();
  twist.tail<3>() = dyn.base_R * v.segment<3>(3);
  const Eigen::Matrix<double, 6, 1> acc =
      poseAcceleration(ref, gains, dyn.base_pos_m, dyn.base_R, twist);
  task.A.setZero();
  task.A.leftCols<6>().setIdentity();
  task.b.head<3>() = acc.head<3>();
  // d/dt (R^T w_world) = R^T wdot_world: the angular command in base axes.
  task.b.tail<3>() = dyn.base_R.transpose() * acc.tail<3>();
}

void updateRegularisationTask(const RegularisationWeights& weights, const model::VectorQ& q,
                              const model::VectorV& v, const model::VectorQ& posture,
                              qp::Task& task) {
  task.A.setZero();
  task.A.diagonal().head<L::kNumVdot>().setConstant(weights.vdot);
  task.A.diagonal().tail<L::kNumForces>().setConstant(weights.force);
  task.b.setZero();
  for (int j = 0; j < kNumJoints; ++j) {
    const double qdd =
        weights.posture_kp * (posture[7 + j] - q[7 + j]) - weights.posture_kd * v[L::kBaseDofs + j];
    task.b[L::jointVdot(j)] = weights.vdot * qdd;
  }
}

void copyRowsInto(std::initializer_list<const qp::Task*> parts, qp::Task& level) {
  int eq = 0, ineq = 0;
  for (const qp::Task* t : parts) {
    level.A.middleRows(eq, t->A.rows()) = t->A;
    level.b.segment(eq, t->b.size()) = t->b;
    level.D.middleRows(ineq, t->D.rows()) = t->D;
    level.f.segment(ineq, t->f.size()) = t->f;
    eq += static_cast<int>(t->A.rows());
    ineq += static_cast<int>(t->D.rows());
  }
}

}  // namespace quadarm::wbc
