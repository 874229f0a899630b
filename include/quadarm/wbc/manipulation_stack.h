#pragma once
// Manipulation mode's stack (paper section 3.1, Table 1), on the whole-body core's levels:
//   safe_set:     the base stays in a height band, within a tilt limit, and with its CoM over the
//                 support polygon (inequalities above the end effector: the torso adapts to the
//                 hand, but never tips);
//   end_effector: pose (19), reference from the governor, with integral action;
//   base_pose:    pose (21), reference = the pose when manipulation began, beside the arm's
//                 joint accelerations at a small weight (damped least squares near a singular
//                 arm, docs/wbc.md): 12 rows.
// When the end effector runs out of reach, end_effector takes the base's freedom and the torso
// adapts (Fig. 3-4), inside the safe set.
//
// Integral action on the hand: an unmodelled load (a payload the model does not know) leaves a
// steady error e with a PD alone (Kp e = the load's acceleration). The task's commanded
// acceleration adds Ki * integral(e dt), with the integral clamped to what ee_integral_max allows,
// held while the controller is in its fallback, and leaking with ee_integral_leak_s, so it neither
// winds up nor fights the operator: the governor keeps the reference within a few cm of the hand.
#include <vector>

#include "quadarm/plan/ee_governor.h"
#include "quadarm/wbc/arm_holding_torque.h"
#include "quadarm/wbc/whole_body_core.h"

namespace quadarm::wbc {

struct ManipulationConfig : CoreConfig {
  ManipulationConfig();  // the regularisation's force_continuity at 0.98, as the trot's
  PoseGains ee_gains{2000.0, 90.0, 1000.0, 75.0};
  PoseGains base_gains{400.0, 100.0, 400.0, 100.0};
  double ee_ki_lin = 15000.0;          // 1/s^3; Routh: stable while < kp * kd
  double ee_ki_ang = 15000.0;          // 1/s^3
  double ee_integral_max_m_s2 = 30.0;  // the integral term's largest linear acceleration
  double ee_integral_max_rad_s2 = 30.0;
  double ee_integral_leak_s = 5.0;  // the integral decays with this time constant
  // The trunk's yaw stays within 0.35 rad of where manipulation began, it tilts and yaws at up
  // to 0.4 rad/s, and it rises or sinks at up to 0.25 m/s (tasks.h, SafeSetParams): the torso
  // adapts at two to three times the share the governor plans for it (ee_limits' torso speeds),
  // not faster.
  SafeSetParams safe_set{.yaw_max_rad = 0.35,
                         .tilt_rate_max_rad_s = 0.4,
                         .height_rate_max_m_s = 0.25,
                         .yaw_rate_max_rad_s = 0.4};
  plan::EeGovernorLimits ee_limits;
  // Weight of the arm's accelerations (rad/s^2) against the base pose's rows (m/s^2, rad/s^2) in
  // the base_pose level (updateArmAccelerationDampingTask); 0 leaves the split to the base alone.
  double arm_acc_damping = 0.01;
  // The governor keeps each arm joint's holding torque (gravity, with the load the controller
  // estimates in the hand) below this fraction of its motor limit, so that every joint keeps
  // torque to brake, to carry a push and to move (plan/ee_governor.h).
  double arm_hold_torque_frac = 0.75;
};

class ManipulationStack final : public TaskStack {
 public:
  ManipulationStack(const model::RobotModel& model, const ManipulationConfig& config);
  std::vector<qp::Task> makeLevels() const override;
  void reset(const model::RobotDynamics& dyn, const model::VectorQ& q) override;
  void updateContacts(const model::RobotDynamics& dyn, const control::RobotState& state,
                      const control::OperatorCommand& op, const VectorY* last,
                      Contacts& contacts) override;
  void updateLevels(const TickContext& tick, std::span<qp::Task> levels) override;
  void writeTracking(control::TrackingDiagnostics& tracking) const override;

  const plan::EeGovernor& governor() const { return governor_; }

 private:
  void updateIntegral(const model::RobotDynamics& dyn, bool hold, double dt_s);

  const model::RobotModel& model_;
  ManipulationConfig config_;
  qp::Task base_pose_, arm_damping_;  // the parts of the base_pose level
  int shoulder_body_ = -1;
  plan::EeGovernor governor_;
  plan::EeGovernorInput governor_in_;
  ArmHoldingTorqueModel holding_model_;
  ArmHoldingTorque holding_;
  model::JointInterval elbow_side_;  // the elbow's side of its stretch band, fixed at reset
  SafeSetParams safe_set_;           // config_.safe_set, its yaw band centred on the yaw at reset
  PoseReference ee_ref_, base_ref_;
  Eigen::Matrix<double, 6, 1> ee_integral_ = Eigen::Matrix<double, 6, 1>::Zero();  // m s, rad s
  Eigen::Matrix<double, 6, 1> ee_integral_acc_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d ee_pos_m_ = Eigen::Vector3d::Zero(), base_pos_m_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ee_R_ = Eigen::Matrix3d::Identity(), base_R_ = Eigen::Matrix3d::Identity();
};

}  // namespace quadarm::wbc
