#include <gtest/gtest.h>

#include <limits>

#include "alloc_counter.h"
#include "quadarm/wbc/safe_command.h"
#include "quadarm/wbc/stand_controller.h"

namespace quadarm::wbc {
namespace {

const model::RobotModel& robot() {
  static const model::RobotModel model(std::string(QUADARM_MODELS_DIR) + "/quadarm.xml");
  return model;
}

TEST(StandControllerTest, NonFiniteStateGivesTheSafeCommandAndIsCounted) {
  StandController controller(robot(), StandGains{});
  control::RobotState state;
  state.q = robot().standPose();
  controller.reset(state);
  state.v[7] = std::numeric_limits<double>::quiet_NaN();
  control::JointCommand command;
  command.tau_ff_Nm.setConstant(5.0);
  controller.compute(state, control::OperatorCommand{}, command);
  EXPECT_EQ(command.tau_ff_Nm.norm(), 0.0);
  EXPECT_EQ(command.kp_Nm_rad.norm(), 0.0);
  EXPECT_TRUE((command.kd_Nm_s_rad.array() == kSafeDamping_Nm_s_rad).all());
  EXPECT_EQ(controller.counters().nonfinite_state_ticks, 1);
  state.q[0] = std::numeric_limits<double>::infinity();
  state.v[7] = 0.0;
  controller.compute(state, control::OperatorCommand{}, command);
  EXPECT_EQ(controller.counters().nonfinite_state_ticks, 2);
  EXPECT_TRUE(command.tau_ff_Nm.allFinite());
}

TEST(StandControllerTest, HoldsTheStandPoseWithGravityFeedForward) {
  StandController controller(robot(), StandGains{});
  control::RobotState state;
  state.q = robot().standPose();
  controller.reset(state);
  control::JointCommand command;
  controller.compute(state, control::OperatorCommand{}, command);
  EXPECT_TRUE(command.q_ref_rad.isApprox(robot().standPose().tail<18>()));
  // Standing, the knees carry the weight: the calf feed-forward torques are well away from zero.
  for (int leg = 0; leg < 4; ++leg) EXPECT_GT(std::abs(command.tau_ff_Nm[3 * leg + 2]), 2.0);
  EXPECT_EQ(controller.counters().nonfinite_state_ticks, 0);
}

TEST(StandControllerTest, TickAllocatesNothing) {
  StandController controller(robot(), StandGains{});
  control::RobotState state;
  state.q = robot().standPose();
  controller.reset(state);
  control::JointCommand command;
  controller.compute(state, control::OperatorCommand{}, command);
  test::AllocationScope scope;
  for (int i = 0; i < 10; ++i) controller.compute(state, control::OperatorCommand{}, command);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace quadarm::wbc
