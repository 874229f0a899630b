#pragma once
// Manipulation mode (paper section 3.1, Table 1): standing on four feet, one HQP controls the whole
// robot at once:
//   level 1a: floating-base dynamics (4) and no contact motion (3), equalities
//   level 1b: friction pyramids, torque limits (8) and joint limits (13-15), inequalities
//   level 2:  end-effector pose (19), reference integrated from the operator's twist
//   level 3:  base pose (21), reference = the pose when manipulation began
//   level 4:  regularisation (small vdot and lambda), so the solution is unique
// Table 1 puts 1a and 1b in one level. In one slack QP they would trade against each other: when
// a limit cannot be met (say a joint already moving faster than its speed limit), the
// least-squares optimum bends the dynamics equation or lets a stance foot accelerate, and eq. (11)
// then gives torques for a motion that physics will not follow. 1a is always satisfiable exactly
// (18 independent rows in 36 unknowns), so solving it first and the inequalities in its null space
// keeps the physics exact and the limits as tight as they can be; every task of the paper keeps
// its place below both.
// Torques come from the actuated rows, eq. (11). When the end effector runs out of reach, level 2
// takes the base's freedom and the torso adapts (Fig. 3-4).
//
// Fallback when the HQP does not solve: hold the last good y (accelerations and forces) and
// recompute the torques from eq. (11) at the current state; after `fallback_hold_ticks` failures
// in a row, damp to the stand pose (joint PD) until the HQP solves again. Both are counted.
#include <vector>

#include "quadarm/control/controller.h"
#include "quadarm/model/robot_dynamics.h"
#include "quadarm/plan/ee_reference.h"
#include "quadarm/qp/hqp.h"
#include "quadarm/wbc/hqp_controller.h"
#include "quadarm/wbc/tasks.h"
#include "quadarm/wbc/var_layout.h"

namespace quadarm::wbc {

struct ManipulationConfig {
  double control_dt_s = 0.002;
  PoseGains ee_gains{1000.0, 75.0, 1000.0, 75.0};
  PoseGains base_gains{400.0, 100.0, 400.0, 100.0};
  FrictionParams friction;
  JointLimitParams joint_limits;
  RegularisationWeights regularisation;
  plan::EeReferenceLimits ee_limits;
  int fallback_hold_ticks = 25;  // 50 ms at 500 Hz of holding the last solution, then damp
  double damp_kp_Nm_rad = 150.0;
  double damp_kd_Nm_s_rad = 5.0;
  int qp_max_iterations = 200;  // per level
};

class ManipulationController final : public control::Controller, public HqpController {
 public:
  // Index of each level in levels().
  static constexpr int kLevelDynamics = 0;
  static constexpr int kLevelLimits = 1;
  static constexpr int kLevelEndEffector = 2;
  static constexpr int kLevelBase = 3;
  static constexpr int kLevelRegularisation = 4;

  ManipulationController(const model::RobotModel& model, const ManipulationConfig& config);
  void reset(const control::RobotState& state) override;
  void compute(const control::RobotState& state, const control::OperatorCommand& op,
               control::JointCommand& command) override;
  const control::ControllerCounters& counters() const override { return counters_; }
  std::string name() const override { return "wbc_manipulation"; }
  const control::TrackingDiagnostics* tracking() const override { return &tracking_; }

  // The HQP of the last tick and its solver, for dumps, tests and diagnostics.
  std::span<const qp::Task> hqpLevels() const override { return levels_; }
  const qp::HqpSolver& hqpSolver() const override { return solver_; }
  // The solver's settings, for tools and tests (for example, to provoke a failing QP).
  qp::HqpSettings& solverSettings() { return solver_.settings(); }
  const VectorY& lastSolution() const { return y_; }

 private:
  void buildLevels(const model::VectorQ& q, const model::VectorV& v);
  void torquesFrom(const VectorY& y, control::JointCommand& command) const;
  void dampToStand(control::JointCommand& command) const;

  const model::RobotModel& model_;
  ManipulationConfig config_;
  model::RobotDynamics dyn_;
  plan::EeReference ee_ref_;
  PoseReference base_ref_;
  model::VectorQ posture_;  // joint posture of the regularisation: the one at reset()
  Contacts contacts_;
  qp::Task dynamics_, contact_, friction_, torque_, joint_limits_;  // parts of level 1
  std::vector<qp::Task> levels_;  // the Table 1 stack, shapes fixed at construction
  qp::HqpSolver solver_;
  VectorY y_ = VectorY::Zero();  // last good solution
  bool have_solution_ = false;
  int failures_in_a_row_ = 0;
  control::ControllerCounters counters_;
  control::TrackingDiagnostics tracking_;
};

}  // namespace quadarm::wbc
