#include "quadarm/app/loco_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace quadarm::app {

using control::kNumFeet;

namespace {

// Slack on time comparisons: tick times are sums of control periods and carry round-off.
constexpr double kTimeEpsilon_s = 1e-9;

void requirePositive(const char* name, double value, bool zero_allowed) {
  const bool ok = std::isfinite(value) && (zero_allowed ? value >= 0.0 : value > 0.0);
  if (!ok) {
    throw std::invalid_argument(std::string("LocoMetrics: ") + name + ": expected a finite " +
                                (zero_allowed ? "non-negative" : "positive") + " value, found " +
                                std::to_string(value));
  }
}

int ticksIn(double duration_s, double dt_s) {
  return static_cast<int>(std::lround(duration_s / dt_s));
}

// Keeps the physical touchdown nearest to the scheduled one (error_s: physical - scheduled).
template <typename Pending>
void consider(Pending& p, double error_s) {
  if (!p.matched || std::abs(error_s) < std::abs(p.error_s)) {
    p.matched = true;
    p.error_s = error_s;
  }
}

}  // namespace

int armTargetCode(const char* arm_target) {
  if (arm_target == nullptr) return -1;
  const char* const targets[] = {"joints", "world", "heading"};
  for (int i = 0; i < 3; ++i) {
    if (std::strcmp(arm_target, targets[i]) == 0) return i;
  }
  return -1;
}

bool followsHandTarget(const char* arm_target) {
  const int code = armTargetCode(arm_target);
  return code == 1 || code == 2;
}

LocoMetricsSettings locoMetricsSettings(const plan::GaitParams& gait, double robot_weight_N) {
  LocoMetricsSettings s;
  s.robot_weight_N = robot_weight_N;
  s.gait_period_s = gait.period_s;
  s.swing_s = gait.period_s * (1.0 - gait.duty_factor);
  s.touchdown_tolerance_s = gait.contact_ramp_ticks * gait.control_period_s;
  return s;
}

LocoTickInput locoTickInput(const sim::Simulation& sim, const control::RobotState& state,
                            const control::OperatorCommand& op,
                            const control::TrackingDiagnostics* tracking, SimHand& hand) {
  LocoTickInput in;
  in.t_s = state.t_s;
  in.base_xy_m = state.q.head<2>();
  in.base_vel_xy_m_s = state.v.head<2>();  // free joint: linear velocity in the world frame
  in.base_z_m = state.q[2];
  const Eigen::Quaterniond quat(state.q[3], state.q[4], state.q[5], state.q[6]);
  const Eigen::Matrix3d R = quat.normalized().toRotationMatrix();
  in.base_yaw_rad = std::atan2(R(1, 0), R(0, 0));
  // The free joint's angular velocity is in the base frame; the yaw rate is its world z.
  in.base_yaw_rate_rad_s = (R * state.v.segment<3>(3)).z();
  in.base_vel_cmd = op.base_velocity;
  if (tracking != nullptr && tracking->loco) {
    in.loco = true;
    in.trotting = tracking->gait_mode != nullptr &&
                  std::strcmp(tracking->gait_mode, plan::toString(plan::GaitMode::Trotting)) == 0;
    in.stance = tracking->stance;
    in.scheduled_touchdown = tracking->scheduled_touchdown;
    in.touchdown_event = tracking->touchdown_event;
    in.standing = tracking->gait_mode != nullptr &&
                  std::strcmp(tracking->gait_mode, plan::toString(plan::GaitMode::Standing)) == 0;
    in.hand_target = followsHandTarget(tracking->arm_target);
    in.ee_target_m = tracking->ee_ref_pos_m;
    in.ee_sim_m = hand.position();
    in.ground_normal_est = tracking->ground_normal;
    for (const Eigen::Vector3d& force : tracking->foot_force_N) in.planned_fz_sum_N += force.z();
  }
  for (int f = 0; f < kNumFeet; ++f) {
    in.foot_contact[f] = sim.footInContact(f);
    in.foot_slide_m_s[f] = sim.footSlideVelocity(f).norm();
    in.ground_normal[f] = sim.footGroundNormal(f);
  }
  return in;
}

LocoMetrics::LocoMetrics(double control_period_s, const LocoMetricsSettings& settings)
    : dt_s_(control_period_s), settings_(settings) {
  requirePositive("control_period_s", control_period_s, false);
  requirePositive("settle_s", settings.settle_s, true);
  requirePositive("gait_period_s", settings.gait_period_s, false);
  requirePositive("swing_s", settings.swing_s, false);
  requirePositive("touchdown_tolerance_s", settings.touchdown_tolerance_s, true);
  requirePositive("robot_weight_N", settings.robot_weight_N, false);
  requirePositive("planned_fall_support_fraction", settings.planned_fall_support_fraction, false);
  window_ticks_ = std::max(1, ticksIn(settings.gait_period_s, dt_s_));
  settle_ticks_ = ticksIn(settings.settle_s, dt_s_);
  match_window_s_ = 0.5 * settings.swing_s;
  window_.assign(window_ticks_, Eigen::Vector3d::Zero());
}

const LocoTick& LocoMetrics::update(const LocoTickInput& in) {
  tick_ = LocoTick{};
  tick_.foot_contact = in.foot_contact;
  if (in.loco) loco_seen_ = true;

  if (!first_) travel_m_ += (in.base_xy_m - base_xy_prev_m_).norm();
  base_xy_prev_m_ = in.base_xy_m;
  if (first_) base_start_m_ = Eigen::Vector3d(in.base_xy_m.x(), in.base_xy_m.y(), in.base_z_m);
  progress_x_m_ = std::max(progress_x_m_, in.base_xy_m.x() - base_start_m_.x());
  climb_z_m_ = std::max(climb_z_m_, in.base_z_m - base_start_m_.z());
  for (int event : in.touchdown_event) {
    sensed_early_touchdowns_ += event == 1;
    extended_swings_ += event == 2;
    riser_hits_ += event == 4;
  }
  // Support the controller itself planned away: what falls the trunk by plan, before any catch.
  if (in.loco &&
      in.planned_fz_sum_N < settings_.planned_fall_support_fraction * settings_.robot_weight_N)
    ++planned_fall_ticks_;
  // The ground normal's estimate against the physics, under each stance foot on the ground.
  for (int f = 0; f < kNumFeet; ++f) {
    const Eigen::Vector3d& n = in.ground_normal[f];
    const Eigen::Vector3d& est = in.ground_normal_est[f];
    if (!in.loco || !in.stance[f] || !in.foot_contact[f] || n.norm() == 0.0 || est.norm() == 0.0)
      continue;
    const double err = std::acos(std::clamp(n.normalized().dot(est.normalized()), -1.0, 1.0));
    tick_.ground_normal_err_rad[f] = err;
    normal_err_max_rad_ = std::max(normal_err_max_rad_, err);
  }

  // The base's velocity in the heading frame (rotated by -yaw), averaged over the last period.
  const double c = std::cos(in.base_yaw_rad), s = std::sin(in.base_yaw_rad);
  const Eigen::Vector2d& v = in.base_vel_xy_m_s;
  window_[window_next_] =
      Eigen::Vector3d(c * v.x() + s * v.y(), -s * v.x() + c * v.y(), in.base_yaw_rate_rad_s);
  window_next_ = (window_next_ + 1) % window_ticks_;
  window_count_ = std::min(window_count_ + 1, window_ticks_);
  // Summed afresh each tick (a period is a few hundred ticks): no drift of a running sum.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < window_count_; ++i) sum += window_[i];
  tick_.vel_avg = sum / window_count_;

  // Steady state: trotting, settle_s after the last command change, and a whole window of
  // trotting ticks since then (so the average holds nothing from before the change).
  if (first_ || in.base_vel_cmd != cmd_prev_) {
    ticks_since_change_ = 0;
    trotting_run_ = 0;
  } else {
    ++ticks_since_change_;
  }
  cmd_prev_ = in.base_vel_cmd;
  const bool trotting = in.loco && in.trotting;
  trotting_run_ = trotting ? trotting_run_ + 1 : 0;
  tick_.steady = trotting && ticks_since_change_ >= settle_ticks_ && trotting_run_ >= window_ticks_;
  if (tick_.steady) {
    ++steady_ticks_;
    const double vel_err = (in.base_vel_cmd.head<2>() - tick_.vel_avg.head<2>()).norm();
    const double yaw_rate_err = std::abs(in.base_vel_cmd.z() - tick_.vel_avg.z());
    vel_err_sum_ += vel_err;
    vel_err_max_ = std::max(vel_err_max_, vel_err);
    yaw_rate_err_sum_ += yaw_rate_err;
    yaw_rate_err_max_ = std::max(yaw_rate_err_max_, yaw_rate_err);
  }

  // Sliding path per stance phase: restarted when the schedule puts the foot down (or the trot
  // begins), integrated while the foot physically touches the ground, whatever the schedule says
  // (a dragging swing foot adds to the phase it left).
  if (in.loco) {
    const bool loco_start = !loco_prev_;
    for (int f = 0; f < kNumFeet; ++f) {
      if (loco_start || (in.stance[f] && !stance_prev_[f])) stance_slip_m_[f] = 0.0;
      if (in.foot_contact[f]) {
        stance_slip_m_[f] += in.foot_slide_m_s[f] * dt_s_;
        stance_slip_max_m_ = std::max(stance_slip_max_m_, stance_slip_m_[f]);
      }
      tick_.stance_slip_m[f] = stance_slip_m_[f];
    }
    stance_prev_ = in.stance;
  }
  loco_prev_ = in.loco;

  // The chicken head: the simulated hand against the arm's world target. Walking is any gait but
  // "Standing" (stopping included); a stand with the arm out counts in the _all_ maximum only.
  if (in.loco) {
    tick_.ee_sim_m = in.ee_sim_m;
    tick_.ee_dev_m = (in.ee_sim_m - in.ee_target_m).norm();
    if (in.hand_target) {
      ee_dev_all_max_m_ = std::max(ee_dev_all_max_m_, tick_.ee_dev_m);
      if (!in.standing) {
        ++ee_dev_ticks_;
        ee_dev_max_m_ = std::max(ee_dev_max_m_, tick_.ee_dev_m);
        ee_dev_sq_sum_ += tick_.ee_dev_m * tick_.ee_dev_m;
      }
    }
  }

  updateTouchdowns(in);
  contact_prev_ = in.foot_contact;
  first_ = false;
  return tick_;
}

void LocoMetrics::updateTouchdowns(const LocoTickInput& in) {
  for (int f = 0; f < kNumFeet; ++f) {
    PendingTouchdown& p = pending_[f];
    if (p.active && in.t_s > p.t_scheduled_s + match_window_s_ + kTimeEpsilon_s) {
      resolve(p, touchdowns_);
      p.active = false;
    }
    // The first tick has no previous contact to rise from.
    if (!first_ && in.foot_contact[f] && !contact_prev_[f]) {
      last_contact_rise_s_[f] = in.t_s;
      contact_rose_[f] = true;
      if (p.active && in.t_s > p.t_scheduled_s) consider(p, in.t_s - p.t_scheduled_s);
    }
    if (in.loco && in.scheduled_touchdown[f]) {
      if (p.active) resolve(p, touchdowns_);
      p = PendingTouchdown{};
      p.active = true;
      p.t_scheduled_s = in.t_s;
      if (contact_rose_[f] &&
          in.t_s - last_contact_rise_s_[f] <= match_window_s_ + kTimeEpsilon_s) {
        consider(p, last_contact_rise_s_[f] - in.t_s);
      }
    }
  }
}

void LocoMetrics::resolve(const PendingTouchdown& p, TouchdownStats& stats) const {
  ++stats.scheduled;
  double error_s = match_window_s_;  // no physical touchdown within the window
  if (!p.matched) {
    ++stats.missed;
  } else {
    error_s = std::abs(p.error_s);
    if (p.error_s < -settings_.touchdown_tolerance_s - kTimeEpsilon_s) ++stats.early;
    if (p.error_s > settings_.touchdown_tolerance_s + kTimeEpsilon_s) ++stats.late;
  }
  stats.error_max_s = std::max(stats.error_max_s, error_s);
}

void LocoMetrics::write(Metrics& m) const {
  if (!loco_seen_) return;
  m["base_travel_m"] = travel_m_;
  m["progress_x_m"] = progress_x_m_;
  m["climb_z_m"] = climb_z_m_;
  m["terrain_normal_err_max_rad"] = normal_err_max_rad_;
  m["sensed_early_touchdowns"] = sensed_early_touchdowns_;
  m["extended_swings"] = extended_swings_;
  m["riser_hits"] = riser_hits_;
  m["planned_fall_ticks"] = planned_fall_ticks_;
  if (steady_ticks_ > 0) {
    m["vel_track_err_mean_m_s"] = vel_err_sum_ / steady_ticks_;
    m["vel_track_err_max_m_s"] = vel_err_max_;
    m["yaw_rate_track_err_mean_rad_s"] = yaw_rate_err_sum_ / steady_ticks_;
    m["yaw_rate_track_err_max_rad_s"] = yaw_rate_err_max_;
  }
  m["steady_state_ticks"] = steady_ticks_;
  m["stance_slip_max_m"] = stance_slip_max_m_;
  // A touchdown whose window was still open when the run ended counts if it was matched; one not
  // yet matched is undecided and left out.
  TouchdownStats stats = touchdowns_;
  for (const PendingTouchdown& p : pending_) {
    if (p.active && p.matched) resolve(p, stats);
  }
  if (stats.scheduled > 0) m["touchdown_timing_err_max_s"] = stats.error_max_s;
  m["scheduled_touchdown_count"] = stats.scheduled;
  m["early_touchdown_count"] = stats.early;
  m["late_touchdown_count"] = stats.late;
  m["missed_touchdown_count"] = stats.missed;
  // 0 when no tick had a hand target: ee_pos_dev_ticks says whether there was anything to judge.
  m["ee_pos_dev_max_m"] = ee_dev_max_m_;
  m["ee_pos_dev_rms_m"] = ee_dev_ticks_ > 0 ? std::sqrt(ee_dev_sq_sum_ / ee_dev_ticks_) : 0.0;
  m["ee_pos_dev_ticks"] = ee_dev_ticks_;
  m["ee_pos_dev_all_max_m"] = ee_dev_all_max_m_;
}

}  // namespace quadarm::app
