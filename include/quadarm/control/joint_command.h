#pragma once
// What a controller sends to the joints, held constant until the next control tick (zero-order
// hold). The driver (the simulation loop, or a motor driver on hardware) applies, at its own rate:
//   tau_applied = tau_ff + kp (q_ref - q) + kd (qd_ref - qd)
// per joint, then clips to the joint's torque limit. A joint with kp = kd = 0 is pure torque
// control.
#include <Eigen/Core>

#include "quadarm/control/robot_state.h"

namespace quadarm::control {

struct JointCommand {
  using JointVector = Eigen::Matrix<double, kNumJoints, 1>;
  JointVector tau_ff_Nm = JointVector::Zero();
  JointVector q_ref_rad = JointVector::Zero();
  JointVector qd_ref_rad_s = JointVector::Zero();
  JointVector kp_Nm_rad = JointVector::Zero();
  JointVector kd_Nm_s_rad = JointVector::Zero();

  // Torque the driver applies for a measured joint position and velocity, before clipping.
  JointVector torqueAt(const JointVector& q_rad, const JointVector& qd_rad_s) const {
    return tau_ff_Nm + kp_Nm_rad.cwiseProduct(q_ref_rad - q_rad) +
           kd_Nm_s_rad.cwiseProduct(qd_ref_rad_s - qd_rad_s);
  }
};

}  // namespace quadarm::control
