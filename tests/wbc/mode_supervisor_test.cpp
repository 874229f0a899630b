// The mode supervisor (issue 10 item 4), closed loop on the simulated robot: manipulation to
// loco-manipulation and back through its guards (the base at home; four feet down before a trot
// ends), a switch that cannot be taken reported and not retried, and the torques continuous
// across every switch.
#include <gtest/gtest.h>

#include "quadarm/sim/simulation.h"
#include "quadarm/wbc/mode_supervisor.h"

namespace quadarm::wbc {
namespace {

const std::string kModels = QUADARM_MODELS_DIR;

const model::RobotModel& robot() {
  static const model::RobotModel model(kModels + "/quadarm.xml");
  return model;
}

ManipulationConfig manipulationConfig() {
  ManipulationConfig c;
  c.control_dt_s = 0.002;
  return c;
}

TrotConfig trotConfig() {
  TrotConfig c;
  c.control_dt_s = 0.002;
  c.gait.control_period_s = 0.002;
  return c;
}

// Runs the supervisor on the robot, the operator's command given per tick by `op_at(t)`.
struct SupervisedRun {
  sim::Simulation sim{kModels + "/scenes/flat.xml", sim::SimConfig{}};
  ModeSupervisor supervisor;
  control::JointCommand command;
  double torque_step_max_frac_at_switch = 0.0;

  SupervisedRun(control::Mode initial, const SupervisorConfig& config = {})
      : supervisor(robot(), manipulationConfig(), trotConfig(), initial, config) {
    sim.reset(robot().standPose(), model::VectorV::Zero());
    supervisor.reset(sim.state());
  }

  template <class OpAt>
  void until(double t_end_s, OpAt op_at) {
    while (sim.time_s() < t_end_s - 1e-9) {
      const control::OperatorCommand op = op_at(sim.time_s());
      const long switches = supervisor.modeSwitches();
      const control::JointCommand::JointVector tau_before = command.tau_ff_Nm;
      supervisor.compute(sim.state(), op, command);
      ASSERT_TRUE(command.tau_ff_Nm.allFinite());
      if (supervisor.modeSwitches() != switches) {
        for (int j = 0; j < control::kNumJoints; ++j) {
          const double frac =
              std::abs(command.tau_ff_Nm[j] - tau_before[j]) / robot().limits(j).tau_max_Nm;
          torque_step_max_frac_at_switch = std::max(torque_step_max_frac_at_switch, frac);
        }
      }
      ASSERT_TRUE(sim.stepControlPeriod(command)) << sim.counters().fall_reason;
    }
  }
};

control::OperatorCommand command(control::Mode mode, double vx_m_s = 0.0) {
  control::OperatorCommand op;
  op.mode = mode;
  op.base_velocity.x() = vx_m_s;
  return op;
}

TEST(ModeSupervisorTest, ManipulationToTrotAndBackThroughTheGuards) {
  SupervisedRun run(control::Mode::Manipulation);
  run.until(0.5, [](double) { return command(control::Mode::Manipulation); });
  EXPECT_EQ(run.supervisor.state(), SupervisorState::Manipulation);
  // Loco-manipulation, walking: the base is at home (nothing moved it), so it switches at once.
  run.until(1.5, [](double) { return command(control::Mode::LocoManipulation, 0.2); });
  EXPECT_EQ(run.supervisor.state(), SupervisorState::Loco);
  EXPECT_EQ(run.supervisor.modeSwitches(), 1);
  EXPECT_EQ(run.supervisor.trot().stack().gait().mode(), plan::GaitMode::Trotting);
  // Manipulation asked mid-trot, the operator still pushing forward: the supervisor stops the
  // trot first (the base velocity withheld) and switches only on four feet.
  bool trotted_after_request = false;
  run.until(3.5, [&](double) {
    const bool walking = run.supervisor.state() == SupervisorState::Loco &&
                         run.supervisor.trot().stack().gait().mode() != plan::GaitMode::Standing;
    trotted_after_request = trotted_after_request || walking;
    return command(control::Mode::Manipulation, 0.2);
  });
  EXPECT_TRUE(trotted_after_request);  // it did not switch with feet in the air
  EXPECT_EQ(run.supervisor.state(), SupervisorState::Manipulation);
  EXPECT_EQ(run.supervisor.modeSwitches(), 2);
  EXPECT_EQ(run.supervisor.modeEventsRefused(), 0);
  EXPECT_EQ(run.supervisor.counters().mode_switches, 2);
  EXPECT_EQ(run.supervisor.counters().qp_fallback_ticks, 0);
  EXPECT_EQ(run.supervisor.counters().friction_violation_ticks, 0);
  EXPECT_EQ(run.supervisor.counters().torque_saturated_ticks, 0);
  // The references were re-anchored: no switch stepped a torque by more than the documented
  // bound, 20 % of its limit (measured: 7.5 % into the trot, 15 % out of it, where the
  // manipulation stack's first tick moves 25 N of the load from the hind feet to the front).
  EXPECT_LT(run.torque_step_max_frac_at_switch, 0.20);
  // One set of level names through both stacks: each stack's levels are in the list.
  const control::TrackingDiagnostics& t = *run.supervisor.tracking();
  EXPECT_EQ(t.num_levels, 10);  // 7 of manipulation, 8 of the trot, 5 shared
}

TEST(ModeSupervisorTest, AHomingThatCannotSucceedIsRefusedReportedAndNotRetried) {
  SupervisorConfig config;
  config.home_position_tol_m = 1e-9;  // never close enough
  config.homing_timeout_s = 0.2;
  SupervisedRun run(control::Mode::Manipulation, config);
  run.until(0.1, [](double) { return command(control::Mode::Manipulation); });
  run.until(0.2, [](double) { return command(control::Mode::LocoManipulation); });
  EXPECT_EQ(run.supervisor.state(), SupervisorState::Homing);
  run.until(1.0, [](double) { return command(control::Mode::LocoManipulation); });
  EXPECT_EQ(run.supervisor.state(), SupervisorState::Manipulation);  // held, not retried
  EXPECT_EQ(run.supervisor.modeEventsRefused(), 1);
  EXPECT_EQ(run.supervisor.counters().mode_events_refused, 1);
  EXPECT_NE(std::string(run.supervisor.lastRefusal()).find("refused"), std::string::npos);
  EXPECT_EQ(run.supervisor.modeSwitches(), 0);
}

TEST(ModeSupervisorTest, StandIsTheTrottingStackOnFourFeet) {
  SupervisedRun run(control::Mode::LocoManipulation);
  run.until(1.0, [](double) { return command(control::Mode::Stand, 0.3); });
  EXPECT_EQ(run.supervisor.state(), SupervisorState::Loco);
  EXPECT_EQ(run.supervisor.trot().stack().gait().mode(), plan::GaitMode::Standing);
  EXPECT_LT(std::abs(run.sim.state().q[0]), 0.05);  // the 0.3 m/s was not obeyed
}

}  // namespace
}  // namespace quadarm::wbc
