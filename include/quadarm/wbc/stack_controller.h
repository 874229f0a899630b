#pragma once
// A whole-body controller of one mode: a task stack (the mode's levels and references) on the
// whole-body core (whole_body_core.h), as a control::Controller. ManipulationController and
// TrotController are this with their stacks.
#include <string>

#include "quadarm/control/controller.h"
#include "quadarm/wbc/hqp_controller.h"
#include "quadarm/wbc/whole_body_core.h"

namespace quadarm::wbc {

template <class Stack, class Config>
class StackController : public control::Controller, public HqpController {
 public:
  StackController(const model::RobotModel& model, const Config& config, std::string name)
      : stack_(model, config), core_(model, config, stack_), name_(std::move(name)) {}
  void reset(const control::RobotState& state) override { core_.reset(state); }
  void compute(const control::RobotState& state, const control::OperatorCommand& op,
               control::JointCommand& command) override {
    core_.compute(state, op, command);
  }
  const control::ControllerCounters& counters() const override { return core_.counters(); }
  std::string name() const override { return name_; }
  const control::TrackingDiagnostics* tracking() const override { return &core_.tracking(); }

  // The HQP of the last tick and its solver, for dumps, tests and diagnostics.
  std::span<const qp::Task> hqpLevels() const override { return core_.levels(); }
  const qp::HqpSolver& hqpSolver() const override { return core_.solver(); }
  // The solver's settings, for tools and tests (for example, to provoke a failing QP).
  qp::HqpSettings& solverSettings() { return core_.solverSettings(); }
  const VectorY& lastSolution() const { return core_.lastSolution(); }
  void continueFrom(const VectorY& y, const control::JointCommand::JointVector* tau_last) {
    core_.continueFrom(y, tau_last);
  }
  const WholeBodyCore& core() const { return core_; }
  const Stack& stack() const { return stack_; }

 private:
  Stack stack_;
  WholeBodyCore core_;
  std::string name_;
};

}  // namespace quadarm::wbc
