#include "quadarm/wbc/stand_controller.h"

namespace quadarm::wbc {

using control::kFirstArmJoint;
using control::kNumJoints;

StandController::StandController(const model::RobotModel& model, const StandGains& gains)
    : model_(model), dyn_(model), gains_(gains) {}

void StandController::reset(const control::RobotState&) {
  counters_ = control::ControllerCounters{};
}

void StandController::compute(const control::RobotState& state, const control::OperatorCommand&,
                              control::JointCommand& command) {
  if (guardNonFiniteState(state, counters_, command)) return;
  const model::VectorQ q = model::withUnitQuaternion(state.q);
  dyn_.update(q, state.v);

  // Gravity feed-forward: tau = h_j - J_cj^T lambda with each foot carrying a quarter of the
  // weight straight up (eq. 8 with vdot = 0).
  const double foot_load_N = dyn_.mass_kg * 9.81 / control::kNumFeet;
  model::VectorV generalized = dyn_.h;
  for (int f = 0; f < control::kNumFeet; ++f) {
    generalized -= dyn_.J_foot[f].row(2).transpose() * foot_load_N;
  }
  command.tau_ff_Nm = generalized.tail<kNumJoints>();
  command.q_ref_rad = model_.standPose().tail<kNumJoints>();
  command.qd_ref_rad_s.setZero();
  for (int j = 0; j < kNumJoints; ++j) {
    const bool arm = j >= kFirstArmJoint;
    command.kp_Nm_rad[j] = arm ? gains_.kp_arm_Nm_rad : gains_.kp_leg_Nm_rad;
    command.kd_Nm_s_rad[j] = arm ? gains_.kd_arm_Nm_s_rad : gains_.kd_leg_Nm_s_rad;
  }
}

}  // namespace quadarm::wbc
