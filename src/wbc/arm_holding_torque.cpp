#include "quadarm/wbc/arm_holding_torque.h"

#include <Eigen/Geometry>

#include "quadarm/control/robot_state.h"

namespace quadarm::wbc {

ArmHoldingTorqueModel::ArmHoldingTorqueModel(const model::RobotModel& model) : model_(model) {
  // RobotModel checked the layout: the free joint first, then the 18 hinges in order.
  for (int i = 0; i < 6; ++i) {
    joint_[i] = 1 + control::kFirstArmJoint + i;
    body_[i] = model.mj().jnt_bodyid[joint_[i]];
  }
}

void ArmHoldingTorqueModel::compute(const model::RobotDynamics& dyn, double load_kg,
                                    const Eigen::Vector3d& load_pos_m,
                                    ArmHoldingTorque& out) const {
  const mjModel& m = model_.mj();
  const mjData& d = dyn.mjdata();
  const Eigen::Vector3d g(m.opt.gravity[0], m.opt.gravity[1], m.opt.gravity[2]);
  std::array<Eigen::Vector3d, 6> axis, lever;  // a_i and R_i
  for (int i = 0; i < 6; ++i) {
    const double mass = m.body_subtreemass[body_[i]] + load_kg;
    const Eigen::Vector3d com(d.subtree_com + 3 * body_[i]);
    const Eigen::Vector3d anchor(d.xanchor + 3 * joint_[i]);
    axis[i] = Eigen::Vector3d(d.xaxis + 3 * joint_[i]);
    lever[i] = m.body_subtreemass[body_[i]] * com + load_kg * load_pos_m - mass * anchor;
  }
  out.rate.setZero();
  const Eigen::Matrix3d& R_base = dyn.base_R;
  for (int i = 0; i < 6; ++i) {
    out.tau_Nm[i] = -axis[i].dot(lever[i].cross(g));
    // The subtree of i turned as a whole at unit rate about w (through any point).
    const auto turnWhole = [&](const Eigen::Vector3d& w) {
      return -(w.cross(axis[i]).dot(lever[i].cross(g)) + axis[i].dot(w.cross(lever[i]).cross(g)));
    };
    for (int k = 0; k < 3; ++k) out.rate(i, 3 + k) = turnWhole(R_base.col(k));
    for (int j = 0; j < 6; ++j) {
      out.rate(i, 6 + j) =
          j < i ? turnWhole(axis[j]) : -axis[i].dot(axis[j].cross(lever[j]).cross(g));
    }
  }
}

}  // namespace quadarm::wbc
