#pragma once
// Heading helpers shared by the trotting stack and the arm's target: the yaw of a rotation (its
// heading about world z) and the rotation of a heading.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace quadarm::wbc {

inline double yawOf(const Eigen::Matrix3d& R) {
  return std::atan2(R(1, 0), R(0, 0));
}

inline Eigen::Matrix3d yawMatrix(double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace quadarm::wbc
