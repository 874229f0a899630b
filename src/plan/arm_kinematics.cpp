#include "arm_kinematics.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace quadarm::plan::detail {

void handPose(const model::RobotModel& model, mjData* d, HandPose& hand) {
  const mjModel& m = model.mj();
  mj_kinematics(&m, d);
  const int ee = model.eeSite();
  hand.pos_m = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * ee);
  hand.R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * ee);
  for (int j = 0; j < kArm; ++j) {
    const int id = kArmMjJoint + j;
    const Eigen::Map<const Eigen::Vector3d> axis(d->xaxis + 3 * id);
    const Eigen::Map<const Eigen::Vector3d> anchor(d->xanchor + 3 * id);
    hand.J.col(j).head<3>() = axis.cross(hand.pos_m - anchor);
    hand.J.col(j).tail<3>() = axis;
  }
}

Vector6d poseError(const Eigen::Vector3d& target_pos_m, const Eigen::Matrix3d& target_R,
                   const HandPose& hand) {
  Vector6d e;
  e.head<3>() = target_pos_m - hand.pos_m;
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(target_R * hand.R.transpose()));
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

Eigen::Matrix<double, kArm, 1> dampedLeastSquares(const ArmJacobian& J, const Vector6d& b,
                                                  double damping) {
  const Eigen::Matrix<double, 6, 6> JJt =
      J * J.transpose() + damping * Eigen::Matrix<double, 6, 6>::Identity();
  return J.transpose() * JJt.ldlt().solve(b);
}

}  // namespace quadarm::plan::detail
