// The manipulation-mode controller: a reachable end-effector step is tracked in closed loop while
// the base stays put; the tick allocates nothing; a failing QP triggers the documented fallback.
#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "quadarm/sim/simulation.h"
#include "quadarm/wbc/manipulation_controller.h"

namespace quadarm::wbc {
namespace {

const std::string kModels = QUADARM_MODELS_DIR;

const model::RobotModel& robot() {
  static const model::RobotModel model(kModels + "/quadarm.xml");
  return model;
}

TEST(ManipulationControllerTest, TracksAReachableEndEffectorStepWhileTheBaseStaysPut) {
  sim::Simulation sim(kModels + "/scenes/flat.xml", sim::SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  ManipulationController controller(robot(), ManipulationConfig{});
  controller.reset(sim.state());
  control::JointCommand command;
  control::OperatorCommand op;
  op.mode = control::Mode::Manipulation;
  Eigen::Vector3d ee_start = Eigen::Vector3d::Zero(), base_start = Eigen::Vector3d::Zero();
  double base_err_max_m = 0.0;
  // 0.2 s still, 0.6 s at 10 cm/s forward-down (6 cm), then 0.7 s holding.
  constexpr double kMoveStart_s = 0.2, kMoveEnd_s = 0.8, kEnd_s = 1.5;
  while (sim.time_s() < kEnd_s - 1e-9) {
    const double t = sim.time_s();
    op.ee_twist.setZero();
    if (t >= kMoveStart_s && t < kMoveEnd_s)
      op.ee_twist.head<3>() = Eigen::Vector3d(0.08, 0.0, -0.06);
    controller.compute(sim.state(), op, command);
    const control::TrackingDiagnostics& d = *controller.tracking();
    if (t == 0.0) {
      ee_start = d.ee_pos_m;
      base_start = d.base_pos_m;
    }
    base_err_max_m = std::max(base_err_max_m, (d.base_pos_m - base_start).norm());
    ASSERT_TRUE(command.tau_ff_Nm.allFinite());
    ASSERT_TRUE(sim.stepControlPeriod(command)) << sim.counters().fall_reason;
  }
  const control::TrackingDiagnostics& d = *controller.tracking();
  const Eigen::Vector3d expected_ee = ee_start + 0.6 * Eigen::Vector3d(0.08, 0.0, -0.06);
  EXPECT_LT((d.ee_ref_pos_m - expected_ee).norm(), 1e-6);  // the reference integrated the twist
  EXPECT_LT((d.ee_pos_m - expected_ee).norm(), 0.003);     // and the hand got there
  EXPECT_LT(base_err_max_m, 0.003);
  EXPECT_EQ(controller.counters().qp_fallback_ticks, 0);
  EXPECT_EQ(sim.counters().torque_clipped_ticks, 0);
}

TEST(ManipulationControllerTest, TickAllocatesNothing) {
  ManipulationController controller(robot(), ManipulationConfig{});
  control::RobotState state;
  state.q = robot().standPose();
  controller.reset(state);
  control::JointCommand command;
  control::OperatorCommand op;
  op.ee_twist << 0.05, 0, 0, 0, 0.1, 0;
  controller.compute(state, op, command);
  test::AllocationScope scope;
  for (int i = 0; i < 20; ++i) {
    state.t_s += 0.002;
    controller.compute(state, op, command);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

// Eq. (11) at a state for a given y, clamped to the motor limits: the oracle of the hold fallback.
// Eq. (11) with the load the controller estimates in the hand (wbc/payload_observer.h) as a known
// wrench at the hand's site.
control::JointCommand::JointVector torquesOf(const control::RobotState& state, const VectorY& y,
                                             const PayloadObserver::Wrench& load) {
  model::RobotDynamics dyn(robot());
  dyn.update(state.q, state.v);
  control::JointCommand::JointVector tau =
      (dyn.M * VarLayout::vdot(y) + dyn.h - dyn.J_ee.transpose() * load)
          .tail<control::kNumJoints>();
  for (int f = 0; f < control::kNumFeet; ++f) {
    tau -= (dyn.J_foot[f].transpose() * VarLayout::force(y, f)).tail<control::kNumJoints>();
  }
  for (int j = 0; j < control::kNumJoints; ++j) {
    tau[j] = std::clamp(tau[j], -robot().limits(j).tau_max_Nm, robot().limits(j).tau_max_Nm);
  }
  return tau;
}

TEST(ManipulationControllerTest, FailedQpHoldsTheLastSolutionThenDampsToStand) {
  ManipulationConfig config;
  config.fallback_hold_ticks = 3;
  ManipulationController controller(robot(), config);
  control::RobotState state;
  state.q = robot().standPose();
  controller.reset(state);
  control::JointCommand command;
  const control::OperatorCommand op;
  controller.compute(state, op, command);
  ASSERT_TRUE(controller.tracking()->qp_solved);
  const VectorY good = controller.lastSolution();

  // The shoulder turning at 1.5 rad/s, beyond its 0.628 rad/s limit: the limit rows are violated
  // at the unconstrained optimum, so the solver must iterate; with no iterations allowed it
  // reports MaxIterations.
  state.v[6 + control::kFirstArmJoint] = 1.5;
  controller.solverSettings().qp.max_iterations = 0;
  controller.solverSettings().warm_start = false;
  for (int k = 1; k <= config.fallback_hold_ticks; ++k) {
    controller.compute(state, op, command);
    ASSERT_FALSE(controller.tracking()->qp_solved);
    EXPECT_STREQ(controller.tracking()->qp_status, "MaxIterations");
    EXPECT_EQ(controller.counters().qp_fallback_ticks, k);
    // Holding: the last good y, with torques recomputed from eq. (11) at the current state.
    EXPECT_TRUE(controller.lastSolution().isApprox(good));
    EXPECT_LT(
        (command.tau_ff_Nm - torquesOf(state, good, controller.core().payloadObserver().wrench()))
            .cwiseAbs()
            .maxCoeff(),
        1e-9);
    EXPECT_EQ(command.kp_Nm_rad.norm(), 0.0);
  }
  controller.compute(state, op, command);  // persisting: damp to the stand pose
  EXPECT_EQ(controller.counters().qp_fallback_ticks, config.fallback_hold_ticks + 1);
  EXPECT_TRUE((command.kp_Nm_rad.array() > 0.0).all());
  EXPECT_TRUE(command.q_ref_rad.isApprox(robot().standPose().tail<control::kNumJoints>()));
  EXPECT_TRUE(command.tau_ff_Nm.allFinite());

  controller.solverSettings().qp.max_iterations = config.qp_max_iterations;  // it recovers
  controller.compute(state, op, command);
  EXPECT_TRUE(controller.tracking()->qp_solved);
  EXPECT_EQ(command.kp_Nm_rad.norm(), 0.0);
  for (int j = 0; j < control::kNumJoints; ++j) {
    EXPECT_LE(std::abs(command.tau_ff_Nm[j]), robot().limits(j).tau_max_Nm);
  }
}

TEST(ManipulationControllerTest, ASolveStoppedBelowTheLimitLevelsIsUsedAndCounted) {
  // Many budgets, from none to plenty: a solve that stops in one of the mode's levels still keeps
  // physics, contacts and joint limits, and its point is used (eq. 11 of it, no fallback); one
  // that stops in the core's levels falls back. Both must occur over the range.
  control::RobotState state;
  state.q = robot().standPose();
  state.v[6 + control::kFirstArmJoint + 1] = 1.2;  // j2 over its speed limit: limits bind
  state.q[2] += 0.08;  // the trunk above the safe set's height band: that level needs slack too
  control::OperatorCommand op;
  op.mode = control::Mode::Manipulation;
  op.ee_twist << 0.3, 0.0, -0.3, 0.0, 0.5, 0.0;
  int partial_seen = 0, fallback_seen = 0;
  for (int budget = 0; budget <= 150; budget += 2) {
    ManipulationController controller(robot(), ManipulationConfig{});
    control::RobotState start;
    start.q = robot().standPose();
    controller.reset(start);
    control::JointCommand command;
    controller.compute(start, op, command);  // a first good solution to hold
    controller.solverSettings().iteration_budget = budget;
    controller.solverSettings().warm_start = false;
    controller.compute(state, op, command);
    const auto& c = controller.counters();
    const control::TrackingDiagnostics& t = *controller.tracking();
    const bool partial = c.qp_partial_ticks == 1, fell_back = c.qp_fallback_ticks == 1;
    partial_seen += partial;
    fallback_seen += fell_back;
    // Never both; a partial tick stopped in a mode level and used the solver's point (eq. 11 of
    // it); a fallback tick stopped in a core level.
    EXPECT_FALSE(partial && fell_back);
    EXPECT_TRUE(!partial || t.qp_failed_level >= WholeBodyCore::kFirstModeLevel);
    EXPECT_TRUE(!partial || controller.lastSolution().isApprox(controller.hqpSolver().solution()));
    const double eq11_error =
        (command.tau_ff_Nm -
         torquesOf(state, controller.lastSolution(), controller.core().payloadObserver().wrench()))
            .cwiseAbs()
            .maxCoeff();
    EXPECT_TRUE(!partial || eq11_error < 1e-9) << eq11_error;
    EXPECT_TRUE(!fell_back ||
                (t.qp_failed_level >= 0 && t.qp_failed_level < WholeBodyCore::kFirstModeLevel));
    EXPECT_EQ(c.friction_violation_ticks, 0);
    EXPECT_EQ(c.torque_saturated_ticks, 0);
  }
  EXPECT_GT(partial_seen, 0);
  EXPECT_GT(fallback_seen, 0);
}

// The slew bound's bookkeeping in the core (CoreConfig::torque_step_max_frac): a solved tick's
// step is held within the bound and counted when the bound holds it; the held fallback's step is
// not counted; after a damped fallback there is no last torque to bound from;
// and a hand-over (continueFrom) bounds the first tick from the torque it is given.
double largestStepFrac(const control::JointCommand::JointVector& a,
                       const control::JointCommand::JointVector& b) {
  double frac = 0.0;
  for (int j = 0; j < control::kNumJoints; ++j) {
    frac = std::max(frac, std::abs(a[j] - b[j]) / robot().limits(j).tau_max_Nm);
  }
  return frac;
}

TEST(ManipulationControllerTest, TheSlewBoundIsCountedOnSolvedTicksAndLiftedAfterADampedFallback) {
  ManipulationConfig config;
  config.fallback_hold_ticks = 1;
  const double bound = config.torque_step_max_frac;
  ASSERT_GT(bound, 0.0);
  ManipulationController controller(robot(), config);
  control::RobotState stand;
  stand.q = robot().standPose();
  controller.reset(stand);
  control::JointCommand command;
  const control::OperatorCommand op;
  controller.compute(stand, op, command);
  const control::JointCommand::JointVector tau_stand = command.tau_ff_Nm;
  ASSERT_EQ(controller.counters().torque_step_bound_ticks, 0);

  // The trunk dropping at 0.5 m/s: braking it needs far more than 9 % of a limit at once.
  control::RobotState falling = stand;
  falling.v[2] = -0.5;
  controller.compute(falling, op, command);
  ASSERT_TRUE(controller.tracking()->qp_solved);
  EXPECT_EQ(controller.counters().torque_step_bound_ticks, 1);
  EXPECT_NEAR(largestStepFrac(command.tau_ff_Nm, tau_stand), bound, 1e-6);
  const control::JointCommand::JointVector tau_bounded = command.tau_ff_Nm;

  // A failing solve: the held solution's torque at this state, not counted.
  controller.solverSettings().qp.max_iterations = 0;
  controller.solverSettings().warm_start = false;
  control::RobotState spinning = falling;
  spinning.v[6 + control::kFirstArmJoint] = 1.5;  // the limit rows now need iterations
  controller.compute(spinning, op, command);
  ASSERT_FALSE(controller.tracking()->qp_solved);
  EXPECT_EQ(controller.counters().torque_step_bound_ticks, 1);
  EXPECT_NE(controller.core().lastTorque(), nullptr);
  controller.compute(spinning, op, command);  // persisting: damped, the driver's PD
  EXPECT_GT(command.kp_Nm_rad.minCoeff(), 0.0);
  EXPECT_EQ(controller.core().lastTorque(), nullptr);

  // Solving again: nothing to bound from, so the first torque is the plan's, in one step.
  controller.solverSettings().qp.max_iterations = config.qp_max_iterations;
  controller.compute(falling, op, command);
  ASSERT_TRUE(controller.tracking()->qp_solved);
  EXPECT_EQ(controller.counters().torque_step_bound_ticks, 1);
  EXPECT_GT(largestStepFrac(command.tau_ff_Nm, tau_bounded), bound);

  // A hand-over from another controller's last torque: the first tick steps from it.
  ManipulationController next(robot(), config);
  next.reset(falling);
  next.continueFrom(controller.lastSolution(), &tau_stand);
  next.compute(falling, op, command);
  ASSERT_TRUE(next.tracking()->qp_solved);
  EXPECT_LE(largestStepFrac(command.tau_ff_Nm, tau_stand), bound + 1e-9);
  EXPECT_EQ(next.counters().torque_step_bound_ticks, 1);
}

}  // namespace
}  // namespace quadarm::wbc
