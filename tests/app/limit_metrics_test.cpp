// LimitMetrics' torque chatter rule: a controller that is not a trotting stack has ticks where a
// contact changed left out and a 10 % threshold; a trotting stack (TrackingDiagnostics::loco) has
// every tick counted against 15 %. Torque steps are put in by hand as fractions of the limit.
#include <gtest/gtest.h>

#include <string>

#include "quadarm/app/limit_metrics.h"

namespace quadarm::app {
namespace {

const std::string kModels = QUADARM_MODELS_DIR;

const model::RobotModel& robot() {
  static const model::RobotModel model(kModels + "/quadarm.xml");
  return model;
}

// Three ticks of joint 0's feed-forward torque at the given fractions of its limit; FL's contact
// changes (leaves the schedule) at the third.
Metrics chatterRun(bool loco, double frac1, double frac2, double frac3) {
  sim::Simulation sim(kModels + "/scenes/flat.xml", sim::SimConfig{});
  sim.reset(robot().standPose(), Eigen::Matrix<double, control::kNv, 1>::Zero());
  LimitMetrics metrics(robot(), {});
  control::TrackingDiagnostics tracking;
  tracking.loco = loco;
  const double tau_max_Nm = robot().limits(0).tau_max_Nm;
  const double fracs[3] = {frac1, frac2, frac3};
  for (int k = 0; k < 3; ++k) {
    control::JointCommand command;
    command.tau_ff_Nm[0] = fracs[k] * tau_max_Nm;
    tracking.stance[0] = k < 2;
    metrics.update(sim, sim.state(), command, &tracking);
  }
  Metrics m;
  metrics.write(m);
  return m;
}

TEST(LimitMetricsTest, WithoutATrotContactChangesAreLeftOutAndTheThresholdIs10Percent) {
  // 12 % at a steady contact: counted; 12 % back at the contact change: left out.
  const Metrics m = chatterRun(false, 0.0, 0.12, 0.0);
  EXPECT_EQ(m.at("torque_chatter_ticks").get<long>(), 1);
  EXPECT_NEAR(m.at("torque_step_max_frac").get<double>(), 0.12, 1e-12);
}

TEST(LimitMetricsTest, AContactChangeHidesAStepWithoutATrot) {
  const Metrics m = chatterRun(false, 0.0, 0.0, 0.5);
  EXPECT_EQ(m.at("torque_chatter_ticks").get<long>(), 0);
  EXPECT_NEAR(m.at("torque_step_max_frac").get<double>(), 0.0, 1e-12);
}

TEST(LimitMetricsTest, ATrotCountsEveryTickOver15Percent) {
  // 12 % at a steady contact: under 15 %; 16 % at the contact change: counted.
  const Metrics m = chatterRun(true, 0.0, 0.12, 0.28);
  EXPECT_EQ(m.at("torque_chatter_ticks").get<long>(), 1);
  EXPECT_NEAR(m.at("torque_step_max_frac").get<double>(), 0.16, 1e-12);
}

}  // namespace
}  // namespace quadarm::app
