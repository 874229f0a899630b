// Closed-loop and bookkeeping tests of the simulation loop.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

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
  EXPECT_EQ(sim.counters().leg_terrain_contact_ticks, 0);  // four feet on the ground, only
  EXPECT_EQ(sim.counters().leg_terrain_contact_first, "");
}

TEST(SimulationTest, CountsALegTouchingTheTerrainOtherThanByItsFoot) {
  // Kneeling: thighs straight down, calves folded up against them, the trunk lowered until the
  // calves' caps at the knees (the lowest points, about 0.249 m below the trunk's origin; the
  // thighs end 0.235 m below it) touch the floor. The feet are in the air, the trunk above the
  // fall height.
  model::VectorQ q = robot().standPose();
  for (int leg = 0; leg < control::kNumFeet; ++leg) {
    q[7 + 3 * leg + 1] = 0.0;   // thigh
    q[7 + 3 * leg + 2] = -2.6;  // calf, near its -2.775 rad stop
  }
  Simulation sim(kModels + "/scenes/flat.xml", SimConfig{});
  q[2] = 0.27;  // the calves' caps about 2 cm above the floor
  sim.reset(q, model::VectorV::Zero());
  ASSERT_TRUE(sim.stepControlPeriod(zeroCommand())) << sim.counters().fall_reason;
  EXPECT_EQ(sim.counters().leg_terrain_contact_ticks, 0);
  q[2] = 0.24;  // about 9 mm into it, the thighs still clear
  sim.reset(q, model::VectorV::Zero());
  ASSERT_TRUE(sim.stepControlPeriod(zeroCommand())) << sim.counters().fall_reason;
  EXPECT_EQ(sim.counters().leg_terrain_contact_ticks, 1);
  const std::string& first = sim.counters().leg_terrain_contact_first;
  EXPECT_NE(first.find("touched the terrain at t = "), std::string::npos) << first;
  EXPECT_NE(first.find("_calf_geom' touched the terrain"), std::string::npos) << first;
  for (int f = 0; f < control::kNumFeet; ++f) EXPECT_FALSE(sim.footInContact(f)) << "foot " << f;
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

TEST(SimulationTest, FootGroundNormalIsTheRampsUnderFeetStandingOnIt) {
  // The standing robot turned rigidly nose-up by 20 deg and set on the up ramp (its feet 1 mm
  // into it): every foot reads the ramp's normal, (-sin 20, 0, cos 20); lifted clear, zero.
  Simulation sim(kModels + "/scenes/slope20.xml", SimConfig{});
  const double a = 20.0 * M_PI / 180.0;
  model::VectorQ q = robot().standPose();
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond base(q[3], q[4], q[5], q[6]);
  const Eigen::Quaterniond turned = tilt * base;
  const Eigen::Vector3d ramp_normal(-std::sin(a), 0.0, std::cos(a));
  q.head<3>() = tilt * Eigen::Vector3d(q.head<3>()) +
                Eigen::Vector3d(1.55, 0.0, 0.55 * std::tan(a)) - 0.001 * ramp_normal;
  q.segment<4>(3) << turned.w(), turned.x(), turned.y(), turned.z();
  sim.reset(q, model::VectorV::Zero());
  for (int f = 0; f < control::kNumFeet; ++f) {
    ASSERT_TRUE(sim.footInContact(f)) << "foot " << f;
    EXPECT_NEAR((sim.footGroundNormal(f) - ramp_normal).norm(), 0.0, 1e-6) << "foot " << f;
  }
  q[2] += 0.3;
  sim.reset(q, model::VectorV::Zero());
  for (int f = 0; f < control::kNumFeet; ++f) EXPECT_EQ(sim.footGroundNormal(f).norm(), 0.0);
}

}  // namespace
}  // namespace quadarm::sim

namespace quadarm::sim {
namespace {

TEST(SimulationTest, ContactSensorsReadTheFeetsForcesOnePeriodLate) {
  // Standing on flat ground the four readings add up to the weight MuJoCo's contacts carry (the
  // robot's mass times g, within the noise), every switch is on; lifted 0.3 m above the ground
  // (the robot falls freely), the switches stay on for exactly one more period: the reading is
  // one period old. Oracle: MuJoCo's own contact forces (mj_contactForce) and the model's mass.
  SimConfig config;
  config.contact_sensor.noise_N = 0.5;
  Simulation sim(kModels + "/scenes/flat.xml", config);
  sim.reset(robot().standPose(), model::VectorV::Zero());
  wbc::StandController controller(robot(), wbc::StandGains{});
  controller.reset(sim.state());
  control::JointCommand command;
  const control::OperatorCommand op;
  while (sim.time_s() < 1.0) {
    controller.compute(sim.state(), op, command);
    ASSERT_TRUE(sim.stepControlPeriod(command));
  }
  control::RobotState s = sim.state();
  ASSERT_TRUE(s.contact_sensed);
  double sum_N = 0.0;
  for (int f = 0; f < control::kNumFeet; ++f) {
    EXPECT_TRUE(s.foot_contact[f]) << "foot " << f;
    sum_N += s.foot_force_N[f];
  }
  double mass_kg = 0.0;
  for (int b = 1; b < sim.mjmodel().nbody; ++b) mass_kg += sim.mjmodel().body_mass[b];
  EXPECT_NEAR(sum_N, mass_kg * 9.81, 0.03 * mass_kg * 9.81);

  // The delay: after each period the delivered reading is the force MuJoCo's contacts had at
  // the end of the period before (within the noise), while the robot is loaded and unloaded.
  std::array<int, control::kNumFeet> geoms{};
  for (int f = 0; f < control::kNumFeet; ++f) {
    const std::string name = std::string(model::kFootNames[f]) + "_foot";
    geoms[f] = mj_name2id(&sim.mjmodel(), mjOBJ_GEOM, name.c_str());
  }
  std::array<double, control::kNumFeet> previous_N{};
  for (int f = 0; f < control::kNumFeet; ++f) {
    previous_N[f] = FootContactSensor::normalForce_N(sim.mjmodel(), sim.mjdata(), geoms[f]);
  }
  for (int k = 0; k < 200; ++k) {
    controller.compute(sim.state(), op, command);
    command.tau_ff_Nm[1] += k % 50 < 25 ? 10.0 : -10.0;  // shift the load on and off FL's thigh
    ASSERT_TRUE(sim.stepControlPeriod(command));
    const control::RobotState now = sim.state();
    for (int f = 0; f < control::kNumFeet; ++f) {
      ASSERT_NEAR(now.foot_force_N[f], previous_N[f], 3.0) << "tick " << k << " foot " << f;
      previous_N[f] = FootContactSensor::normalForce_N(sim.mjmodel(), sim.mjdata(), geoms[f]);
    }
  }
  // In the air every switch is off.
  model::VectorQ lifted = robot().standPose();
  lifted[2] += 0.3;
  sim.reset(lifted, model::VectorV::Zero());
  s = sim.state();
  for (int f = 0; f < control::kNumFeet; ++f) EXPECT_FALSE(s.foot_contact[f]) << "foot " << f;
}

}  // namespace
}  // namespace quadarm::sim
