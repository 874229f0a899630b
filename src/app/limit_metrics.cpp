#include "quadarm/app/limit_metrics.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace quadarm::app {

using control::kNumFeet;
using control::kNumJoints;

namespace {

constexpr double kPositionTolerance_rad = 1e-9;

}  // namespace

LimitMetrics::LimitMetrics(const model::RobotModel& robot, std::vector<double> push_starts_s,
                           const LimitMetricsSettings& settings)
    : robot_(robot), push_starts_s_(std::move(push_starts_s)), settings_(settings) {}

bool LimitMetrics::inPushWindow(double t_s) const {
  for (double start : push_starts_s_) {
    if (t_s >= start && t_s < start + settings_.push_window_s) return true;
  }
  return false;
}

const LimitTick& LimitMetrics::update(const sim::Simulation& sim, const control::RobotState& state,
                                      const control::JointCommand& command,
                                      const control::TrackingDiagnostics* tracking) {
  tick_ = LimitTick{};
  control::JointCommand::JointVector q, qd;
  for (int j = 0; j < kNumJoints; ++j) {
    const model::JointLimits& lim = robot_.limits(j);
    q[j] = state.q[7 + j];
    qd[j] = state.v[6 + j];
    const double speed_frac = std::abs(qd[j]) / lim.qd_max_rad_s;
    speed_frac_max_ = std::max(speed_frac_max_, speed_frac);
    if (speed_frac > 1.0 + settings_.speed_tolerance) tick_.joint_speed_over = true;
    if (lim.position_limited && (q[j] < lim.q_min_rad - kPositionTolerance_rad ||
                                 q[j] > lim.q_max_rad + kPositionTolerance_rad)) {
      tick_.joint_pos_over = true;
    }
  }
  const bool pushed = inPushWindow(state.t_s);
  tick_.push_window = pushed;
  if (tick_.joint_speed_over) ++(pushed ? speed_over_push_ticks_ : speed_over_ticks_);
  if (tick_.joint_pos_over) ++(pushed ? pos_over_push_ticks_ : pos_over_ticks_);

  // Torque chatter, on the torque the driver applies at this state (before its clip).
  const control::JointCommand::JointVector tau = command.torqueAt(q, qd);
  std::array<bool, kNumFeet> stance{true, true, true, true};
  if (tracking != nullptr) stance = tracking->stance;
  // A trotting stack ramps its contact forces: every tick counts, with its own threshold.
  const bool loco = tracking != nullptr && tracking->loco;
  if (have_prev_ && (loco || stance == stance_prev_)) {
    for (int j = 0; j < kNumJoints; ++j) {
      const double frac = std::abs(tau[j] - tau_prev_[j]) / robot_.limits(j).tau_max_Nm;
      tick_.torque_step_max_frac = std::max(tick_.torque_step_max_frac, frac);
    }
    torque_step_max_frac_ = std::max(torque_step_max_frac_, tick_.torque_step_max_frac);
    const double threshold =
        loco ? settings_.loco_chatter_threshold_frac : settings_.chatter_threshold_frac;
    if (tick_.torque_step_max_frac > threshold) ++chatter_ticks_;
  }
  tau_prev_ = tau;
  stance_prev_ = stance;
  have_prev_ = true;

  // Sliding path of each foot while it touches the ground (Simulation::footSlideVelocity: a
  // rolling foot does not slide).
  for (int f = 0; f < kNumFeet; ++f) {
    if (sim.footInContact(f)) {
      slip_path_m_[f] += sim.footSlideVelocity(f).norm() * sim.controlPeriod_s();
    }
  }

  if (tracking != nullptr) {
    tracking_seen_ = true;
    for (int p = 0; p < tracking->num_levels; ++p) {
      // The names' storage is the controller's (static for a run): compare, then copy once.
      const char* name = tracking->level_names[p];
      int i = 0;
      while (i < num_levels_ && level_names_[i] != name) ++i;
      if (i == num_levels_) {
        if (num_levels_ == kMaxLevelNames) continue;
        level_names_[num_levels_++] = name;
      }
      slack_max_[i] = std::max(slack_max_[i], tracking->level_slack[p]);
    }
    refused_max_m_ = std::max(refused_max_m_, tracking->ee_refused_m);
    refused_max_rad_ = std::max(refused_max_rad_, tracking->ee_refused_rad);
  }
  return tick_;
}

void LimitMetrics::write(Metrics& m) const {
  m["joint_speed_over_limit_ticks"] = speed_over_ticks_;
  m["joint_speed_over_limit_push_ticks"] = speed_over_push_ticks_;
  m["joint_speed_max_frac"] = speed_frac_max_;
  m["joint_pos_over_limit_ticks"] = pos_over_ticks_;
  m["joint_pos_over_limit_push_ticks"] = pos_over_push_ticks_;
  m["torque_chatter_ticks"] = chatter_ticks_;
  m["torque_step_max_frac"] = torque_step_max_frac_;
  m["foot_slip_path_m"] = *std::max_element(slip_path_m_.begin(), slip_path_m_.end());
  if (!tracking_seen_) return;
  for (int p = 0; p < num_levels_; ++p) m["slack_max_" + level_names_[p]] = slack_max_[p];
  m["ee_cmd_refused_max_m"] = refused_max_m_;
  m["ee_cmd_refused_max_rad"] = refused_max_rad_;
}

}  // namespace quadarm::app
