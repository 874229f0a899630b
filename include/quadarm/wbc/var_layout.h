#pragma once
// The one definition of the whole-body controller's decision vector (METHOD.md):
//   y = [vdot (24); lambda_FL (3); lambda_FR (3); lambda_HL (3); lambda_HR (3)]   in R^36
// vdot follows v's convention (eq. 1); each lambda is the contact force on that foot, world
// frame (N). All four feet always have their columns: a swing foot's force is bounded to zero, so
// the problem's shape never changes with the gait.
#include <Eigen/Core>

#include "quadarm/control/robot_state.h"

namespace quadarm::wbc {

struct VarLayout {
  static constexpr int kNumVdot = control::kNv;             // 24
  static constexpr int kNumForces = 3 * control::kNumFeet;  // 12
  static constexpr int kSize = kNumVdot + kNumForces;       // 36
  static constexpr int kVdotStart = 0;
  static constexpr int kForceStart = kNumVdot;
  static constexpr int kBaseDofs = 6;                // floating-base rows of v
  static constexpr int kJointVdotStart = kBaseDofs;  // first joint acceleration
  static constexpr int forceStart(int foot) { return kForceStart + 3 * foot; }
  static constexpr int jointVdot(int joint) { return kJointVdotStart + joint; }

  // Views into y (writable when y is): vdot(y), force(y, foot), forces(y).
  template <typename Vector>
  static auto vdot(Vector&& y) {
    return y.template segment<kNumVdot>(kVdotStart);
  }
  template <typename Vector>
  static auto force(Vector&& y, int foot) {
    return y.template segment<3>(forceStart(foot));
  }
  template <typename Vector>
  static auto forces(Vector&& y) {
    return y.template segment<kNumForces>(kForceStart);
  }
};

using VectorY = Eigen::Matrix<double, VarLayout::kSize, 1>;

}  // namespace quadarm::wbc
