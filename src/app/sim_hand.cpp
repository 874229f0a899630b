#include "quadarm/app/sim_hand.h"

#include <stdexcept>

namespace quadarm::app {

SimHand::SimHand(const sim::Simulation& sim) : sim_(sim), data_(model::makeData(&sim.mjmodel())) {
  site_ = mj_name2id(&sim.mjmodel(), mjOBJ_SITE, "ee");
  if (site_ < 0) {
    throw std::invalid_argument("SimHand: expected a site 'ee' in the simulated model, found none");
  }
}

Eigen::Vector3d SimHand::position() {
  const mjModel& m = sim_.mjmodel();
  const mjData& d = sim_.mjdata();
  mju_copy(data_->qpos, d.qpos, m.nq);
  mju_copy(data_->mocap_pos, d.mocap_pos, 3 * m.nmocap);
  mju_copy(data_->mocap_quat, d.mocap_quat, 4 * m.nmocap);
  mj_kinematics(&m, data_.get());
  return Eigen::Vector3d(data_->site_xpos + 3 * site_);
}

}  // namespace quadarm::app
