#pragma once
// The torque each arm joint needs to hold the arm (and a load in the hand) against gravity, and
// how fast it changes with the motion of the torso and the arm joints: what the reference
// governor needs to keep the hand out of poses that the motors can only just hold
// (wbc/manipulation_stack.cpp, plan/ee_governor.h).
//
// For arm joint i (axis a_i through p_i, world), the bodies distal of it (MuJoCo's subtree of its
// body, plus the load) have mass M_i and mass moment C_i; with R_i = C_i - M_i p_i the generalised
// gravity force is Q_i = a_i . (R_i x g), and the holding torque is -Q_i. Turning about a joint j
// distal of i (or i itself) at unit rate moves R_i by a_j x R_j; turning the subtree of i as a
// whole (a joint proximal of i, or the trunk) turns both a_i and R_i. A translation of the trunk
// changes nothing. The rates are exact derivatives; tests/wbc/arm_holding_torque_test.cpp checks
// them, and the torques, against MuJoCo's gravity forces by finite differences.
#include <array>

#include <Eigen/Core>

#include "quadarm/model/robot_dynamics.h"
#include "quadarm/model/robot_model.h"

namespace quadarm::wbc {

struct ArmHoldingTorque {
  Eigen::Matrix<double, 6, 1> tau_Nm = Eigen::Matrix<double, 6, 1>::Zero();
  // d tau / d x, x = [trunk twist in v's coordinates (linear world, angular trunk frame); arm
  // joint rates]: the governor's coordinates (plan::EeGovernorInput::J), Nm per (m or rad).
  Eigen::Matrix<double, 6, 12> rate = Eigen::Matrix<double, 6, 12>::Zero();
};

class ArmHoldingTorqueModel {
 public:
  explicit ArmHoldingTorqueModel(const model::RobotModel& model);
  // At dyn's state (its MuJoCo data: joint axes, subtree masses and centres). load_kg at
  // load_pos_m (world), carried by the hand. Allocates nothing.
  void compute(const model::RobotDynamics& dyn, double load_kg, const Eigen::Vector3d& load_pos_m,
               ArmHoldingTorque& out) const;

 private:
  const model::RobotModel& model_;
  std::array<int, 6> joint_{};  // MuJoCo joint ids of arm j1..j6
  std::array<int, 6> body_{};   // their bodies
};

}  // namespace quadarm::wbc
