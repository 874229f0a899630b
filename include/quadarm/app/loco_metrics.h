#pragma once
// The trotting metrics of a run (issue 9; docs/metrics.md, "Trotting"), measured on the simulated
// robot against the operator's command and the controller's gait schedule:
//  - base_travel_m: the trunk origin's horizontal path length over the run;
//  - velocity and yaw-rate tracking: the simulated base's velocity in the heading frame, averaged
//    over the last gait period (a trot's velocity oscillates within each step), against the
//    operator's command, on steady-state ticks only (trotting, at least settle_s after the command
//    last changed, and a whole averaging window since then);
//  - stance_slip_max_m: each foot's sliding path while it touches the ground, restarted at each
//    new stance phase of the schedule;
//  - touchdown timing: each scheduled touchdown against the nearest physical touchdown (rising
//    edge of the foot's contact) within half a swing;
//  - the chicken head (issue 10): the simulated hand's distance from the arm's world target, on
//    ticks where the arm follows a hand target (arm_target "world" or "heading"), while walking
//    (gait not "Standing") and over all of them.
//
// The arithmetic runs on plain per-tick values (LocoTickInput), so it is tested on synthetic
// ticks; locoTickInput() reads them from the simulation, the state, the operator command and the
// controller's diagnostics.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "quadarm/app/metrics.h"
#include "quadarm/app/sim_hand.h"
#include "quadarm/control/controller.h"
#include "quadarm/control/operator_command.h"
#include "quadarm/control/robot_state.h"
#include "quadarm/plan/gait.h"
#include "quadarm/sim/simulation.h"

namespace quadarm::app {

// The defaults are those of plan::GaitParams{}; a run passes its controller's gait through
// locoMetricsSettings().
struct LocoMetricsSettings {
  // After each change of the commanded base velocity, ticks within this time are not steady
  // state (the first step after a change: the trot accelerates).
  double settle_s = 1.0;
  // The window of the moving average of the actual velocity: one gait period.
  double gait_period_s = 0.6;
  // One swing's duration; a scheduled touchdown is matched to a physical one within half of it.
  double swing_s = 0.3;
  // A touchdown this much before (after) its scheduled time counts as early (late): the gait's
  // contact-force ramp, over which the controller expects the contact to come in.
  double touchdown_tolerance_s = 0.02;
  // The controller model's weight (N): planned_fall_ticks counts the ticks whose planned normal
  // forces sum to less than planned_fall_support_fraction of it. The default is ROBOT.md's 30 kg;
  // a run passes its robot's.
  double robot_weight_N = 30.0 * 9.81;
  double planned_fall_support_fraction = 0.3;
};

// What the arm follows in a trotting stack (TrackingDiagnostics::arm_target) as a number, for the
// CSV log: "joints" 0, "world" 1, "heading" 2, anything else (nullptr, "") -1.
int armTargetCode(const char* arm_target);
// True for "world" and "heading": the arm follows a hand target, ee_ref_* holds it.
bool followsHandTarget(const char* arm_target);

// The settings for a trot on `gait`: its period, its swing (period x (1 - duty factor)) and its
// contact ramp (ticks x control period), with the default settle_s, for a robot of that weight.
LocoMetricsSettings locoMetricsSettings(const plan::GaitParams& gait, double robot_weight_N);

// One control tick as the metrics see it, world frame unless said otherwise.
struct LocoTickInput {
  double t_s = 0.0;
  Eigen::Vector2d base_xy_m = Eigen::Vector2d::Zero();        // the simulated trunk origin
  Eigen::Vector2d base_vel_xy_m_s = Eigen::Vector2d::Zero();  // its horizontal velocity
  double base_z_m = 0.0;                                      // its height (world)
  double base_yaw_rad = 0.0;                                  // its heading
  double base_yaw_rate_rad_s = 0.0;  // world z component of its angular velocity
  // The operator's command: [vx, vy (m/s) in the heading frame, yaw rate (rad/s)].
  Eigen::Vector3d base_vel_cmd = Eigen::Vector3d::Zero();
  bool loco = false;      // the controller reported a trotting stack this tick
  bool trotting = false;  // its gait was "Trotting"
  std::array<bool, control::kNumFeet> stance{};               // the schedule's stance flags
  std::array<bool, control::kNumFeet> scheduled_touchdown{};  // the schedule put the foot down
  std::array<int, control::kNumFeet> touchdown_event{};    // TrackingDiagnostics::touchdown_event
  std::array<bool, control::kNumFeet> foot_contact{};      // the foot touches the ground (physics)
  std::array<double, control::kNumFeet> foot_slide_m_s{};  // |sliding velocity| of its contact
  // The terrain's normal under each foot (physics; zero off the ground) and the controller's
  // estimate of it (TrackingDiagnostics::ground_normal; zero when it has none).
  std::array<Eigen::Vector3d, control::kNumFeet> ground_normal{};
  std::array<Eigen::Vector3d, control::kNumFeet> ground_normal_est{};
  // The world z components of the controller's planned contact forces, summed over the feet
  // (TrackingDiagnostics::foot_force_N; N, loco only).
  double planned_fz_sum_N = 0.0;
  bool standing = false;     // its gait was "Standing" (loco only)
  bool hand_target = false;  // the arm followed a hand target, "world" or "heading" (loco only)
  Eigen::Vector3d ee_target_m = Eigen::Vector3d::Zero();  // the tracking's ee_ref_pos_m
  Eigen::Vector3d ee_sim_m = Eigen::Vector3d::Zero();     // the simulated hand (SimHand)
};

// This tick's findings, for the CSV log.
struct LocoTick {
  // The simulated base's velocity in the heading frame averaged over the last gait period (or the
  // ticks so far, when fewer): [vx, vy (m/s), yaw rate (rad/s)].
  Eigen::Vector3d vel_avg = Eigen::Vector3d::Zero();
  bool steady = false;  // the tick counted in the tracking errors
  std::array<bool, control::kNumFeet> foot_contact{};
  // The simulated hand and its distance from the tracking's ee_ref_pos_m (m), every loco tick
  // (the metrics count it only where the arm follows a hand target); 0 outside loco.
  Eigen::Vector3d ee_sim_m = Eigen::Vector3d::Zero();
  double ee_dev_m = 0.0;
  // The angle between each stance foot's true and estimated ground normals while it touches the
  // ground (rad); 0 otherwise.
  std::array<double, control::kNumFeet> ground_normal_err_rad{};
  // Each foot's sliding path so far in its current stance phase (m): what stance_slip_max_m is
  // the largest of.
  std::array<double, control::kNumFeet> stance_slip_m{};
};

// Reads one tick's inputs: the base from `state` (what the controller saw), contacts and sliding
// from `sim` at the same instant, the command from `op`, the schedule, the gait and the arm's
// target from `tracking` (nullptr or not loco: none of them), and on a loco tick the hand from
// `hand` (the simulation's `ee` site; `hand` is of `sim`).
LocoTickInput locoTickInput(const sim::Simulation& sim, const control::RobotState& state,
                            const control::OperatorCommand& op,
                            const control::TrackingDiagnostics* tracking, SimHand& hand);

class LocoMetrics {
 public:
  // control_period_s: the time between update() calls (s). Throws std::invalid_argument naming
  // the setting when a period or time is not positive and finite.
  explicit LocoMetrics(double control_period_s, const LocoMetricsSettings& settings = {});
  // Once per control tick, in time order. Allocates nothing.
  const LocoTick& update(const LocoTickInput& in);
  // True once a tick reported loco: only then does write() add the keys.
  bool active() const { return loco_seen_; }
  // The trotting keys, if active(). The tracking means and maxima are left out when no tick was
  // in steady state, and the touchdown timing when no scheduled touchdown was resolved (an
  // expectation on them then fails: there was nothing to measure).
  void write(Metrics& metrics) const;

 private:
  // A scheduled touchdown waiting for the end of its matching window.
  struct PendingTouchdown {
    bool active = false;
    double t_scheduled_s = 0.0;
    bool matched = false;
    double error_s = 0.0;  // physical minus scheduled time of the nearest physical touchdown
  };
  struct TouchdownStats {
    long scheduled = 0;  // resolved scheduled touchdowns
    long early = 0, late = 0, missed = 0;
    double error_max_s = 0.0;
  };
  void resolve(const PendingTouchdown& pending, TouchdownStats& stats) const;
  void updateTouchdowns(const LocoTickInput& in);

  double dt_s_;
  LocoMetricsSettings settings_;
  int window_ticks_;  // ticks in one gait period
  int settle_ticks_;  // ticks in settle_s
  double match_window_s_;
  LocoTick tick_;
  bool loco_seen_ = false;
  bool first_ = true;

  double travel_m_ = 0.0;
  Eigen::Vector2d base_xy_prev_m_ = Eigen::Vector2d::Zero();
  // The course: the base's start, its furthest x beyond it and its largest height gain.
  Eigen::Vector3d base_start_m_ = Eigen::Vector3d::Zero();
  double progress_x_m_ = 0.0, climb_z_m_ = 0.0;
  double normal_err_max_rad_ = 0.0;
  long sensed_early_touchdowns_ = 0, extended_swings_ = 0, riser_hits_ = 0;
  long planned_fall_ticks_ = 0;

  std::vector<Eigen::Vector3d> window_;  // heading-frame [vx, vy, yaw rate], a ring
  int window_next_ = 0;
  int window_count_ = 0;
  Eigen::Vector3d cmd_prev_ = Eigen::Vector3d::Zero();
  long ticks_since_change_ = 0;  // since the command last changed (0 at the change)
  long trotting_run_ = 0;        // consecutive trotting ticks since then
  long steady_ticks_ = 0;
  double vel_err_sum_ = 0.0, vel_err_max_ = 0.0;
  double yaw_rate_err_sum_ = 0.0, yaw_rate_err_max_ = 0.0;

  bool loco_prev_ = false;
  std::array<bool, control::kNumFeet> stance_prev_{};
  std::array<double, control::kNumFeet> stance_slip_m_{};
  double stance_slip_max_m_ = 0.0;

  std::array<bool, control::kNumFeet> contact_prev_{};
  std::array<double, control::kNumFeet> last_contact_rise_s_{};
  std::array<bool, control::kNumFeet> contact_rose_{};  // a rising edge was seen
  std::array<PendingTouchdown, control::kNumFeet> pending_{};
  TouchdownStats touchdowns_;

  long ee_dev_ticks_ = 0;  // walking ticks with a hand target
  double ee_dev_max_m_ = 0.0, ee_dev_sq_sum_ = 0.0, ee_dev_all_max_m_ = 0.0;
};

}  // namespace quadarm::app
