#pragma once
// The command every controller falls back to when it cannot trust its input (a state with NaN or
// inf): no feed-forward torque, no position reference, only joint damping, which bleeds energy
// out of the robot without ever pushing it anywhere.
#include "quadarm/control/controller.h"
#include "quadarm/control/joint_command.h"

namespace quadarm::wbc {

inline constexpr double kSafeDamping_Nm_s_rad = 2.0;

inline void writeSafeCommand(control::JointCommand& command) {
  command.tau_ff_Nm.setZero();
  command.q_ref_rad.setZero();
  command.qd_ref_rad_s.setZero();
  command.kp_Nm_rad.setZero();
  command.kd_Nm_s_rad.setConstant(kSafeDamping_Nm_s_rad);
}

// Every controller's first step: a state with NaN or inf gets the safe command and is counted.
// Returns true when it did so (the tick is over).
inline bool guardNonFiniteState(const control::RobotState& state,
                                control::ControllerCounters& counters,
                                control::JointCommand& command) {
  if (control::isFinite(state)) return false;
  ++counters.nonfinite_state_ticks;
  writeSafeCommand(command);
  return true;
}

}  // namespace quadarm::wbc
