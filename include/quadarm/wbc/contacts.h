#pragma once
// Which feet are on the ground this tick, and the ground's normal under each (world frame).
#include <array>

#include <Eigen/Core>

#include "quadarm/control/robot_state.h"

namespace quadarm::wbc {

struct Contacts {
  std::array<bool, control::kNumFeet> stance{true, true, true, true};
  std::array<Eigen::Vector3d, control::kNumFeet> normal{
      Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
      Eigen::Vector3d::UnitZ()};
};

}  // namespace quadarm::wbc
