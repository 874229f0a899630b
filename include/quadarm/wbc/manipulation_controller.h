#pragma once
// The manipulation-mode controller: the whole-body core (whole_body_core.h) with the manipulation
// stack (manipulation_stack.h). Levels, highest first: physics, contacts, joint_limits, safe_set,
// end_effector, base_pose, regularisation (docs/wbc.md).
#include "quadarm/control/controller.h"
#include "quadarm/wbc/hqp_controller.h"
#include "quadarm/wbc/manipulation_stack.h"
#include "quadarm/wbc/whole_body_core.h"

namespace quadarm::wbc {

class ManipulationController final : public control::Controller, public HqpController {
 public:
  ManipulationController(const model::RobotModel& model, const ManipulationConfig& config);
  void reset(const control::RobotState& state) override { core_.reset(state); }
  void compute(const control::RobotState& state, const control::OperatorCommand& op,
               control::JointCommand& command) override {
    core_.compute(state, op, command);
  }
  const control::ControllerCounters& counters() const override { return core_.counters(); }
  std::string name() const override { return "wbc_manipulation"; }
  const control::TrackingDiagnostics* tracking() const override { return &core_.tracking(); }

  // The HQP of the last tick and its solver, for dumps, tests and diagnostics.
  std::span<const qp::Task> hqpLevels() const override { return core_.levels(); }
  const qp::HqpSolver& hqpSolver() const override { return core_.solver(); }
  // The solver's settings, for tools and tests (for example, to provoke a failing QP).
  qp::HqpSettings& solverSettings() { return core_.solverSettings(); }
  const VectorY& lastSolution() const { return core_.lastSolution(); }
  const WholeBodyCore& core() const { return core_; }
  const ManipulationStack& stack() const { return stack_; }

 private:
  ManipulationStack stack_;
  WholeBodyCore core_;
};

}  // namespace quadarm::wbc
