#pragma once
// Inverse kinematics of the arm alone: the six arm joint angles that put the end effector at a
// world pose for a given base pose (legs at any fixed angles; they do not move the arm).
// Damped least squares on the arm's 6x6 Jacobian, warm-started from a seed, joint limits
// respected by clamping each step, iterated to convergence. Used to tell whether a target is
// inside the arm's fixed-base reach (app/tracking_metrics); the per-tick, rate-limited tracker of
// the loco-manipulation mode (eq. 27) is ArmTrackingIk (plan/arm_tracking_ik.h).
#include <Eigen/Core>

#include "quadarm/model/robot_model.h"

namespace quadarm::plan {

using ArmVector = Eigen::Matrix<double, control::kNumArmJoints, 1>;

struct ArmIkSettings {
  int max_iterations = 100;
  double damping = 1e-3;  // DLS damping lambda^2 (m^2)
  double position_tolerance_m = 1e-4;
  double orientation_tolerance_rad = 1e-3;
  double max_step_rad = 0.2;  // per iteration and joint
};

struct ArmIkResult {
  ArmVector q_rad = ArmVector::Zero();
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int iterations = 0;
  bool converged = false;  // both errors within tolerance
};

class ArmIk {
 public:
  explicit ArmIk(const model::RobotModel& model, const ArmIkSettings& settings = {});

  // q: a full configuration (25) giving the base pose and the leg angles; its arm angles are the
  // seed. Allocates nothing.
  ArmIkResult solve(const Eigen::Matrix<double, control::kNq, 1>& q,
                    const Eigen::Vector3d& target_pos_m, const Eigen::Matrix3d& target_R);

 private:
  const model::RobotModel& model_;
  ArmIkSettings settings_;
  model::MjDataPtr data_;
  Eigen::Matrix<double, 3, control::kNv, Eigen::RowMajor> jacp_, jacr_;
};

}  // namespace quadarm::plan
