// A blind foot's friction cone (plan/foot_friction_cone.h) against the grounds it may stand on:
// every force direction on the cone's surface is checked, by sampling, against the cone of mu
// about each of those grounds' normals.
#include "quadarm/plan/foot_friction_cone.h"

#include <array>
#include <cmath>
#include <utility>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "quadarm/plan/terrain_estimate.h"

namespace quadarm::plan {
namespace {

constexpr double kMu = 0.4;

// The largest angle between `normal` and a direction on the surface of `cone` (half-angle
// atan(mu) - narrow about its axis), over 360 directions round it.
double widestAngleFrom(const FootFrictionCone& cone, const Eigen::Vector3d& normal) {
  const double half = std::atan(kMu) - cone.narrow_rad;
  const Eigen::Vector3d a = cone.normal;
  const Eigen::Vector3d u = a.unitOrthogonal(), w = a.cross(u);
  double widest = 0.0;
  for (int i = 0; i < 360; ++i) {
    const double phi = 2.0 * M_PI * i / 360.0;
    const Eigen::Vector3d d =
        std::cos(half) * a + std::sin(half) * (std::cos(phi) * u + std::sin(phi) * w);
    widest = std::max(widest, std::acos(std::clamp(d.dot(normal), -1.0, 1.0)));
  }
  return widest;
}

// The cone holds on every ground from the chord to as far again past it, within atan(mu).
void expectHoldsFromChordToFar(const Eigen::Vector2d& previous, const Eigen::Vector2d& chord) {
  const FootFrictionCone cone = footFrictionCone(previous, chord, kMu, 1.0);
  const Eigen::Vector2d far = clampedGradient(2.0 * chord - previous, std::atan(kMu));
  for (int i = 0; i <= 20; ++i) {
    const Eigen::Vector2d ground = chord + (far - chord) * (i / 20.0);
    EXPECT_LE(widestAngleFrom(cone, normalOfGradient(ground)), std::atan(kMu) + 1e-9)
        << "ground gradient " << ground.transpose();
  }
}

TEST(FootFrictionConeTest, OnOneSlopeItIsTheFullConeAboutItsNormal) {
  const Eigen::Vector2d slope(std::tan(0.349), 0.0);
  const FootFrictionCone cone = footFrictionCone(slope, slope, kMu, 0.2);
  EXPECT_NEAR(cone.narrow_rad, 0.0, 1e-12);
  EXPECT_NEAR((cone.normal - normalOfGradient(slope)).norm(), 0.0, 1e-12);
  const FootFrictionCone level = footFrictionCone({0, 0}, {0, 0}, kMu, 0.2);
  EXPECT_NEAR((level.normal - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(FootFrictionConeTest, AtASlopeChangeItHoldsOnEveryGroundBeyondTheChord) {
  // The foot of a 20 deg ramp: the first step onto it reads a blend; so may the second.
  expectHoldsFromChordToFar({0.0, 0.0}, {0.15, 0.0});
  expectHoldsFromChordToFar({0.15, 0.0}, {0.36, 0.0});
  // Its top, and a ramp crossed at an angle.
  expectHoldsFromChordToFar({0.36, 0.0}, {0.2, 0.0});
  expectHoldsFromChordToFar({0.0, 0.0}, {0.1, -0.12});
}

TEST(FootFrictionConeTest, ItStillHoldsAVerticalLoadOnTheSecondStepUpARamp) {
  // The second step up a 20 deg ramp (the first read 0.15, the ramp is 0.364): the cone about
  // the new chord narrowed by the whole turn of its normal (as the trot's cone was) excluded a
  // vertical force by 0.16 rad, and the climb braked to a stop. This one keeps it: every ground
  // it allows for is at most atan(mu) steep, whose cone reaches the vertical (at its edge for
  // the steepest, which the interval reaches here).
  const FootFrictionCone cone = footFrictionCone({0.15, 0.0}, {0.36, 0.0}, kMu, 0.2);
  EXPECT_LE(std::acos(cone.normal.z()), std::atan(kMu) - cone.narrow_rad + 1e-9);
  const double turn = std::acos(normalOfGradient({0.15, 0.0}).dot(normalOfGradient({0.36, 0.0})));
  EXPECT_GT(std::acos(normalOfGradient({0.36, 0.0}).z()), std::atan(kMu) - turn + 0.1);
  // Short of the clamp (a 12 deg ramp) the vertical is inside with the rest as margin.
  const FootFrictionCone gentle = footFrictionCone({0.1, 0.0}, {0.2, 0.0}, kMu, 0.2);
  EXPECT_LT(std::acos(gentle.normal.z()), std::atan(kMu) - gentle.narrow_rad - 0.05);
}

TEST(FootFrictionConeTest, TheCommonConeHoldsOnBothGroundsAndEveryOneBetween) {
  // A hind foot just past a ramp's foot: its chord from the flat reads 6 deg, the ground ahead
  // (where a front foot stood) 20; and one just past a ramp's top, seen from the ramp.
  const std::array<std::pair<Eigen::Vector2d, Eigen::Vector2d>, 3> cases{
      {{{0.1, 0.0}, {0.364, 0.0}}, {{0.3, 0.0}, {0.0, 0.0}}, {{0.0, 0.05}, {-0.2, 0.15}}}};
  for (const auto& [a, b] : cases) {
    const FootFrictionCone cone = commonFrictionCone(a, b, 1.0);
    for (int i = 0; i <= 20; ++i) {
      const Eigen::Vector2d ground = a + (b - a) * (i / 20.0);
      EXPECT_LE(widestAngleFrom(cone, normalOfGradient(ground)), std::atan(kMu) + 1e-9)
          << "ground gradient " << ground.transpose();
    }
    // And it is the widest such cone about the bisector: at the two ends it touches.
    EXPECT_NEAR(widestAngleFrom(cone, normalOfGradient(a)), std::atan(kMu), 1e-3);
  }
  // One ground: the full cone about its normal.
  const FootFrictionCone same = commonFrictionCone({0.2, 0.1}, {0.2, 0.1}, 0.2);
  EXPECT_NEAR(same.narrow_rad, 0.0, 1e-7);
  EXPECT_NEAR((same.normal - normalOfGradient({0.2, 0.1})).norm(), 0.0, 1e-12);
  // Grounds 43.6 deg apart would take 21.8 deg of narrowing: the cap holds it at 0.2 rad.
  const FootFrictionCone wide = commonFrictionCone({-0.4, 0.0}, {0.4, 0.0}, 0.2);
  EXPECT_DOUBLE_EQ(wide.narrow_rad, 0.2);
  EXPECT_NEAR((wide.normal - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(FootFrictionConeTest, ItsNarrowingIsBounded) {
  const FootFrictionCone cone = footFrictionCone({-0.4, 0.0}, {0.4, 0.0}, kMu, 0.2);
  EXPECT_LE(cone.narrow_rad, 0.2);
  EXPECT_NEAR(cone.normal.norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace quadarm::plan
