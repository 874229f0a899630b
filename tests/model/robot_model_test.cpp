#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "quadarm/model/robot_model.h"

namespace quadarm::model {
namespace {

const std::string kRobot = std::string(QUADARM_MODELS_DIR) + "/quadarm.xml";

TEST(RobotModelTest, HasThePaperRobotsDimensionsAndMass) {
  const RobotModel robot(kRobot);
  EXPECT_EQ(robot.mj().nq, 25);
  EXPECT_EQ(robot.mj().nv, 24);
  EXPECT_EQ(robot.mj().nu, 18);
  EXPECT_NEAR(robot.totalMass_kg(), 30.0, 0.3);
  EXPECT_GE(robot.standTrunkTopHeight_m(), 0.48);
  EXPECT_LE(robot.standTrunkTopHeight_m(), 0.52);
}

TEST(RobotModelTest, LimitsComeFromTheModel) {
  const RobotModel robot(kRobot);
  for (int j = 0; j < kNumJoints; ++j) {
    const JointLimits& lim = robot.limits(j);
    EXPECT_GT(lim.tau_max_Nm, 0.0) << robot.jointName(j);
    EXPECT_GT(lim.qd_max_rad_s, 0.0) << robot.jointName(j);
    EXPECT_TRUE(!lim.position_limited || lim.q_min_rad < lim.q_max_rad) << robot.jointName(j);
  }
  EXPECT_EQ(robot.jointName(0), "FL_hip_joint");
  EXPECT_EQ(robot.jointName(17), "arm_j6");
  EXPECT_DOUBLE_EQ(robot.limits(2).tau_max_Nm, 55.0);  // calf
  EXPECT_DOUBLE_EQ(robot.limits(17).tau_max_Nm, 6.8);  // wrist
}

TEST(RobotModelTest, StandPoseIsWithinJointLimits) {
  const RobotModel robot(kRobot);
  for (int j = 0; j < kNumJoints; ++j) {
    const JointLimits& lim = robot.limits(j);
    const double q = robot.standPose()[7 + j];
    const bool inside = !lim.position_limited || (q >= lim.q_min_rad && q <= lim.q_max_rad);
    EXPECT_TRUE(inside) << robot.jointName(j) << " at " << q << " rad";
  }
}

TEST(RobotModelTest, MissingFileIsAClearError) {
  try {
    RobotModel robot("/nonexistent/robot.xml");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.xml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  }
}

TEST(RobotModelTest, WrongLayoutNamesExpectedAndFound) {
  const std::string path = testing::TempDir() + "/pendulum.xml";
  std::ofstream(path) << "<mujoco><worldbody><body><joint type='hinge'/>"
                         "<geom size='0.1'/></body></worldbody></mujoco>";
  try {
    RobotModel robot(path);
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": nq: expected 25, found 1");
  }
}

}  // namespace
}  // namespace quadarm::model
