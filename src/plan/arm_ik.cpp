#include "quadarm/plan/arm_ik.h"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace quadarm::plan {
namespace {

constexpr int kArm = control::kNumArmJoints;
constexpr int kArmQpos = 7 + control::kFirstArmJoint;  // first arm entry of q
constexpr int kArmDof = 6 + control::kFirstArmJoint;   // first arm entry of v

Eigen::Vector3d rotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

ArmIk::ArmIk(const model::RobotModel& model, const ArmIkSettings& settings)
    : model_(model), settings_(settings), data_(model::makeData(&model.mj())) {}

ArmIkResult ArmIk::solve(const Eigen::Matrix<double, control::kNq, 1>& q,
                         const Eigen::Vector3d& target_pos_m, const Eigen::Matrix3d& target_R) {
  const mjModel& m = model_.mj();
  mjData* d = data_.get();
  mju_copy(d->qpos, q.data(), control::kNq);
  ArmIkResult result;
  const int ee = model_.eeSite();
  for (int it = 0; it <= settings_.max_iterations; ++it) {
    mj_kinematics(&m, d);
    mj_comPos(&m, d);  // mj_jac needs the CoM frames
    const Eigen::Vector3d pos(d->site_xpos + 3 * ee);
    const Eigen::Matrix3d R =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * ee);
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = target_pos_m - pos;
    error.tail<3>() = rotationVector(target_R * R.transpose());
    result.position_error_m = error.head<3>().norm();
    result.orientation_error_rad = error.tail<3>().norm();
    result.iterations = it;
    result.converged = result.position_error_m <= settings_.position_tolerance_m &&
                       result.orientation_error_rad <= settings_.orientation_tolerance_rad;
    if (result.converged || it == settings_.max_iterations) break;

    mj_jacSite(&m, d, jacp_.data(), jacr_.data(), ee);
    Eigen::Matrix<double, 6, kArm> J;
    J.topRows<3>() = jacp_.middleCols<kArm>(kArmDof);
    J.bottomRows<3>() = jacr_.middleCols<kArm>(kArmDof);
    // dq = J^T (J J^T + lambda^2 I)^-1 e
    const Eigen::Matrix<double, 6, 6> JJt =
        J * J.transpose() + settings_.damping * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, kArm, 1> dq = J.transpose() * JJt.ldlt().solve(error);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > settings_.max_step_rad) dq *= settings_.max_step_rad / largest;
    for (int j = 0; j < kArm; ++j) {
      double& qj = d->qpos[kArmQpos + j];
      qj += dq[j];
      const model::JointLimits& lim = model_.limits(control::kFirstArmJoint + j);
      if (lim.position_limited) qj = std::clamp(qj, lim.q_min_rad, lim.q_max_rad);
    }
  }
  for (int j = 0; j < kArm; ++j) result.q_rad[j] = d->qpos[kArmQpos + j];
  return result;
}

}  // namespace quadarm::plan
