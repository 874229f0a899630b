#pragma once
// The interface every controller implements. It sees only RobotState and OperatorCommand and
// returns a JointCommand: no simulator types, so the same controller can drive hardware.
#include <array>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "quadarm/control/joint_command.h"
#include "quadarm/control/operator_command.h"
#include "quadarm/control/robot_state.h"

namespace quadarm::control {

// Counters a controller reports for the run metrics.
struct ControllerCounters {
  long qp_fallback_ticks = 0;  // ticks where the QP did not solve and the fallback acted
  // Ticks where the solve stopped early below the controller's own limit levels: its point kept
  // physics, contacts and joint limits and was used; only the mode's lower tasks waited.
  long qp_partial_ticks = 0;
  long nonfinite_state_ticks =
      0;  // ticks where the state had NaN/inf and the safe command was sent
  // Ticks where the controller's own eq. (11) torque exceeded a motor limit before any clamp.
  long torque_saturated_ticks = 0;
  // Ticks where a commanded stance force left the controller's friction polygon or its normal
  // force bounds, or a swing foot was commanded a force (relative tolerance 1e-6).
  long friction_violation_ticks = 0;
  // Ticks where the controller's torque slew-rate bound held a joint's torque step
  // (wbc::CoreConfig::torque_step_max_frac): where its solve would otherwise have jumped.
  long torque_step_bound_ticks = 0;
  // Mode switches taken, and mode events refused (wbc/mode_supervisor.h); 0 for one-mode
  // controllers.
  long mode_switches = 0;
  long mode_events_refused = 0;
};

// Levels of a whole-body controller's HQP reported per tick, at most this many.
inline constexpr int kMaxReportedLevels = 12;

// What a tracking controller aimed at and what it measured this tick, world frame, for metrics,
// logs and plots.
struct TrackingDiagnostics {
  Eigen::Vector3d ee_ref_pos_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ee_ref_R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d ee_pos_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ee_R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d base_ref_pos_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d base_ref_R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d base_pos_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d base_R = Eigen::Matrix3d::Identity();
  std::array<Eigen::Vector3d, kNumFeet> foot_pos_m{};
  std::array<Eigen::Vector3d, kNumFeet> foot_force_N{};  // the controller's contact forces
  bool qp_solved = true;  // the whole-body QP solved this tick (false: the fallback acted)
  const char* qp_status = "Solved";  // the solver's status name (static storage)
  int qp_failed_level = -1;          // first level that did not solve (0-based), -1 when all did
  // Active-set iterations the HQP spent this tick, all levels (its deterministic work; the
  // budget is CoreConfig::qp_iteration_budget).
  int qp_iterations = 0;

  // The HQP's levels this tick: names (static storage while the controller lives) and the slack
  // norm each level needed (|max(0, D y - f)| in its scaled rows; docs/wbc.md).
  int num_levels = 0;
  std::array<const char*, kMaxReportedLevels> level_names{};
  std::array<double, kMaxReportedLevels> level_slack{};
  std::array<bool, kNumFeet> stance{true, true, true, true};  // the contact schedule this tick

  // The operator's end-effector command and what the governor made of it (world frame).
  Eigen::Matrix<double, 6, 1> ee_cmd_twist = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> ee_ref_twist = Eigen::Matrix<double, 6, 1>::Zero();
  double ee_refused_m = 0.0;    // integral of |v_cmd - v_ref| since the command last changed
  double ee_refused_rad = 0.0;  // the same for the angular part
  bool ee_at_boundary = false;  // the reachable set stopped the reference this tick
  // The load in the hand the controller estimates and compensates (kg; 0 without an observer).
  double payload_est_kg = 0.0;

  // Trotting (a loco stack); left at these defaults by the other modes.
  bool loco = false;  // the fields below are a trotting stack's
  // The controller may trot in this run (it switches modes): logs keep the trot's columns.
  bool may_trot = false;
  const char* gait_mode = "";  // "Standing", "Trotting", "Stopping" (static storage)
  Eigen::Vector3d base_vel_cmd = Eigen::Vector3d::Zero();   // [vx, vy (m/s) heading, yaw rate]
  Eigen::Vector3d com_ref_pos_m = Eigen::Vector3d::Zero();  // the MPC's CoM reference, world
  Eigen::Vector3d com_ref_vel_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_pos_m = Eigen::Vector3d::Zero();  // measured (the controller's model)
  Eigen::Vector3d com_vel_m_s = Eigen::Vector3d::Zero();
  double yaw_ref_rad = 0.0;                         // the base's reference yaw
  Eigen::Vector2d zmp_m = Eigen::Vector2d::Zero();  // the current step's ZMP, world x, y
  // The ground the trunk's references follow (the blind trot's filtered terrain plane): its
  // height under the base (world z, m) and its rise along the heading (rad, > 0 uphill ahead;
  // the trunk's pitch reference is this, nose up).
  double ground_height_m = 0.0;
  double ground_rise_rad = 0.0;
  // The walking speed the trot allows after the slopes it walked (m/s; +infinity when it
  // remembers none, or while it climbs; plan/slope_speed_limit.h): the horizontal norm of the
  // shaped command base_vel_cmd is held to it, ramping down at the command's acceleration limit
  // (1 m/s^2) when it engages.
  double base_speed_limit_m_s = std::numeric_limits<double>::infinity();
  std::array<Eigen::Vector3d, kNumFeet> foothold_m{};  // a swing foot's target; else its position
  std::array<Eigen::Vector3d, kNumFeet> foot_ref_pos_m{};  // the swing reference (stance: position)
  // The schedule put this foot down at this tick (a scheduled touchdown), for timing metrics.
  std::array<bool, kNumFeet> scheduled_touchdown{};
  // What the contact sensors made of the schedule this tick (docs/wbc.md, "Touchdown events"):
  // 0 nothing, 1 an early touchdown ended the swing, 2 no contact at the scheduled touchdown:
  // the swing is extended down, 3 an extended swing touched down (or reached its depth), 4 a
  // riser hit restarted the swing (a contact in its first half).
  std::array<int, kNumFeet> touchdown_event{};
  // Each foot's estimated ground normal (unit, world; zero when the stack has none): the blind
  // trot's per-foot ground (docs/wbc.md, "Blind terrain").
  std::array<Eigen::Vector3d, kNumFeet> ground_normal{};
  // What the arm follows while in this mode (static storage): "joints" (held at its angles;
  // ee_ref_* is then the hand's measured pose), "world" (a world-fixed hand target, the chicken
  // head) or "heading" (a target carried in the base's heading frame). ee_ref_* holds the
  // target, world frame, and ee_pos_m / ee_R the hand as the controller's model measures it.
  const char* arm_target = "";
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Called once before the first tick, with the initial state.
  virtual void reset(const RobotState& state) = 0;
  // One control tick. Must not allocate on the heap and must write finite values into `command`.
  virtual void compute(const RobotState& state, const OperatorCommand& op,
                       JointCommand& command) = 0;
  virtual const ControllerCounters& counters() const = 0;
  virtual std::string name() const = 0;
  // Tracking diagnostics of the last tick, or nullptr for controllers that track nothing.
  virtual const TrackingDiagnostics* tracking() const { return nullptr; }
};

}  // namespace quadarm::control
