#include "quadarm/wbc/manipulation_controller.h"

#include "quadarm/wbc/safe_command.h"

namespace quadarm::wbc {

using control::kNumFeet;
using control::kNumJoints;
using L = VarLayout;

ManipulationController::ManipulationController(const model::RobotModel& model,
                                               const ManipulationConfig& config)
    : model_(model), config_(config), dyn_(model), ee_ref_(config.ee_limits) {
  config_.joint_limits.control_dt_s = config.control_dt_s;
  dynamics_ = makeTask("dynamics", kDynamicsRows, 0);
  contact_ = makeTask("contacts", kContactRows, 0);
  friction_ = makeTask("friction", 0, kFrictionRows);
  torque_ = makeTask("torque_limits", 0, kTorqueLimitRows);
  joint_limits_ = makeTask("joint_limits", 0, kJointLimitRows);
  levels_ = {qp::stackTasks("dynamics_contacts", {dynamics_, contact_}),
             qp::stackTasks("friction_torque_joint_limits", {friction_, torque_, joint_limits_}),
             makeTask("end_effector", kPoseRows, 0), makeTask("base_pose", kPoseRows, 0),
             makeTask("regularisation", L::kSize, 0)};
  std::vector<qp::LevelShape> shapes;
  for (const qp::Task& t : levels_) shapes.push_back(qp::shapeOf(t));
  solver_.setup(L::kSize, shapes);
  solver_.settings().qp.max_iterations = config.qp_max_iterations;
}

void ManipulationController::reset(const control::RobotState& state) {
  counters_ = control::ControllerCounters{};
  const model::VectorQ q = model::withUnitQuaternion(state.q);
  dyn_.update(q, state.v);
  ee_ref_.reset(dyn_.ee_pos_m, dyn_.ee_R);
  base_ref_ = PoseReference{};
  base_ref_.pos_m = dyn_.base_pos_m;
  base_ref_.R = dyn_.base_R;
  posture_ = q;
  have_solution_ = false;
  failures_in_a_row_ = 0;
  y_.setZero();
}

void ManipulationController::buildLevels(const model::VectorQ& q, const model::VectorV& v) {
  updateDynamicsTask(dyn_, dynamics_);
  updateContactTask(dyn_, contacts_, contact_);
  updateFrictionTask(contacts_, config_.friction, friction_);
  updateTorqueLimitTask(dyn_, torque_);
  updateJointLimitTask(model_, q, v, config_.joint_limits, joint_limits_);
  copyRowsInto({&dynamics_, &contact_}, levels_[kLevelDynamics]);
  copyRowsInto({&friction_, &torque_, &joint_limits_}, levels_[kLevelLimits]);

  PoseReference ee;
  ee.pos_m = ee_ref_.pos_m();
  ee.R = ee_ref_.R();
  ee.vel_m_s = ee_ref_.vel_m_s();
  ee.omega_rad_s = ee_ref_.omega_rad_s();
  updateEndEffectorTask(dyn_, v, ee, config_.ee_gains, levels_[kLevelEndEffector]);
  updateBasePoseTask(dyn_, v, base_ref_, config_.base_gains, levels_[kLevelBase]);
  updateRegularisationTask(config_.regularisation, q, v, posture_, levels_[kLevelRegularisation]);
}

void ManipulationController::torquesFrom(const VectorY& y, control::JointCommand& command) const {
  // Eq. (11): tau = M_j vdot + h_j - J_cj^T lambda, then kept inside the motor limits.
  control::JointCommand::JointVector tau =
      dyn_.M.bottomRows<kNumJoints>() * L::vdot(y) + dyn_.h.tail<kNumJoints>();
  for (int f = 0; f < kNumFeet; ++f) {
    tau -= dyn_.J_foot[f].rightCols<kNumJoints>().transpose() * L::force(y, f);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const double limit = model_.limits(j).tau_max_Nm;
    command.tau_ff_Nm[j] = std::clamp(tau[j], -limit, limit);
  }
  command.kp_Nm_rad.setZero();
  command.kd_Nm_s_rad.setZero();
  command.q_ref_rad.setZero();
  command.qd_ref_rad_s.setZero();
}

void ManipulationController::dampToStand(control::JointCommand& command) const {
  command.tau_ff_Nm.setZero();
  command.q_ref_rad = model_.standPose().tail<kNumJoints>();
  command.qd_ref_rad_s.setZero();
  command.kp_Nm_rad.setConstant(config_.damp_kp_Nm_rad);
  command.kd_Nm_s_rad.setConstant(config_.damp_kd_Nm_s_rad);
}

void ManipulationController::compute(const control::RobotState& state,
                                     const control::OperatorCommand& op,
                                     control::JointCommand& command) {
  if (guardNonFiniteState(state, counters_, command)) return;
  const model::VectorQ q = model::withUnitQuaternion(state.q);
  dyn_.update(q, state.v);
  ee_ref_.integrate(op.ee_twist, config_.control_dt_s);
  buildLevels(q, state.v);

  const qp::HqpStatus status = solver_.solve(levels_);
  const bool solved = status == qp::HqpStatus::Solved && solver_.solution().allFinite();
  if (solved) {
    y_ = solver_.solution();
    have_solution_ = true;
    failures_in_a_row_ = 0;
    torquesFrom(y_, command);
  } else {
    ++counters_.qp_fallback_ticks;
    ++failures_in_a_row_;
    if (have_solution_ && failures_in_a_row_ <= config_.fallback_hold_ticks) {
      torquesFrom(y_, command);
    } else {
      dampToStand(command);
    }
  }

  tracking_.ee_ref_pos_m = ee_ref_.pos_m();
  tracking_.ee_ref_R = ee_ref_.R();
  tracking_.ee_pos_m = dyn_.ee_pos_m;
  tracking_.ee_R = dyn_.ee_R;
  tracking_.base_ref_pos_m = base_ref_.pos_m;
  tracking_.base_ref_R = base_ref_.R;
  tracking_.base_pos_m = dyn_.base_pos_m;
  tracking_.base_R = dyn_.base_R;
  for (int f = 0; f < kNumFeet; ++f) {
    tracking_.foot_pos_m[f] = dyn_.foot_pos_m[f];
    tracking_.foot_force_N[f] = L::force(y_, f);
  }
  tracking_.qp_solved = solved;
  tracking_.qp_status = qp::toString(status);
  tracking_.qp_failed_level = -1;
  const auto& diagnostics = solver_.diagnostics();
  for (std::size_t p = 0; p < diagnostics.size() && !solved; ++p) {
    if (diagnostics[p].status != qp::QpStatus::Solved) {
      tracking_.qp_failed_level = static_cast<int>(p);
      break;
    }
  }
}

}  // namespace quadarm::wbc
