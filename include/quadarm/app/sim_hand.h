#pragma once
// The hand's position in the simulation: MuJoCo's `ee` site on the simulated model at the
// simulation's joint positions now. An oracle independent of the controller's model, for the
// chicken-head metrics (docs/metrics.md).
//
// The simulation's own mjData holds the kinematics of its last physics step's start (mj_step runs
// them before it integrates), one physics step behind its qpos, so the site is recomputed here:
// one mj_kinematics pass on a scratch mjData of the simulation's model, the simulation untouched.
#include <Eigen/Core>

#include "quadarm/model/mujoco_handles.h"
#include "quadarm/sim/simulation.h"

namespace quadarm::app {

class SimHand {
 public:
  // Throws std::invalid_argument when the simulated model has no site `ee`. `sim` must outlive
  // this object.
  explicit SimHand(const sim::Simulation& sim);
  // The `ee` site's world position (m) at the simulation's qpos now. Allocates nothing.
  Eigen::Vector3d position();

 private:
  const sim::Simulation& sim_;
  model::MjDataPtr data_;
  int site_ = -1;
};

}  // namespace quadarm::app
