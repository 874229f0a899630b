#include "quadarm/wbc/mode_supervisor.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Geometry>

namespace quadarm::wbc {

namespace {

void add(control::ControllerCounters& sum, const control::ControllerCounters& c) {
  sum.qp_fallback_ticks += c.qp_fallback_ticks;
  sum.qp_partial_ticks += c.qp_partial_ticks;
  sum.nonfinite_state_ticks += c.nonfinite_state_ticks;
  sum.torque_saturated_ticks += c.torque_saturated_ticks;
  sum.friction_violation_ticks += c.friction_violation_ticks;
  sum.torque_step_bound_ticks += c.torque_step_bound_ticks;
}

}  // namespace

const char* toString(SupervisorState state) {
  switch (state) {
    case SupervisorState::Manipulation:
      return "manipulation";
    case SupervisorState::Homing:
      return "homing";
    case SupervisorState::Loco:
      return "loco";
  }
  return "?";
}

ModeSupervisor::ModeSupervisor(const model::RobotModel& model,
                               const ManipulationConfig& manipulation, const TrotConfig& trot,
                               control::Mode initial, const SupervisorConfig& config)
    : config_(config),
      manipulation_(model, manipulation),
      trot_(model, trot),
      initial_(initial),
      dt_s_(manipulation.control_dt_s) {
  state_ = wantsLoco(initial_) ? SupervisorState::Loco : SupervisorState::Manipulation;
  tracking_.may_trot = true;
  const auto addLevels = [this](std::span<const qp::Task> levels,
                                std::array<int, control::kMaxReportedLevels>& index) {
    const int n = std::min<int>(levels.size(), control::kMaxReportedLevels);
    for (int p = 0; p < n; ++p) {
      int i = 0;
      while (i < tracking_.num_levels && levels[p].name != tracking_.level_names[i]) ++i;
      if (i == tracking_.num_levels) {
        if (i == control::kMaxReportedLevels)
          throw std::logic_error("ModeSupervisor: too many levels");
        tracking_.level_names[tracking_.num_levels++] = levels[p].name.c_str();
      }
      index[p] = i;
    }
  };
  addLevels(manipulation_.hqpLevels(), manipulation_level_);
  addLevels(trot_.hqpLevels(), trot_level_);
}

void ModeSupervisor::updateTracking() {
  const control::TrackingDiagnostics& active =
      inLoco() ? *trot_.tracking() : *manipulation_.tracking();
  const std::array<int, control::kMaxReportedLevels>& index =
      inLoco() ? trot_level_ : manipulation_level_;
  const int num_levels = tracking_.num_levels;
  const std::array<const char*, control::kMaxReportedLevels> names = tracking_.level_names;
  tracking_ = active;
  tracking_.may_trot = true;
  tracking_.num_levels = num_levels;
  tracking_.level_names = names;
  tracking_.level_slack.fill(0.0);
  for (int p = 0; p < active.num_levels; ++p)
    tracking_.level_slack[index[p]] = active.level_slack[p];
}

void ModeSupervisor::reset(const control::RobotState& state) {
  state_ = wantsLoco(initial_) ? SupervisorState::Loco : SupervisorState::Manipulation;
  last_mode_ = initial_;
  homing_s_ = 0.0;
  standing_s_ = 0.0;
  switches_ = refused_ = 0;
  last_refusal_ = "";
  before_reset_ = control::ControllerCounters{};
  if (inLoco()) {
    trot_.reset(state);
  } else {
    manipulation_.reset(state);
  }
  sumCounters();
  updateTracking();
}

bool ModeSupervisor::baseAtHome() const {
  const control::TrackingDiagnostics& t = *manipulation_.tracking();
  const double angle = Eigen::AngleAxisd(t.base_ref_R.transpose() * t.base_R).angle();
  return (t.base_pos_m - t.base_ref_pos_m).norm() <= config_.home_position_tol_m &&
         angle <= config_.home_angle_tol_rad;
}

Eigen::Matrix<double, 6, 1> ModeSupervisor::homingTwist() const {
  const control::TrackingDiagnostics& t = *manipulation_.tracking();
  Eigen::Matrix<double, 6, 1> twist;
  twist.head<3>() = config_.homing_gain_1_s * (t.base_ref_pos_m - t.base_pos_m);
  const Eigen::AngleAxisd error(t.base_ref_R * t.base_R.transpose());  // world frame
  twist.tail<3>() = config_.homing_gain_1_s * error.angle() * error.axis();
  const double v = twist.head<3>().norm(), w = twist.tail<3>().norm();
  if (v > config_.homing_speed_m_s) twist.head<3>() *= config_.homing_speed_m_s / v;
  if (w > config_.homing_rate_rad_s) twist.tail<3>() *= config_.homing_rate_rad_s / w;
  return twist;
}

void ModeSupervisor::refuse(const char* why) {
  ++refused_;
  last_refusal_ = why;
}

void ModeSupervisor::sumCounters() {
  counters_ = before_reset_;
  add(counters_, manipulation_.counters());
  add(counters_, trot_.counters());
  counters_.mode_switches = switches_;
  counters_.mode_events_refused = refused_;
}

void ModeSupervisor::compute(const control::RobotState& state, const control::OperatorCommand& op,
                             control::JointCommand& command) {
  // A mode the operator changes to is a new request; one refused stays refused until it changes.
  const bool new_request = op.mode != last_mode_;
  last_mode_ = op.mode;
  op_ = op;
  switch (state_) {
    case SupervisorState::Manipulation:
      if (wantsLoco(op.mode) && new_request) {
        state_ = SupervisorState::Homing;
        homing_s_ = 0.0;
      }
      break;
    case SupervisorState::Homing:
      if (!wantsLoco(op.mode)) {
        state_ = SupervisorState::Manipulation;  // the operator took it back
      } else if (baseAtHome()) {
        add(before_reset_, trot_.counters());
        trot_.reset(state);
        trot_.continueFrom(manipulation_.lastSolution(), manipulation_.core().lastTorque());
        state_ = SupervisorState::Loco;
        standing_s_ = 0.0;
        ++switches_;
      } else if (homing_s_ >= config_.homing_timeout_s) {
        refuse(
            "locomanipulation refused: the base did not come within 2 cm and 3 deg of its "
            "nominal pose in time");
        state_ = SupervisorState::Manipulation;
      }
      homing_s_ += dt_s_;
      break;
    case SupervisorState::Loco:
      if (!wantsLoco(op.mode)) {
        if (standing_s_ >= config_.stand_before_manipulation_s) {
          add(before_reset_, manipulation_.counters());
          manipulation_.reset(state);
          manipulation_.continueFrom(trot_.lastSolution(), trot_.core().lastTorque());
          state_ = SupervisorState::Manipulation;
          ++switches_;
        } else {
          op_.base_velocity.setZero();  // stop on four feet first
        }
      }
      break;
  }
  if (state_ == SupervisorState::Homing) op_.ee_twist = homingTwist();
  if (op_.mode == control::Mode::Stand) op_.base_velocity.setZero();
  if (inLoco()) {
    trot_.compute(state, op_, command);
    const bool standing = trot_.stack().gait().mode() == plan::GaitMode::Standing;
    standing_s_ = standing ? standing_s_ + dt_s_ : 0.0;
  } else {
    manipulation_.compute(state, op_, command);
  }
  sumCounters();
  updateTracking();
}

const control::TrackingDiagnostics* ModeSupervisor::tracking() const {
  return &tracking_;
}

std::span<const qp::Task> ModeSupervisor::hqpLevels() const {
  return inLoco() ? trot_.hqpLevels() : manipulation_.hqpLevels();
}

const qp::HqpSolver& ModeSupervisor::hqpSolver() const {
  return inLoco() ? trot_.hqpSolver() : manipulation_.hqpSolver();
}

}  // namespace quadarm::wbc
