#include "quadarm/plan/arm_ik.h"

#include <algorithm>

#include "arm_kinematics.h"

namespace quadarm::plan {

using detail::kArm;
using detail::kArmQpos;

ArmIk::ArmIk(const model::RobotModel& model, const ArmIkSettings& settings)
    : model_(model), settings_(settings), data_(model::makeData(&model.mj())) {}

ArmIkResult ArmIk::solve(const Eigen::Matrix<double, control::kNq, 1>& q,
                         const Eigen::Vector3d& target_pos_m, const Eigen::Matrix3d& target_R) {
  mjData* d = data_.get();
  mju_copy(d->qpos, q.data(), control::kNq);
  ArmIkResult result;
  detail::HandPose hand;
  for (int it = 0; it <= settings_.max_iterations; ++it) {
    detail::handPose(model_, d, hand);
    const detail::Vector6d error = detail::poseError(target_pos_m, target_R, hand);
    result.position_error_m = error.head<3>().norm();
    result.orientation_error_rad = error.tail<3>().norm();
    result.iterations = it;
    result.converged = result.position_error_m <= settings_.position_tolerance_m &&
                       result.orientation_error_rad <= settings_.orientation_tolerance_rad;
    if (result.converged || it == settings_.max_iterations) break;

    ArmVector dq = detail::dampedLeastSquares(hand.J, error, settings_.damping);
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
