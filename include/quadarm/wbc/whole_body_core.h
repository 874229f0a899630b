#pragma once
// The whole-body core every HQP mode stands on (docs/wbc.md, "The core and its modes"). Each tick
// it updates the dynamics at the measured state, asks the mode for its contact schedule, builds
// the levels that keep the robot physical, lets the mode write its own task levels below them,
// solves the HQP, turns the solution into torques (eq. 11), checks what it sends, and falls back
// explicitly when the solve fails. Its levels, highest first:
//   physics:      floating-base dynamics (4) and swing feet carry no force (equalities);
//                 friction polygons with normal bounds and torque limits (8) (inequalities).
//                 Always feasible together: joint accelerations are free, so any feasible forces
//                 and torques have a motion (docs/wbc.md). Hence eq. (11) stays inside the motor
//                 limits without a clamp;
//   contacts:     no contact motion (3) of the stance feet; its residual is planned slip;
//   joint_limits: position look-ahead (13-15) and speed limits, as acceleration bounds, the
//                 arm's singular bands, and the elbow and wrist kept off the trunk;
//   ...the mode's levels (manipulation: base safe set, end effector, base pose)...
//   regularisation: small accelerations and forces, joints gently toward a posture.
#include <span>
#include <string>
#include <vector>

#include "quadarm/control/controller.h"
#include "quadarm/model/robot_dynamics.h"
#include "quadarm/qp/hqp.h"
#include "quadarm/wbc/contacts.h"
#include "quadarm/wbc/payload_observer.h"
#include "quadarm/wbc/tasks.h"
#include "quadarm/wbc/var_layout.h"

namespace quadarm::wbc {

struct CoreConfig {
  double control_dt_s = 0.002;
  FrictionParams friction;
  JointLimitParams joint_limits;
  RegularisationWeights regularisation;
  // The no-contact-motion rows bring a stance foot's velocity to zero at this rate (1/s):
  // J_c vdot = -Jdot_c v - K J_c v. 0 keeps whatever velocity the foot has (updateContactTask).
  double contact_velocity_gain_1_s = 0.0;
  int fallback_hold_ticks = 25;  // 50 ms at 500 Hz of holding the last solution, then damp
  double damp_kp_Nm_rad = 150.0;
  double damp_kd_Nm_s_rad = 5.0;
  int qp_max_iterations = 200;  // per level
  // Active-set iterations of a whole solve (HqpSettings::iteration_budget): the deterministic
  // bound on the worst tick; past it the fallback holds the last solution (docs/hqp.md).
  int qp_iteration_budget = 400;
  // The most a joint's eq. (11) torque may change from one tick to the next, as a fraction of its
  // limit, kept as a bound of the physics level (updateTorqueLimitTask); 0 leaves it unbounded.
  // Where a solve's active set changes, the optimum of a lexicographic QP can jump; this bound
  // turns such a jump into a ramp that the levels below absorb. Ticks where it binds are counted.
  double torque_step_max_frac = 0.0;
  // Joints kept on their side of a kinematic singularity, inside the joint-limit level.
  std::vector<SingularBand> singular_bands = armSingularBands();
  // The load in the hand the model does not know, estimated and added to the model's h
  // (wbc/payload_observer.h); off unless a mode turns it on.
  PayloadObserverParams payload_observer;
};

// What a mode sees of the tick while it writes its levels.
struct TickContext {
  const model::RobotDynamics& dyn;
  const model::VectorQ& q;  // unit quaternion
  const model::VectorV& v;
  const control::OperatorCommand& op;
  const Contacts& contacts;
  double dt_s;
  bool in_fallback;                // the last tick's HQP failed: references should hold still
  const PayloadObserver& payload;  // the load estimated in the hand (already in dyn.h)
};

// A mode of the whole-body controller: its contact schedule, its levels and its references.
class TaskStack {
 public:
  virtual ~TaskStack() = default;
  // The mode's levels in priority order (below the core's joint limits, above its
  // regularisation), with the shapes they keep for the whole run. Called once.
  virtual std::vector<qp::Task> makeLevels() const = 0;
  // At the measured state (dyn already updated there).
  virtual void reset(const model::RobotDynamics& dyn, const model::VectorQ& q) = 0;
  // The contact schedule of this tick (a gait advances here, once per tick, before the levels).
  // state: the measured state, with the foot contact sensors when it has them; last: the last
  // tick's solution (its contact forces are what the feet were asked for), nullptr before one.
  virtual void updateContacts(const model::RobotDynamics& dyn, const control::RobotState& state,
                              const control::OperatorCommand& op, const VectorY* last,
                              Contacts& contacts) = 0;
  // Writes the references and the rows of the mode's levels. Allocates nothing.
  virtual void updateLevels(const TickContext& tick, std::span<qp::Task> levels) = 0;
  // The mode's references and measurements for the diagnostics.
  virtual void writeTracking(control::TrackingDiagnostics& tracking) const = 0;
};

class WholeBodyCore {
 public:
  // Levels of the core, in order; the mode's follow, then the regularisation.
  static constexpr int kLevelPhysics = 0;
  static constexpr int kLevelContacts = 1;
  static constexpr int kLevelJointLimits = 2;
  static constexpr int kFirstModeLevel = 3;

  WholeBodyCore(const model::RobotModel& model, const CoreConfig& config, TaskStack& stack);

  void reset(const control::RobotState& state);
  // After reset: the last solution of the controller this one takes over from (a mode switch),
  // so that its forces seed the regularisation's force continuity (and the fallback's hold)
  // instead of the first tick finding its own force distribution from nothing.
  // tau_last: the eq. (11) torque that controller sent on its last tick, where the slew-rate
  // bound (CoreConfig::torque_step_max_frac) continues from; nullptr when it sent none.
  void continueFrom(const VectorY& y, const control::JointCommand::JointVector* tau_last) {
    y_ = y;
    have_solution_ = true;
    have_tau_last_ = tau_last != nullptr;
    if (have_tau_last_) tau_last_ = *tau_last;
  }
  void compute(const control::RobotState& state, const control::OperatorCommand& op,
               control::JointCommand& command);

  const control::ControllerCounters& counters() const { return counters_; }
  const control::TrackingDiagnostics& tracking() const { return tracking_; }
  std::span<const qp::Task> levels() const { return levels_; }
  const qp::HqpSolver& solver() const { return solver_; }
  qp::HqpSettings& solverSettings() { return solver_.settings(); }
  const VectorY& lastSolution() const { return y_; }
  // The eq. (11) torque of the last tick; nullptr before one and after a damped fallback (whose
  // torque is the joint PD's, computed by the driver).
  const control::JointCommand::JointVector* lastTorque() const {
    return have_tau_last_ ? &tau_last_ : nullptr;
  }
  const model::RobotDynamics& dynamics() const { return dyn_; }
  const PayloadObserver& payloadObserver() const { return payload_; }
  const Contacts& contacts() const { return contacts_; }

 private:
  void buildCoreLevels(const model::VectorQ& q, const model::VectorV& v);
  // Eq. (11) at the current state; counts a saturation before the last-resort clamp.
  // from_solve: y is this tick's solution, so the slew-rate bound held; a step at the bound is
  // counted (torque_step_bound_ticks). False for the held fallback.
  void torquesFrom(const VectorY& y, bool from_solve, control::JointCommand& command);
  void dampToStand(const control::RobotState& state, control::JointCommand& command) const;
  // True when y keeps the friction polygons, the normal bounds and the swing pins.
  bool forcesKeepFriction(const VectorY& y) const;
  // first_unsolved: the first level whose status is not Solved, -1 when all are.
  void writeDiagnostics(qp::HqpStatus status, bool solved, int first_unsolved);

  const model::RobotModel& model_;
  CoreConfig config_;
  TaskStack& stack_;
  model::RobotDynamics dyn_;  // its h includes the payload estimate's J_ee^T w after update
  PayloadObserver payload_;
  model::VectorV h_model_ = model::VectorV::Zero();  // the model's own h at this tick
  Contacts contacts_;
  model::VectorQ posture_;  // joint posture of the regularisation: the one at reset()
  qp::Task dynamics_, swing_, friction_, torque_;  // parts of the physics level
  qp::Task joint_limits_, self_collision_;         // parts of the joint-limit level
  SelfCollisionParams self_collision_params_;
  std::vector<qp::Task> levels_;  // shapes fixed at construction
  int mode_levels_ = 0;
  qp::HqpSolver solver_;
  VectorY y_ = VectorY::Zero();  // last good solution
  bool have_solution_ = false;
  control::JointCommand::JointVector tau_last_ = control::JointCommand::JointVector::Zero();
  bool have_tau_last_ = false;
  int failures_in_a_row_ = 0;
  control::ControllerCounters counters_;
  control::TrackingDiagnostics tracking_;
};

}  // namespace quadarm::wbc
