#pragma once
// The arm's kinematics shared by the one-shot IK (ArmIk) and the per-tick tracker
// (ArmTrackingIk), private to src/plan/: the hand's world pose and its 6x6 arm Jacobian from one
// mj_kinematics pass, the pose error and the damped least-squares solve.
#include <Eigen/Core>

#include "quadarm/model/robot_model.h"

namespace quadarm::plan::detail {

inline constexpr int kArm = control::kNumArmJoints;
inline constexpr int kArmQpos = 7 + control::kFirstArmJoint;     // first arm entry of q
inline constexpr int kArmDof = 6 + control::kFirstArmJoint;      // first arm entry of v
inline constexpr int kArmMjJoint = 1 + control::kFirstArmJoint;  // MuJoCo id of j1 (0: free)

using ArmJacobian = Eigen::Matrix<double, 6, kArm>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The hand (site `ee`) in the world frame.
struct HandPose {
  Eigen::Vector3d pos_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world <- ee
  // Rows [linear at the site (world); angular (world)], columns arm j1..j6: every arm joint is a
  // hinge, so column j is [a_j x (p - p_j); a_j] with a_j, p_j its world axis and anchor. This
  // needs mj_kinematics alone (no mj_comPos, no mj_jac over all 24 dofs).
  ArmJacobian J = ArmJacobian::Zero();
};

// Runs mj_kinematics on d's qpos and reads the hand's pose and arm Jacobian. No allocation.
void handPose(const model::RobotModel& model, mjData* d, HandPose& hand);

// [position error (m); rotation vector of R_target R^T (rad)], world frame. The rotation vector's
// angle is in [0, pi]: a hand turning past half a turn is driven the short way round.
Vector6d poseError(const Eigen::Vector3d& target_pos_m, const Eigen::Matrix3d& target_R,
                   const HandPose& hand);

// x = J^T (J J^T + damping I)^-1 b: the damped least-squares solution of J x = b.
Eigen::Matrix<double, kArm, 1> dampedLeastSquares(const ArmJacobian& J, const Vector6d& b,
                                                  double damping);

}  // namespace quadarm::plan::detail
