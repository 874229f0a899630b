// plan::SlopeSpeedLimit: its bound against a LIP step integrated numerically (the oracle: the
// backward lean a periodic fixed-ZMP step needs at its start), and its memory of the slopes.
#include "quadarm/plan/slope_speed_limit.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace quadarm::plan {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector2d gradientOf(double slope_rad, double heading_rad = 0.0) {
  return std::tan(slope_rad) * Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad));
}

// Walks `distance_m` at 0.3 m/s on ground of this gradient, one 2 ms tick at a time.
void walk(SlopeSpeedLimit& limit, const Eigen::Vector2d& gradient, double distance_m) {
  const double speed_m_s = 0.3, dt_s = 0.002;
  const int ticks = static_cast<int>(std::lround(distance_m / (speed_m_s * dt_s)));
  for (int i = 0; i < ticks; ++i) limit.update(gradient, speed_m_s, dt_s);
}

// The largest |x - p| / h over one periodic LIP step of mean speed v: x'' = (g / h) (x - p)
// integrated with small steps from the x(0) - p and x'(0) that make the step periodic (the CoM
// ends as far ahead of the ZMP as it began behind it, at the speed it began with).
double periodicStepLean(double v_m_s, double h_m, double T_s) {
  const double g = 9.81, w = std::sqrt(g / h_m);
  // Periodic: x(t) - p = d sinh(w (t - T/2)) / sinh(w T/2), mean speed 2 d / T.
  const double d = v_m_s * T_s / 2.0;
  double x = -d, xd = d * w * std::cosh(w * T_s / 2.0) / std::sinh(w * T_s / 2.0);
  double lean_max = std::abs(x) / h_m;
  const int n = 200000;
  const double dt = T_s / n;
  for (int i = 0; i < n; ++i) {  // semi-implicit Euler
    xd += w * w * x * dt;
    x += xd * dt;
    lean_max = std::max(lean_max, std::abs(x) / h_m);
  }
  EXPECT_NEAR(x, d, 1e-4 * d);  // periodic: it ends as far ahead as it began behind
  return lean_max;
}

TEST(SlopeSpeedLimit, NoLimitBeforeASlopeAndNoneOnLevelGround) {
  SlopeSpeedLimit limit{SlopeSpeedLimitParams{}};
  EXPECT_TRUE(std::isinf(limit.limit_m_s()));
  walk(limit, gradientOf(5.0 * kDeg), 2.0);  // under level_rad (0.1 rad = 5.7 degrees)
  EXPECT_TRUE(std::isinf(limit.limit_m_s()));
  EXPECT_EQ(limit.rememberedSlope_rad(), 0.0);
}

TEST(SlopeSpeedLimit, AtTheLimitAPeriodicLipStepLeansBackExactlyWhatTheConeLeaves) {
  SlopeSpeedLimitParams p;
  p.com_height_m = 0.45;
  p.step_duration_s = 0.25;
  const SlopeSpeedLimit limit(p);
  for (double slope_deg : {5.0, 10.0, 15.0, 20.0}) {
    const double slope = slope_deg * kDeg;
    const double v_brake = limit.limitOnSlope_m_s(slope) / p.allowance;
    const double lean = periodicStepLean(v_brake, p.com_height_m, p.step_duration_s);
    EXPECT_NEAR(std::atan(lean), std::atan(p.mu) - slope, 1e-6) << slope_deg << " degrees";
  }
  // The trot's figures on 20 degrees: 0.266 m/s braked, 0.301 allowed.
  EXPECT_NEAR(limit.limitOnSlope_m_s(20.0 * kDeg) / p.allowance, 0.266, 0.0005);
  EXPECT_NEAR(limit.limitOnSlope_m_s(20.0 * kDeg), 0.301, 0.0005);
}

TEST(SlopeSpeedLimit, GroundSteeperThanTheConeGivesTheFloorSpeed) {
  const SlopeSpeedLimit limit{SlopeSpeedLimitParams{}};
  EXPECT_EQ(limit.limitOnSlope_m_s(25.0 * kDeg), SlopeSpeedLimitParams{}.speed_min_m_s);
  EXPECT_EQ(limit.limitOnSlope_m_s(M_PI / 2.0), SlopeSpeedLimitParams{}.speed_min_m_s);
}

TEST(SlopeSpeedLimit, RemembersTheSteepestSlopeWhicheverWayItFaces) {
  SlopeSpeedLimit limit{SlopeSpeedLimitParams{}};
  walk(limit, gradientOf(20.0 * kDeg, 2.0), 0.5);  // any heading: up, down or across
  const double at_20 = limit.limitOnSlope_m_s(20.0 * kDeg);
  EXPECT_NEAR(limit.rememberedSlope_rad(), 20.0 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(limit.limit_m_s(), at_20);
  walk(limit, gradientOf(12.0 * kDeg, -1.0), 1.0);  // a gentler slope after it
  EXPECT_DOUBLE_EQ(limit.limit_m_s(), at_20);
  EXPECT_GT(limit.limitOnSlope_m_s(12.0 * kDeg), at_20);
}

TEST(SlopeSpeedLimit, ForgetsAfterMemoryOfLevelWalkingAndASlopeOnTheWayRestartsTheCount) {
  SlopeSpeedLimitParams p;
  p.memory_m = 3.0;
  SlopeSpeedLimit limit(p);
  walk(limit, gradientOf(20.0 * kDeg), 0.5);
  walk(limit, Eigen::Vector2d::Zero(), 2.9);
  EXPECT_TRUE(std::isfinite(limit.limit_m_s()));
  walk(limit, gradientOf(15.0 * kDeg), 0.1);  // another slope: the level walk starts again
  walk(limit, Eigen::Vector2d::Zero(), 2.9);
  EXPECT_TRUE(std::isfinite(limit.limit_m_s()));
  EXPECT_NEAR(limit.rememberedSlope_rad(), 20.0 * kDeg, 1e-12);
  walk(limit, Eigen::Vector2d::Zero(), 0.2);  // 3.1 m since the last slope
  EXPECT_TRUE(std::isinf(limit.limit_m_s()));
  EXPECT_EQ(limit.rememberedSlope_rad(), 0.0);
  // Standing still on level ground forgets nothing.
  walk(limit, gradientOf(20.0 * kDeg), 0.1);
  for (int i = 0; i < 100000; ++i) limit.update(Eigen::Vector2d::Zero(), 0.0, 0.002);
  EXPECT_TRUE(std::isfinite(limit.limit_m_s()));
}

TEST(SlopeSpeedLimit, NonFiniteInputsChangeNothing) {
  SlopeSpeedLimit limit{SlopeSpeedLimitParams{}};
  walk(limit, gradientOf(20.0 * kDeg), 0.1);
  const double before = limit.limit_m_s();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  limit.update(Eigen::Vector2d(nan, 0.0), 0.3, 0.002);
  limit.update(gradientOf(30.0 * kDeg), nan, 0.002);
  limit.update(gradientOf(30.0 * kDeg), 0.3, std::numeric_limits<double>::infinity());
  EXPECT_EQ(limit.limit_m_s(), before);
  EXPECT_NEAR(limit.rememberedSlope_rad(), 20.0 * kDeg, 1e-12);
  limit.reset();
  EXPECT_TRUE(std::isinf(limit.limit_m_s()));
}

TEST(SlopeSpeedLimit, RefusesParametersNamingTheFieldAndTheValue) {
  const auto expectRefused = [](SlopeSpeedLimitParams p, const std::string& field,
                                const std::string& got) {
    try {
      SlopeSpeedLimit limit(p);
      FAIL() << "no exception for " << field;
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("SlopeSpeedLimitParams." + field), std::string::npos) << msg;
      EXPECT_NE(msg.find("got " + got), std::string::npos) << msg;
    }
  };
  SlopeSpeedLimitParams p;
  p.mu = -0.1;
  expectRefused(p, "mu", "-0.1");
  p = {};
  p.mu = 3.0;
  expectRefused(p, "mu", "3");
  p = {};
  p.com_height_m = 0.0;
  expectRefused(p, "com_height_m", "0");
  p = {};
  p.step_duration_s = std::numeric_limits<double>::quiet_NaN();
  expectRefused(p, "step_duration_s", "nan");
  p = {};
  p.allowance = -1.0;
  expectRefused(p, "allowance", "-1");
  p = {};
  p.speed_min_m_s = 0.0;
  expectRefused(p, "speed_min_m_s", "0");
  p = {};
  p.memory_m = -2.0;
  expectRefused(p, "memory_m", "-2");
  p = {};
  p.level_rad = -0.1;
  expectRefused(p, "level_rad", "-0.1");
}

}  // namespace
}  // namespace quadarm::plan
