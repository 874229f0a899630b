#pragma once
// Random robot states for the oracle tests: joints uniform within their limits (continuous joints
// in [-pi, pi]), a random base orientation and position, velocities ~ N(0, 1).
#include <random>

#include <Eigen/Geometry>

#include "quadarm/model/robot_dynamics.h"

namespace quadarm::test {

inline model::VectorQ randomConfiguration(const model::RobotModel& robot, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  model::VectorQ q;
  q.head<3>() << normal(rng), normal(rng), 0.5 + unit(rng);
  Eigen::Quaterniond quat(normal(rng), normal(rng), normal(rng), normal(rng));
  quat.normalize();
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  for (int j = 0; j < control::kNumJoints; ++j) {
    const auto& lim = robot.limits(j);
    const double lo = lim.position_limited ? lim.q_min_rad : -M_PI;
    const double hi = lim.position_limited ? lim.q_max_rad : M_PI;
    q[7 + j] = lo + (hi - lo) * unit(rng);
  }
  return q;
}

inline model::VectorV randomVelocity(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  model::VectorV v;
  for (int i = 0; i < control::kNv; ++i) v[i] = normal(rng);
  return v;
}

}  // namespace quadarm::test
