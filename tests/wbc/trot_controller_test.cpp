// The trotting controller (issue 9): 3 s of closed-loop trotting on flat ground without a fall,
// at the commanded speed, with the feet actually leaving the ground and the limits kept; a tick
// that allocates nothing through lift-offs, touchdowns and replans.
#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "quadarm/sim/simulation.h"
#include "quadarm/wbc/trot_controller.h"

namespace quadarm::wbc {
namespace {

const std::string kModels = QUADARM_MODELS_DIR;

const model::RobotModel& robot() {
  static const model::RobotModel model(kModels + "/quadarm.xml");
  return model;
}

TEST(TrotControllerTest, TrotsForwardThreeSecondsAtTheCommandedSpeed) {
  sim::Simulation sim(kModels + "/scenes/flat.xml", sim::SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  TrotController controller(robot(), TrotConfig{});
  controller.reset(sim.state());
  control::JointCommand command;
  control::OperatorCommand op;
  op.mode = control::Mode::LocoManipulation;
  op.base_velocity = Eigen::Vector3d(0.3, 0.0, 0.0);
  const double x0 = sim.state().q[0];
  double x_at_1s = 0.0, max_foot_z = 0.0;
  bool saw_two_feet = false;
  while (sim.time_s() < 3.0 - 1e-9) {
    if (std::abs(sim.time_s() - 1.0) < 1e-9) x_at_1s = sim.state().q[0];
    controller.compute(sim.state(), op, command);
    const control::TrackingDiagnostics& d = *controller.tracking();
    int stance = 0;
    for (int f = 0; f < control::kNumFeet; ++f) {
      stance += d.stance[f] ? 1 : 0;
      max_foot_z = std::max(max_foot_z, d.foot_pos_m[f].z());
    }
    saw_two_feet = saw_two_feet || stance == 2;
    ASSERT_TRUE(command.tau_ff_Nm.allFinite());
    ASSERT_TRUE(sim.stepControlPeriod(command)) << sim.counters().fall_reason;
  }
  // Two seconds after the start-up, the mean forward speed is the command's within 0.05 m/s.
  const double speed_m_s = (sim.state().q[0] - x_at_1s) / 2.0;
  EXPECT_NEAR(speed_m_s, 0.3, 0.05);
  EXPECT_GT(sim.state().q[0] - x0, 0.5);
  EXPECT_TRUE(saw_two_feet);          // it trots: a diagonal pair alone carries the robot
  EXPECT_GT(max_foot_z, 0.05);        // and the swing feet lift (0.08 m apex)
  EXPECT_GT(sim.state().q[2], 0.38);  // the trunk stays up
  EXPECT_EQ(controller.counters().qp_fallback_ticks, 0);
  EXPECT_EQ(controller.counters().torque_saturated_ticks, 0);
  EXPECT_EQ(controller.counters().friction_violation_ticks, 0);
  EXPECT_EQ(sim.counters().torque_clipped_ticks, 0);
}

TEST(TrotControllerTest, TickAllocatesNothingThroughLiftOffsTouchdownsAndReplans) {
  sim::Simulation sim(kModels + "/scenes/flat.xml", sim::SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  TrotController controller(robot(), TrotConfig{});
  controller.reset(sim.state());
  control::JointCommand command;
  control::OperatorCommand op;
  op.base_velocity = Eigen::Vector3d(0.2, 0.0, 0.3);
  controller.compute(sim.state(), op, command);
  ASSERT_TRUE(sim.stepControlPeriod(command));
  long touchdowns = 0;
  std::size_t allocations = 0;
  // 0.8 s: more than a gait period, so every foot lifts off and lands, and the MPC replans.
  for (int i = 0; i < 400; ++i) {
    {
      test::AllocationScope scope;
      controller.compute(sim.state(), op, command);
      allocations += scope.allocations();
    }
    for (int f = 0; f < control::kNumFeet; ++f) {
      touchdowns += controller.tracking()->scheduled_touchdown[f] ? 1 : 0;
    }
    ASSERT_TRUE(sim.stepControlPeriod(command));
  }
  EXPECT_GE(touchdowns, 4);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace quadarm::wbc
