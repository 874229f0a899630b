#include "quadarm/wbc/whole_body_core.h"

#include <algorithm>
#include <cmath>

#include "quadarm/wbc/safe_command.h"

namespace quadarm::wbc {

using control::kNumFeet;
using control::kNumJoints;
using L = VarLayout;

namespace {

// A commanded force counts as outside its friction polygon when a scaled row (fractions of f_max)
// is violated by more than this, relative to the row's bound.
constexpr double kFrictionTolerance = 1e-6;
// Relative tolerance on the torque limit before a torque counts as saturated.
constexpr double kTorqueTolerance = 1e-6;
// A torque step counts as held by the slew-rate bound when it is this close to the bound.
constexpr double kStepBoundTolerance = 1e-6;

}  // namespace

WholeBodyCore::WholeBodyCore(const model::RobotModel& model, const CoreConfig& config,
                             TaskStack& stack)
    : model_(model),
      config_(config),
      stack_(stack),
      dyn_(model),
      payload_(config.payload_observer) {
  config_.joint_limits.control_dt_s = config.control_dt_s;
  dynamics_ = makeTask("dynamics", kDynamicsRows, 0);
  swing_ = makeTask("swing_force", kSwingForceRows, 0);
  friction_ = makeTask("friction", 0, kFrictionRows);
  torque_ = makeTask("torque_limits", 0, kTorqueLimitRows);
  joint_limits_ = makeTask("joint_position_speed", 0, kJointLimitRows);
  self_collision_ = makeTask("self_collision", 0, kSelfCollisionRows);
  self_collision_params_ = armSelfCollisionParams(model);
  levels_ = {qp::stackTasks("physics", {dynamics_, swing_, friction_, torque_}),
             makeTask("contacts", kContactRows, 0),
             qp::stackTasks("joint_limits", {joint_limits_, self_collision_})};
  std::vector<qp::Task> mode = stack_.makeLevels();
  mode_levels_ = static_cast<int>(mode.size());
  for (qp::Task& t : mode) levels_.push_back(std::move(t));
  levels_.push_back(makeTask("regularisation", L::kSize, 0));
  std::vector<qp::LevelShape> shapes;
  for (const qp::Task& t : levels_) shapes.push_back(qp::shapeOf(t));
  solver_.setup(L::kSize, shapes);
  solver_.settings().qp.max_iterations = config.qp_max_iterations;
  solver_.settings().iteration_budget = config.qp_iteration_budget;
  tracking_.num_levels = std::min<int>(levels_.size(), control::kMaxReportedLevels);
  for (int p = 0; p < tracking_.num_levels; ++p) tracking_.level_names[p] = levels_[p].name.c_str();
}

void WholeBodyCore::reset(const control::RobotState& state) {
  counters_ = control::ControllerCounters{};
  const model::VectorQ q = model::withUnitQuaternion(state.q);
  dyn_.update(q, state.v);
  stack_.reset(dyn_, q);
  singularBandBounds(config_.singular_bands, q, config_.joint_limits);
  posture_ = q;
  payload_.reset();
  have_solution_ = false;
  have_tau_last_ = false;
  failures_in_a_row_ = 0;
  y_.setZero();
}

void WholeBodyCore::buildCoreLevels(const model::VectorQ& q, const model::VectorV& v) {
  updateDynamicsTask(dyn_, dynamics_);
  updateSwingForceTask(contacts_, swing_);
  updateFrictionTask(contacts_, config_.friction, friction_);
  updateTorqueLimitTask(dyn_, have_tau_last_ ? &tau_last_ : nullptr, config_.torque_step_max_frac,
                        torque_);
  copyRowsInto({&dynamics_, &swing_, &friction_, &torque_}, levels_[kLevelPhysics]);
  updateContactTask(dyn_, v, contacts_, config_.contact_velocity_gain_1_s, levels_[kLevelContacts]);
  updateJointLimitTask(model_, q, v, config_.joint_limits, joint_limits_);
  updateSelfCollisionTask(dyn_, v, self_collision_params_, self_collision_);
  copyRowsInto({&joint_limits_, &self_collision_}, levels_[kLevelJointLimits]);
}

bool WholeBodyCore::forcesKeepFriction(const VectorY& y) const {
  for (int r = 0; r < kFrictionRows; ++r) {
    const double excess = friction_.D.row(r).dot(y) - friction_.f[r];
    if (excess > kFrictionTolerance * std::max(1.0, std::abs(friction_.f[r]))) return false;
  }
  for (int f = 0; f < kNumFeet; ++f) {
    if (!contacts_.stance[f] && L::force(y, f).norm() > kFrictionTolerance) return false;
  }
  return true;
}

void WholeBodyCore::torquesFrom(const VectorY& y, bool from_solve, control::JointCommand& command) {
  // Eq. (11): tau = M_j vdot + h_j - J_cj^T lambda. The physics level keeps it inside the limits;
  // the clamp is a last resort (a held fallback solution at a new state), counted when it acts.
  control::JointCommand::JointVector tau =
      dyn_.M.bottomRows<kNumJoints>() * L::vdot(y) + dyn_.h.tail<kNumJoints>();
  for (int f = 0; f < kNumFeet; ++f) {
    tau -= dyn_.J_foot[f].rightCols<kNumJoints>().transpose() * L::force(y, f);
  }
  bool saturated = false, step_bound = false;
  for (int j = 0; j < kNumJoints; ++j) {
    const double limit = model_.limits(j).tau_max_Nm;
    if (!(std::abs(tau[j]) <= limit * (1.0 + kTorqueTolerance))) saturated = true;
    command.tau_ff_Nm[j] = std::isfinite(tau[j]) ? std::clamp(tau[j], -limit, limit) : 0.0;
    if (from_solve && have_tau_last_ && config_.torque_step_max_frac > 0.0 &&
        std::abs(command.tau_ff_Nm[j] - tau_last_[j]) >=
            config_.torque_step_max_frac * limit * (1.0 - kStepBoundTolerance)) {
      step_bound = true;
    }
  }
  if (saturated) ++counters_.torque_saturated_ticks;
  if (step_bound) ++counters_.torque_step_bound_ticks;
  tau_last_ = command.tau_ff_Nm;
  have_tau_last_ = true;
  command.kp_Nm_rad.setZero();
  command.kd_Nm_s_rad.setZero();
  command.q_ref_rad.setZero();
  command.qd_ref_rad_s.setZero();
}

void WholeBodyCore::dampToStand(const control::RobotState& state,
                                control::JointCommand& command) const {
  // Joint PD toward the stand pose, run by the driver at its own rate. The references are moved
  // toward the measured state so that, at this state, each of the PD's two terms is within half
  // the motor limit: the command never asks for more than the motors have.
  command.tau_ff_Nm.setZero();
  command.kp_Nm_rad.setConstant(config_.damp_kp_Nm_rad);
  command.kd_Nm_s_rad.setConstant(config_.damp_kd_Nm_s_rad);
  for (int j = 0; j < kNumJoints; ++j) {
    const double half_limit = 0.5 * model_.limits(j).tau_max_Nm;
    const double q = state.q[7 + j], qd = state.v[L::jointVdot(j)];
    const double max_error_rad = half_limit / config_.damp_kp_Nm_rad;
    const double max_rate_rad_s = half_limit / config_.damp_kd_Nm_s_rad;
    command.q_ref_rad[j] =
        q + std::clamp(model_.standPose()[7 + j] - q, -max_error_rad, max_error_rad);
    command.qd_ref_rad_s[j] = qd + std::clamp(-qd, -max_rate_rad_s, max_rate_rad_s);
  }
}

void WholeBodyCore::compute(const control::RobotState& state, const control::OperatorCommand& op,
                            control::JointCommand& command) {
  if (guardNonFiniteState(state, counters_, command)) {
    have_tau_last_ = false;  // the safe command (zero torque, damping) was sent
    payload_.forgetLastTick();
    return;
  }
  const model::VectorQ q = model::withUnitQuaternion(state.q);
  dyn_.update(q, state.v);
  // The load in the hand, as a known external wrench and a known mass: every use of h below (the
  // dynamics rows, eq. 11, the torque and joint-limit rows) and of the CoM (the safe set) sees it.
  h_model_ = dyn_.h;
  payload_.update(dyn_, state.v, config_.control_dt_s);
  payload_.applyTo(dyn_, state.v);
  stack_.updateContacts(dyn_, state, op, have_solution_ ? &y_ : nullptr, contacts_);
  buildCoreLevels(q, state.v);
  const TickContext tick{
      dyn_, q, state.v, op, contacts_, config_.control_dt_s, failures_in_a_row_ > 0, payload_};
  stack_.updateLevels(tick, std::span<qp::Task>(levels_).subspan(kFirstModeLevel, mode_levels_));
  updateRegularisationTask(config_.regularisation, q, state.v, posture_,
                           have_solution_ ? &y_ : nullptr, levels_.back());

  const qp::HqpStatus status = solver_.solve(levels_);
  // A solution is used only if it is finite and keeps the friction model: the physics level is
  // always feasible, so a violation here is a solver failure, handled like one.
  const bool finite = solver_.solution().allFinite();
  const bool friction_ok = finite && forcesKeepFriction(solver_.solution());
  // When a solve stops early (its iteration budget, a level's cap), its point is still optimal
  // for every level above the first one it did not solve (docs/hqp.md). If that level is one of
  // the mode's, the physics, the contacts and the joint limits all hold: the point is used, and
  // only the mode's lower tasks wait a tick. Counted apart from the fallback.
  int first_unsolved = -1;
  for (std::size_t p = 0; p < solver_.diagnostics().size(); ++p) {
    if (solver_.diagnostics()[p].status != qp::QpStatus::Solved) {
      first_unsolved = static_cast<int>(p);
      break;
    }
  }
  const bool partial = status != qp::HqpStatus::Solved && status != qp::HqpStatus::InvalidInput &&
                       first_unsolved >= kFirstModeLevel && friction_ok;
  const bool solved = (status == qp::HqpStatus::Solved || partial) && friction_ok;
  if (partial) ++counters_.qp_partial_ticks;
  bool friction_violated = status == qp::HqpStatus::Solved && finite && !friction_ok;
  if (solved) {
    y_ = solver_.solution();
    have_solution_ = true;
    failures_in_a_row_ = 0;
    torquesFrom(y_, /*from_solve=*/true, command);
  } else {
    ++counters_.qp_fallback_ticks;
    ++failures_in_a_row_;
    if (have_solution_ && failures_in_a_row_ <= config_.fallback_hold_ticks) {
      friction_violated = friction_violated || !forcesKeepFriction(y_);  // contacts changed
      // Not slew-bounded: the held solution's torque at the new state (counted as fallback).
      torquesFrom(y_, /*from_solve=*/false, command);
    } else {
      dampToStand(state, command);
      have_tau_last_ = false;  // the driver's PD makes the torque now
    }
  }
  if (have_tau_last_) {
    payload_.remember(dyn_, h_model_, state.v, command.tau_ff_Nm);
  } else {
    payload_.forgetLastTick();
  }
  if (friction_violated) ++counters_.friction_violation_ticks;
  writeDiagnostics(status, solved, first_unsolved);
}

void WholeBodyCore::writeDiagnostics(qp::HqpStatus status, bool solved, int first_unsolved) {
  stack_.writeTracking(tracking_);
  for (int f = 0; f < kNumFeet; ++f) {
    tracking_.foot_pos_m[f] = dyn_.foot_pos_m[f];
    tracking_.foot_force_N[f] = L::force(y_, f);
    tracking_.stance[f] = contacts_.stance[f];
  }
  tracking_.payload_est_kg = payload_.massKg();
  tracking_.qp_solved = solved;
  tracking_.qp_status = qp::toString(status);
  tracking_.qp_failed_level = first_unsolved;
  const auto& diagnostics = solver_.diagnostics();
  tracking_.qp_iterations = 0;
  for (const qp::LevelDiagnostics& level : diagnostics) tracking_.qp_iterations += level.iterations;
  for (int p = 0; p < tracking_.num_levels; ++p) {
    tracking_.level_slack[p] =
        std::hypot(diagnostics[p].eq_residual_norm, diagnostics[p].slack_norm);
  }
}

}  // namespace quadarm::wbc
