#include "quadarm/sim/foot_contact_sensor.h"

#include <stdexcept>
#include <string>

namespace quadarm::sim {

FootContactSensor::FootContactSensor(const FootContactSensorParams& params,
                                     const std::array<int, control::kNumFeet>& foot_geoms)
    : params_(params), foot_geoms_(foot_geoms), rng_(params.seed) {
  if (!(params.threshold_N >= 0.0) || !(params.noise_N >= 0.0)) {
    throw std::invalid_argument(
        "FootContactSensorParams: expected threshold_N >= 0 and noise_N >= 0, got " +
        std::to_string(params.threshold_N) + " and " + std::to_string(params.noise_N));
  }
}

double FootContactSensor::normalForce_N(const mjModel& m, const mjData& d, int geom) {
  double sum = 0.0;
  mjtNum wrench[6];  // contact frame: normal first
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    if (c.geom1 != geom && c.geom2 != geom) continue;
    mj_contactForce(&m, &d, i, wrench);
    sum += wrench[0];
  }
  return sum;
}

void FootContactSensor::read(const mjModel& m, const mjData& d,
                             std::array<double, control::kNumFeet>& force_N) {
  for (int f = 0; f < control::kNumFeet; ++f) {
    force_N[f] = normalForce_N(m, d, foot_geoms_[f]) + params_.noise_N * noise_(rng_);
  }
}

void FootContactSensor::reset(const mjModel& m, const mjData& d) {
  rng_.seed(params_.seed);
  noise_.reset();
  read(m, d, pending_N_);
  delivered_N_ = pending_N_;
}

void FootContactSensor::sample(const mjModel& m, const mjData& d) {
  delivered_N_ = pending_N_;
  read(m, d, pending_N_);
}

void FootContactSensor::fill(control::RobotState& state) const {
  state.contact_sensed = true;
  for (int f = 0; f < control::kNumFeet; ++f) {
    state.foot_force_N[f] = delivered_N_[f];
    state.foot_contact[f] = delivered_N_[f] > params_.threshold_N;
  }
}

}  // namespace quadarm::sim
