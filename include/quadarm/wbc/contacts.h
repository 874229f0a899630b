#pragma once
// The contact schedule of one tick: which feet are on the ground, the ground's normal under each
// (world frame), and how much of the full normal-force bound each may carry (1 in stance; a gait
// ramps it around lift-off and touchdown so that torques change smoothly).
#include <array>

#include <Eigen/Core>

#include "quadarm/control/robot_state.h"

namespace quadarm::wbc {

struct Contacts {
  std::array<bool, control::kNumFeet> stance{true, true, true, true};
  std::array<Eigen::Vector3d, control::kNumFeet> normal{
      Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
      Eigen::Vector3d::UnitZ()};
  std::array<double, control::kNumFeet> force_max_scale{1.0, 1.0, 1.0, 1.0};
  // The foot's friction coefficient as a fraction of FrictionParams::mu, in (0, 1]: less where
  // the ground's normal is not known (a blind foot on a ramp's edge may stand on ground tilted
  // from the normal given here, and its true cone is narrower about that normal).
  std::array<double, control::kNumFeet> mu_scale{1.0, 1.0, 1.0, 1.0};
};

}  // namespace quadarm::wbc
