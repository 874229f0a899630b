#pragma once
// The honest limit metrics of a run (docs/metrics.md, "Limits"): what the physics and the
// operator would see, counted where it arises, before any clamp.
//  - joint speeds and positions against their limits, measured on the simulated state each tick
//    (the 0.5 s after each external push starts are counted apart: a hard push back-drives a
//    joint whatever the controller does);
//  - torque chatter: the commanded torque at the tick's state (feed-forward plus the driver's PD)
//    against the previous tick's, per joint, as a fraction of the motor limit. For a trotting stack
//    (TrackingDiagnostics::loco) every tick counts, contact changes included, over 15 %: its
//    contact forces ramp in and out, so a contact change is no excuse for a torque step. For the
//    other controllers, ticks where a contact changed are left out and the threshold is 10 %;
//  - each foot's sliding path while it touches the ground (|sliding velocity| integrated, so
//    chatter does not cancel);
//  - the largest slack each HQP level needed, and what the reference governor refused.
#include <array>
#include <string>
#include <vector>

#include "quadarm/app/metrics.h"
#include "quadarm/control/controller.h"
#include "quadarm/control/joint_command.h"
#include "quadarm/model/robot_model.h"
#include "quadarm/sim/simulation.h"

namespace quadarm::app {

// This tick's findings, for the CSV log.
struct LimitTick {
  bool joint_speed_over = false;
  bool joint_pos_over = false;
  bool push_window = false;           // within push_window_s of a push's start: counted apart
  double torque_step_max_frac = 0.0;  // largest |tau - tau_prev| / tau_max of any joint
};

struct LimitMetricsSettings {
  double speed_tolerance = 0.05;         // a speed counts as over its limit beyond 5 %
  double push_window_s = 0.5;            // after a push starts, counted apart
  double chatter_threshold_frac = 0.10;  // of the motor limit, per tick
  // The same for a trotting stack, on every tick (contact changes included).
  double loco_chatter_threshold_frac = 0.15;
};

class LimitMetrics {
 public:
  LimitMetrics(const model::RobotModel& robot, std::vector<double> push_starts_s,
               const LimitMetricsSettings& settings = {});
  // After the controller's tick, before the physics: state is what the controller saw, command
  // what it sent. tracking may be nullptr (a controller without diagnostics).
  const LimitTick& update(const sim::Simulation& sim, const control::RobotState& state,
                          const control::JointCommand& command,
                          const control::TrackingDiagnostics* tracking);
  void write(Metrics& metrics) const;

 private:
  bool inPushWindow(double t_s) const;

  const model::RobotModel& robot_;
  std::vector<double> push_starts_s_;
  LimitMetricsSettings settings_;
  LimitTick tick_;

  long speed_over_ticks_ = 0, speed_over_push_ticks_ = 0;
  long pos_over_ticks_ = 0, pos_over_push_ticks_ = 0;
  double speed_frac_max_ = 0.0;
  long chatter_ticks_ = 0;
  double torque_step_max_frac_ = 0.0;
  bool have_prev_ = false;
  control::JointCommand::JointVector tau_prev_ = control::JointCommand::JointVector::Zero();
  std::array<bool, control::kNumFeet> stance_prev_{true, true, true, true};
  std::array<double, control::kNumFeet> slip_path_m_{};
  // By level name, in order of first appearance: a run that switches modes (wbc/mode_supervisor.h)
  // reports the levels of both stacks, each under its own name. Room for two stacks' levels.
  static constexpr int kMaxLevelNames = 2 * control::kMaxReportedLevels;
  std::array<std::string, kMaxLevelNames> level_names_;
  std::array<double, kMaxLevelNames> slack_max_{};
  int num_levels_ = 0;
  double refused_max_m_ = 0.0, refused_max_rad_ = 0.0;
  bool tracking_seen_ = false;
};

}  // namespace quadarm::app
