// The terrain estimate against planes and steps built here: the fit recovers a known plane, says
// when the footholds are not on one, forgets each foot's old footholds, and keeps every foot in
// the fit when one pair lands again and again.
#include "quadarm/plan/terrain_estimate.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace quadarm::plan {
namespace {

// Four feet of a standing robot around (x, y), on z = f(x, y).
template <typename Ground>
std::array<Eigen::Vector3d, 4> feetAround(double x, double y, Ground ground) {
  std::array<Eigen::Vector3d, 4> feet;
  const double dx[4] = {0.25, 0.25, -0.25, -0.25}, dy[4] = {0.14, -0.14, 0.14, -0.14};
  for (int f = 0; f < 4; ++f) feet[f] = {x + dx[f], y + dy[f], ground(x + dx[f], y + dy[f])};
  return feet;
}

TEST(TerrainEstimateTest, RecoversAPlaneFromFootholdsOnIt) {
  const auto ground = [](double x, double y) { return 0.1 + std::tan(0.349) * x - 0.1 * y; };
  TerrainEstimate t;
  t.reset(feetAround(1.0, 0.2, ground));
  for (int step = 0; step < 6; ++step) {  // a trot up the slope: one diagonal pair per step
    const double x = 1.0 + 0.12 * step;
    const auto feet = feetAround(x, 0.2, ground);
    const int front = step % 2 == 0 ? 0 : 1, hind = step % 2 == 0 ? 3 : 2;
    t.addFoothold(front, feet[front]);
    t.addFoothold(hind, feet[hind]);
  }
  EXPECT_NEAR(t.gradient().x(), std::tan(0.349), 1e-3);
  EXPECT_NEAR(t.gradient().y(), -0.1, 1e-3);
  EXPECT_NEAR(t.heightAt({2.0, -0.5}), ground(2.0, -0.5), 2e-3);
  EXPECT_TRUE(t.planar());
  EXPECT_LT(t.maxResidual_m(), 1e-3);
  // The normal is up and perpendicular to the plane's directions.
  const Eigen::Vector3d n = t.normal();
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  EXPECT_GT(n.z(), 0.0);
  EXPECT_NEAR(n.dot(Eigen::Vector3d(1.0, 0.0, t.gradient().x())), 0.0, 1e-12);
  EXPECT_NEAR(n.dot(Eigen::Vector3d(0.0, 1.0, t.gradient().y())), 0.0, 1e-12);
}

TEST(TerrainEstimateTest, FootholdsOnStairTreadsAreNotAPlane) {
  // Treads 0.3 m deep, risers 0.1 m: the fitted plane tilts (about 18 deg), but misses the
  // footholds by more than the 2 cm tolerance.
  const auto stairs = [](double x, double) { return 0.1 * std::floor(x / 0.3); };
  TerrainEstimate t;
  t.reset(feetAround(0.4, 0.0, stairs));
  for (int step = 0; step < 8; ++step) {
    const auto feet = feetAround(0.4 + 0.1 * step, 0.0, stairs);
    const int front = step % 2 == 0 ? 0 : 1, hind = step % 2 == 0 ? 3 : 2;
    t.addFoothold(front, feet[front]);
    t.addFoothold(hind, feet[hind]);
  }
  EXPECT_GT(t.gradient().x(), 0.2);
  EXPECT_GT(t.maxResidual_m(), 0.02);
  EXPECT_FALSE(t.planar());
}

TEST(TerrainEstimateTest, ForgetsFootholdsOlderThanItsWindow) {
  TerrainParams p;
  p.footholds_per_foot = 2;
  TerrainEstimate t(p);
  t.reset(feetAround(0.0, 0.0, [](double x, double) { return 0.3 * x; }));
  EXPECT_EQ(t.count(), 4);
  // A level landing: two footholds of each foot push the slope's ones out.
  for (int i = 0; i < 8; ++i) t.addFoothold(i % 4, {0.1 * i, 0.1 * (i % 3), 0.5});
  EXPECT_EQ(t.count(), 8);
  EXPECT_NEAR(t.gradient().norm(), 0.0, 1e-9);
  EXPECT_NEAR(t.heightAt({3.0, 1.0}), 0.5, 1e-9);
  EXPECT_TRUE(t.planar());
}

TEST(TerrainEstimateTest, DegenerateAndBadFootholdsKeepItFiniteAndBounded) {
  TerrainEstimate t;
  // Collinear footholds (two feet, the same line): no tilt across the line, nothing infinite.
  t.reset({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, 0.5, 0.2), Eigen::Vector3d(0, 0, 0),
           Eigen::Vector3d(0.5, 0.5, 0.2)});
  EXPECT_TRUE(t.gradient().allFinite());
  EXPECT_NEAR(t.gradient().x(), t.gradient().y(), 1e-9);
  // A wall: the gradient is clamped to slope_max_rad.
  t.reset({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.01, 0.3, 1.0), Eigen::Vector3d(0, 0.3, 0),
           Eigen::Vector3d(0.01, 0, 1.0)});
  EXPECT_NEAR(t.gradient().norm(), std::tan(TerrainParams{}.slope_max_rad), 1e-9);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d gradient = t.gradient();
  t.addFoothold(0, {nan, 0.0, 0.0});
  t.addFoothold(-1, {0.0, 0.0, 5.0});  // no such foot
  t.addFoothold(4, {0.0, 0.0, 5.0});
  EXPECT_EQ(t.count(), 4);
  EXPECT_EQ(t.gradient(), gradient);
  EXPECT_TRUE(std::isfinite(t.heightAt({1.0, 1.0})));
}

TEST(TerrainEstimateTest, APairThatLandsAgainAndAgainLeavesEveryFootInTheFit) {
  // The trot stops on a 20 deg ramp and restarts in place with the pair that landed last (front
  // left and hind right): that diagonal's footholds lie on one line, and with 3 mm of touchdown
  // height noise across their centimetre of spread a plane through them alone (the last four
  // touchdowns) reads (0.333, 0.054) for (0.364, 0). The plane must still be the ramp, from the
  // other pair's latest footholds.
  const double rise = std::tan(0.349);
  const auto ramp = [rise](double x, double) { return rise * x; };
  TerrainParams p;
  p.footholds_per_foot = 1;
  TerrainEstimate t(p);
  t.reset(feetAround(1.5, 0.3, ramp));
  for (int step = 0; step < 3; ++step) {  // in place, a centimetre back and to the side each time
    for (int foot : {0, 3}) {
      auto feet = feetAround(1.5 - 0.01 * step, 0.3 + 0.01 * step, ramp);
      const double noise_m = (foot == 0) == (step % 2 == 0) ? 0.003 : -0.003;
      t.addFoothold(foot, feet[foot] + Eigen::Vector3d(0.0, 0.0, noise_m));
    }
  }
  EXPECT_EQ(t.count(), 4);
  EXPECT_NEAR(t.gradient().x(), rise, 0.02);
  EXPECT_NEAR(t.gradient().y(), 0.0, 0.02);
  EXPECT_TRUE(t.planar());
}

TEST(TerrainEstimateTest, BadParametersAreRefusedWithTheFieldNamed) {
  for (int per_foot : {0, TerrainEstimate::kMaxPerFoot + 1}) {
    TerrainParams p;
    p.footholds_per_foot = per_foot;
    EXPECT_THROW(
        {
          try {
            TerrainEstimate t(p);
          } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("TerrainParams.footholds_per_foot"),
                      std::string::npos);
            EXPECT_NE(std::string(e.what()).find(std::to_string(per_foot)), std::string::npos);
            throw;
          }
        },
        std::invalid_argument);
  }
  TerrainParams p;
  p.fit_tolerance_m = -1.0;
  EXPECT_THROW(TerrainEstimate{p}, std::invalid_argument);
  p = TerrainParams{};
  p.slope_max_rad = 2.0;
  EXPECT_THROW(TerrainEstimate{p}, std::invalid_argument);
}

}  // namespace
}  // namespace quadarm::plan
