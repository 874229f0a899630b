// Closed-loop and bookkeeping tests of the simulation loop.
#include <gtest/gtest.h>

#include "quadarm/model/robot_model.h"
#include "quadarm/sim/simulation.h"
#include "quadarm/wbc/stand_controller.h"

namespace quadarm::sim {
namespace {

const std::string kModels = QUADARM_MODELS_DIR;

const model::RobotModel& robot() {
  static const model::RobotModel model(kModels + "/quadarm.xml");
  return model;
}

control::JointCommand zeroCommand() {
  return control::JointCommand{};
}

TEST(SimulationTest, StandControllerStandsOnFlatGround) {
  Simulation sim(kModels + "/scenes/flat.xml", SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  wbc::StandController controller(robot(), wbc::StandGains{});
  controller.reset(sim.state());
  control::JointCommand command;
  const control::OperatorCommand op;
  constexpr double kDuration_s = 2.0;
  while (sim.time_s() < kDuration_s) {
    controller.compute(sim.state(), op, command);
    ASSERT_TRUE(sim.stepControlPeriod(command)) << sim.counters().fall_reason;
  }
  const control::RobotState s = sim.state();
  EXPECT_NEAR(s.q[2], robot().standPose()[2], 0.03);  // trunk height within 3 cm of the keyframe
  EXPECT_LT(s.q.head<2>().norm(), 0.02);
  EXPECT_LT(s.v.norm(), 0.05);  // at rest
  EXPECT_EQ(sim.counters().torque_clipped_ticks, 0);
}

TEST(SimulationTest, RunsThePhysicsStepsOfOneControlPeriod) {
  SimConfig config;
  config.physics_rate_hz = 1000.0;
  config.control_rate_hz = 250.0;
  Simulation sim(kModels + "/scenes/flat.xml", config);
  sim.reset(robot().standPose(), model::VectorV::Zero());
  EXPECT_EQ(sim.physicsStepsPerControl(), 4);
  sim.stepControlPeriod(zeroCommand());
  EXPECT_NEAR(sim.time_s(), 0.004, 1e-12);
}

TEST(SimulationTest, RejectsARateThatDoesNotDivide) {
  SimConfig config;
  config.physics_rate_hz = 1000.0;
  config.control_rate_hz = 300.0;
  EXPECT_THROW(Simulation(kModels + "/scenes/flat.xml", config), std::invalid_argument);
}

TEST(SimulationTest, ClipsAndCountsTorquesBeyondTheLimits) {
  Simulation sim(kModels + "/scenes/flat.xml", SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  control::JointCommand command;
  command.tau_ff_Nm.setConstant(1000.0);
  command.tau_ff_Nm[0] = -1000.0;
  sim.stepControlPeriod(command);
  EXPECT_EQ(sim.counters().torque_clipped_ticks, 1);
  for (int j = 0; j < control::kNumJoints; ++j) {
    EXPECT_DOUBLE_EQ(std::abs(sim.appliedTorque()[j]), robot().limits(j).tau_max_Nm);
  }
  EXPECT_LT(sim.appliedTorque()[0], 0.0);
}

TEST(SimulationTest, AppliesTheJointPdOfTheCommandAtThePhysicsRate) {
  Simulation sim(kModels + "/scenes/flat.xml", SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  control::JointCommand command;
  command.kp_Nm_rad.setConstant(10.0);
  command.q_ref_rad = robot().standPose().tail<18>();
  command.q_ref_rad[12] += 0.1;  // arm j1 reference 0.1 rad ahead
  sim.stepControlPeriod(command);
  // The last physics step saw the joint already moving toward the reference: less than kp * 0.1.
  const double tau = sim.appliedTorque()[12];
  EXPECT_GT(tau, 0.0);
  EXPECT_LE(tau, 10.0 * 0.1 + 1e-12);
}

TEST(SimulationTest, PushMovesTheTrunkAndFallIsDetected) {
  Simulation sim(kModels + "/scenes/flat.xml", SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  sim.addPush(Push{"trunk", Eigen::Vector3d(0, 400.0, 0), 0.0, 0.5});
  EXPECT_THROW(sim.addPush(Push{"no_such_body", Eigen::Vector3d::Zero(), 0, 1}),
               std::invalid_argument);
  const control::JointCommand limp = zeroCommand();  // no torque: the robot collapses
  bool upright = true;
  for (int k = 0; k < 1000 && upright; ++k) upright = sim.stepControlPeriod(limp);
  EXPECT_FALSE(upright);
  EXPECT_TRUE(sim.counters().fell);
  EXPECT_FALSE(sim.counters().fall_reason.empty());
  EXPECT_GT(sim.state().q[1], 0.01);  // pushed toward +y
}

TEST(SimulationTest, TerrainHeightFollowsTheSlope) {
  Simulation sim(kModels + "/scenes/slope20.xml", SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  EXPECT_NEAR(sim.terrainHeightBelow(Eigen::Vector3d(-0.5, 0, 1)), 0.0, 1e-9);
  // Somewhere on the up ramp the height grows with tan(20 deg) per metre.
  const double h1 = sim.terrainHeightBelow(Eigen::Vector3d(1.3, 0, 3));
  const double h2 = sim.terrainHeightBelow(Eigen::Vector3d(1.5, 0, 3));
  EXPECT_NEAR((h2 - h1) / 0.2, std::tan(20.0 * M_PI / 180.0), 1e-6);
}

}  // namespace
}  // namespace quadarm::sim
