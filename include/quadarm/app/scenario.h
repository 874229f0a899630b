#pragma once
// A scenario file (YAML, format version 1; see docs/scenario_format.md): which scene, which
// controller, how long, a timeline of operator commands and pushes, and the thresholds on the
// metrics that make the run pass.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "quadarm/control/operator_command.h"
#include "quadarm/sim/simulation.h"
#include "quadarm/wbc/manipulation_controller.h"
#include "quadarm/wbc/stand_controller.h"
#include "quadarm/wbc/trot_stack.h"

namespace quadarm::app {

inline constexpr int kScenarioFormatVersion = 1;
inline constexpr double kHoldForever_s = std::numeric_limits<double>::infinity();
inline constexpr double kMaxDuration_s = 3600.0;

// Seeded random operator input over [at_s, at_s + for_s): end-effector twists held for random
// intervals, with random pushes (random_teleop.h). Expanded into ordinary events before a run.
struct RandomTeleop {
  unsigned seed = 0;
  double max_linear_m_s = 0.1;
  double max_angular_rad_s = 0.3;
  double hold_min_s = 0.3, hold_max_s = 2.0;  // how long each twist holds
  double push_force_N = 0.0;                  // pushes on the hand, any direction (0: none)
  double push_trunk_force_N = 0.0;            // pushes on the trunk, horizontal (0: none)
  double push_s = 0.1;                        // duration of each push
  double push_every_min_s = 2.0, push_every_max_s = 6.0;  // time between pushes
  // Base velocity commands (loco mode), held for random intervals like the twists, with stops:
  // vx uniform in [min, max] (m/s), vy and the yaw rate within +-max. All zero: none.
  double base_vx_min_m_s = 0.0, base_vx_max_m_s = 0.0;
  double base_vy_max_m_s = 0.0;
  double base_yaw_rate_max_rad_s = 0.0;
  // Mode switches (issue 10): every [min, max] s a mode other than the last (stand, manipulation,
  // loco-manipulation), and with each loco-manipulation an arm target (joints, world, heading).
  // 0: none.
  double mode_every_min_s = 0.0, mode_every_max_s = 0.0;
};

struct TimelineEvent {
  enum class Kind { EeTwist, BaseVelocity, Mode, ArmTarget, Push, RandomTeleop };
  Kind kind = Kind::EeTwist;
  double at_s = 0.0;
  double for_s = kHoldForever_s;  // how long a twist or velocity lasts; then it returns to zero
  Eigen::Matrix<double, 6, 1> ee_twist = Eigen::Matrix<double, 6, 1>::Zero();  // m/s, rad/s
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();                     // m/s, m/s, rad/s
  control::Mode mode = control::Mode::Stand;
  control::ArmTarget arm_target = control::ArmTarget::Joints;
  sim::Push push;
  RandomTeleop random;
};

struct Expectation {
  enum class Kind { Max, Min, Equals };
  std::string metric;
  Kind kind = Kind::Max;
  double value = 0.0;    // Max / Min: the threshold; Equals: the expected number
  bool is_bool = false;  // Equals on a true/false metric
  bool bool_value = false;
};

struct ControllerConfig {
  std::string type = "stand_pd";  // stand_pd | wbc
  wbc::StandGains stand;
  wbc::ManipulationConfig wbc;  // the whole-body controller (manipulation mode)
  // The whole-body controller trotting (loco-manipulation mode). Its core keys (friction, limits,
  // solver) come from controller.wbc, like the manipulation mode's; its gait from controller.trot.
  wbc::TrotConfig trot;
  // The mode the run starts in: picks the whole-body controller's stack.
  control::Mode mode = control::Mode::Manipulation;
};

struct Scenario {
  std::string path;  // the file it came from
  std::string name;
  std::string description;
  std::string scene_path;  // resolved MJCF scene
  std::string robot_path;  // resolved robot MJCF for the controller's own model
  double duration_s = 10.0;
  sim::SimConfig sim;
  control::Mode initial_mode = control::Mode::Stand;
  ControllerConfig controller;
  Eigen::Vector3d initial_base_offset_m = Eigen::Vector3d::Zero();  // added to the stand pose
  double initial_yaw_rad = 0.0;
  std::vector<TimelineEvent> timeline;  // sorted by at_s
  std::vector<Expectation> expect;
};

// Directory with the robot and scene MJCFs: $QUADARM_MODELS_DIR if set, else the source tree's.
std::string modelsDir();

// The shortest run: one control period (a shorter one would run no control tick).
double minDuration_s(const sim::SimConfig& sim);

// Empty when value_s is a valid run duration for these rates (finite, within [minDuration_s,
// kMaxDuration_s], the range of the file's duration_s); otherwise the one-line message
// "<source>: expected ..., found '<found>'", for --duration (found: the text as given).
std::string durationError(const std::string& source, double value_s, const std::string& found,
                          const sim::SimConfig& sim);

// Reads and validates a scenario file. Throws InputError (one line: file, field, expected, found).
Scenario loadScenario(const std::string& path);

}  // namespace quadarm::app
