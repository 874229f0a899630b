#pragma once
// The end-effector reference of the paper's manipulation mode: a world-frame pose integrated from
// 6-D velocity commands (the joystick), with its position clamped to a box around where
// manipulation began (the paper: without a bound the torso follows the hand until the robot falls).
#include <Eigen/Core>

namespace quadarm::plan {

struct EeReferenceLimits {
  // Half extents of the allowed box around the start position, world axes (m).
  Eigen::Vector3d box_half_extent_m{0.35, 0.30, 0.30};
  double min_height_m = 0.02;  // the reference never goes below this height above z = 0 (m)
};

class EeReference {
 public:
  explicit EeReference(const EeReferenceLimits& limits = {}) : limits_(limits) {}

  // Starts from the measured pose.
  void reset(const Eigen::Vector3d& pos_m, const Eigen::Matrix3d& R);

  // Integrates a world twist [linear m/s; angular rad/s] over dt_s. Where the box stops the
  // position, that axis' reference velocity is zero, so the reference never runs ahead of itself.
  void integrate(const Eigen::Matrix<double, 6, 1>& twist, double dt_s);

  const Eigen::Vector3d& pos_m() const { return pos_; }
  const Eigen::Matrix3d& R() const { return R_; }
  const Eigen::Vector3d& vel_m_s() const { return vel_; }
  const Eigen::Vector3d& omega_rad_s() const { return omega_; }
  const Eigen::Vector3d& start_m() const { return start_; }
  // True when the last integrate() was stopped by the box on some axis.
  bool atBound() const { return at_bound_; }

 private:
  EeReferenceLimits limits_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pos_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d vel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();
  bool at_bound_ = false;
};

}  // namespace quadarm::plan
