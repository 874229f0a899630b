#pragma once
// The mode supervisor (issue 10 item 4): the whole-body controller of a run, switching between
// the manipulation stack (Table 1) and the trotting stack (Table 2) on the operator's mode,
// an explicit state machine with guarded transitions:
//
//   Manipulation --(mode locomanipulation or stand)--> Homing --(base within 2 cm and 3 degrees of
//       its nominal pose)--> Loco;  Homing --(not there within homing_timeout_s)--> Manipulation,
//       the request refused;
//   Loco --(mode manipulation)--> Loco, stopping --(all four feet down, the gait standing)-->
//       (for stand_before_manipulation_s) Manipulation.
//
// Homing replaces the operator's twist by one that carries the hand along with the base's way
// home (homing_gain_1_s times the base's pose error, at most homing_speed_m_s): the
// manipulation stack's base task brings the trunk back to the pose manipulation began at, and
// a hand the torso had adapted to does not hold it away. A loco request is not taken on a
// tilted or shifted trunk. Mode stand is the trotting
// stack standing (its base velocity forced to zero). Each switch resets the controller it starts,
// so its references are re-anchored at the measured state. A mode event that cannot be taken
// (one that arrives while homing toward another, a homing that times out) is counted in
// modeEventsRefused() and kept in lastRefusal(), not dropped silently.
#include <string>

#include "quadarm/wbc/hqp_controller.h"
#include "quadarm/wbc/manipulation_controller.h"
#include "quadarm/wbc/trot_controller.h"

namespace quadarm::wbc {

struct SupervisorConfig {
  double home_position_tol_m = 0.02;
  double home_angle_tol_rad = 3.0 * M_PI / 180.0;
  double homing_timeout_s = 3.0;
  double homing_gain_1_s = 1.0;
  double homing_speed_m_s = 0.08;   // the hand's, linear
  double homing_rate_rad_s = 0.25;  // and angular
  // Loco -> manipulation: the gait standing for this long first (s). The first tick of the
  // manipulation stack finds its own force distribution; just after the last touchdown the
  // trot's was still the diagonal's, and the switch stepped a calf's torque by 23 % of its limit.
  double stand_before_manipulation_s = 0.5;
};

enum class SupervisorState { Manipulation, Homing, Loco };
const char* toString(SupervisorState state);

class ModeSupervisor final : public control::Controller, public HqpController {
 public:
  // Starts in initial (manipulation, or loco-manipulation / stand: the trotting stack).
  ModeSupervisor(const model::RobotModel& model, const ManipulationConfig& manipulation,
                 const TrotConfig& trot, control::Mode initial,
                 const SupervisorConfig& config = {});

  void reset(const control::RobotState& state) override;
  void compute(const control::RobotState& state, const control::OperatorCommand& op,
               control::JointCommand& command) override;
  const control::ControllerCounters& counters() const override { return counters_; }
  std::string name() const override { return "wbc"; }
  const control::TrackingDiagnostics* tracking() const override;  // always the same object
  std::span<const qp::Task> hqpLevels() const override;
  const qp::HqpSolver& hqpSolver() const override;

  SupervisorState state() const { return state_; }
  long modeSwitches() const { return switches_; }
  long modeEventsRefused() const { return refused_; }
  const char* lastRefusal() const { return last_refusal_; }  // static storage; "" if none
  const ManipulationController& manipulation() const { return manipulation_; }
  const TrotController& trot() const { return trot_; }

 private:
  bool inLoco() const { return state_ == SupervisorState::Loco; }
  // Mode stand or locomanipulation: the trotting stack's.
  static bool wantsLoco(control::Mode mode) { return mode != control::Mode::Manipulation; }
  bool baseAtHome() const;
  // The active stack's tracking, its levels reported on the union of both stacks' levels (the
  // inactive ones with slack 0), so logs and metrics keep one set of columns through switches.
  void updateTracking();
  void refuse(const char* why);
  // The hand's twist while homing: along with the base toward the base's reference pose.
  Eigen::Matrix<double, 6, 1> homingTwist() const;
  void sumCounters();

  SupervisorConfig config_;
  ManipulationController manipulation_;
  TrotController trot_;
  control::Mode initial_;
  SupervisorState state_ = SupervisorState::Manipulation;
  control::Mode last_mode_ = control::Mode::Manipulation;  // the last mode the operator asked
  control::OperatorCommand op_;  // what the active stack receives this tick
  double homing_s_ = 0.0;
  double standing_s_ = 0.0;  // how long the trot's gait has been standing
  double dt_s_ = 0.002;
  long switches_ = 0, refused_ = 0;
  const char* last_refusal_ = "";
  // The counters of the controllers before their last reset, summed into counters_.
  control::ControllerCounters before_reset_, counters_;
  control::TrackingDiagnostics tracking_;
  // Index of each stack's level p in tracking_'s level list.
  std::array<int, control::kMaxReportedLevels> manipulation_level_{}, trot_level_{};
};

}  // namespace quadarm::wbc
