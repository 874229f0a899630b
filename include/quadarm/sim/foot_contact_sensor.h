#pragma once
// Simulated foot contact sensors (issue 11: blind trotting sees what a real robot senses). Each
// foot reads the normal force MuJoCo's contacts put on its sphere, plus Gaussian noise, and
// switches to "in contact" above a threshold. The reading is taken at the end of each control
// period and delivered with the next one: the controller sees it one control period late, as it
// would see a sensor sampled by the previous bus cycle. Deterministic for a given seed.
#include <array>
#include <random>

#include <mujoco/mujoco.h>

#include "quadarm/control/robot_state.h"

namespace quadarm::sim {

struct FootContactSensorParams {
  double threshold_N = 20.0;  // a foot is in contact above this normal force
  double noise_N = 2.0;       // standard deviation of the force reading's noise
  unsigned seed = 1;
};

class FootContactSensor {
 public:
  // foot_geoms: the feet's sphere geoms, FL, FR, HL, HR.
  FootContactSensor(const FootContactSensorParams& params,
                    const std::array<int, control::kNumFeet>& foot_geoms);

  // At the start of a run: the first reading is taken now and delivered at once.
  void reset(const mjModel& m, const mjData& d);
  // At the end of a control period: the pending reading is delivered, a new one taken.
  void sample(const mjModel& m, const mjData& d);
  // Writes the delivered reading into the state (contact_sensed, foot_contact, foot_force_N).
  void fill(control::RobotState& state) const;

  // The normal force on a geom summed over its contacts now (N), without noise.
  static double normalForce_N(const mjModel& m, const mjData& d, int geom);

 private:
  void read(const mjModel& m, const mjData& d, std::array<double, control::kNumFeet>& force_N);

  FootContactSensorParams params_;
  std::array<int, control::kNumFeet> foot_geoms_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::array<double, control::kNumFeet> pending_N_{}, delivered_N_{};
};

}  // namespace quadarm::sim
