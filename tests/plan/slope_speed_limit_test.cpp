// plan::SlopeSpeedLimit: its bound against a LIP step integrated numerically (the oracle: the
// friction a periodic fixed-ZMP step down the slope needs, from its integrated path, resolved on
// the slope), and its memory of the slopes.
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

// Walking down ground of this slope at mean speed v, one periodic fixed-ZMP LIP step
// (x'' = (g / h) (x - p), height constant): the largest ratio of the ground force's component
// along the slope to its normal component. The step is found by shooting: it starts v T / 2
// behind the ZMP (it covers v T, symmetric about it), and its start speed is bisected until it
// ends as far ahead. The force m (x'', g) comes from the integrated path, and it is resolved on
// ground falling at `slope_rad` along x.
double periodicStepFrictionRatio(double v_m_s, double slope_rad, double h_m, double T_s) {
  const double g = 9.81, w2 = g / h_m;
  const double d = v_m_s * T_s / 2.0;
  const int n = 20000;
  const double dt = T_s / n;
  const auto endOffset = [&](double xd0) {
    double x = -d, xd = xd0;
    for (int i = 0; i < n; ++i) {  // semi-implicit Euler
      xd += w2 * x * dt;
      x += xd * dt;
    }
    return x;
  };
  double lo = 0.0, hi = 10.0 * v_m_s + 1.0;  // end offsets below and above +d
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (endOffset(mid) < d ? lo : hi) = mid;
  }
  const Eigen::Vector2d along(std::cos(slope_rad), -std::sin(slope_rad));  // downhill, (x, z)
  const Eigen::Vector2d normal(std::sin(slope_rad), std::cos(slope_rad));
  double x = -d, xd = 0.5 * (lo + hi), ratio_max = 0.0;
  for (int i = 0; i < n; ++i) {
    const double xd_next = xd + w2 * x * dt;
    const Eigen::Vector2d force((xd_next - xd) / dt, g);  // per kg
    ratio_max = std::max(ratio_max, std::abs(force.dot(along)) / force.dot(normal));
    xd = xd_next;
    x += xd * dt;
  }
  EXPECT_NEAR(x, d, 1e-6);  // periodic
  return ratio_max;
}

TEST(SlopeSpeedLimit, NoLimitBeforeASlopeAndNoneOnLevelGround) {
  SlopeSpeedLimit limit{SlopeSpeedLimitParams{}};
  EXPECT_TRUE(std::isinf(limit.limit_m_s()));
  walk(limit, gradientOf(5.0 * kDeg), 2.0);  // under level_rad (0.1 rad = 5.7 degrees)
  EXPECT_TRUE(std::isinf(limit.limit_m_s()));
  EXPECT_EQ(limit.rememberedSlope_rad(), 0.0);
}

TEST(SlopeSpeedLimit, AtTheBrakingSpeedAPeriodicLipStepDownTheSlopeUsesExactlyTheCone) {
  SlopeSpeedLimitParams p;
  p.com_height_m = 0.45;
  p.step_duration_s = 0.25;
  const SlopeSpeedLimit limit(p);
  for (double slope_deg : {5.0, 10.0, 15.0, 20.0}) {
    const double slope = slope_deg * kDeg;
    const double v_brake = limit.limitOnSlope_m_s(slope) / p.allowance;
    // At v_brake the braking end of the step needs the whole cone; 10 % faster it needs more.
    EXPECT_NEAR(periodicStepFrictionRatio(v_brake, slope, p.com_height_m, p.step_duration_s), p.mu,
                2e-3)
        << slope_deg << " degrees";
    EXPECT_GT(periodicStepFrictionRatio(1.1 * v_brake, slope, p.com_height_m, p.step_duration_s),
              p.mu + 0.005)
        << slope_deg << " degrees";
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
