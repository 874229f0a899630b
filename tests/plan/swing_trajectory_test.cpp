// SwingTrajectory against central finite differences of its own position (velocity) and velocity
// (acceleration) in time, its endpoint conditions, the apex (at mid-swing, and early on a descent,
// against the quintic's peak speed), a riser hit's restart (the retreat), and input checks.
#include "quadarm/plan/swing_trajectory.h"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "alloc_counter.h"

namespace quadarm::plan {
namespace {

constexpr double kSwingDuration_s = 0.3;
constexpr double kFdStep_s = 1e-6;
// The vertical jerk jumps at the apex (the acceleration is C0 there, not C1), so the central
// difference of the velocity is off by about jerk jump x step / 4 at that point (1e-3 m/s^2 at a
// 1e-6 s step): a smaller step.
constexpr double kAccFdStep_s = 1e-8;
const Eigen::Vector3d kLiftoff_m{0.10, 0.20, 0.0265};
const Eigen::Vector3d kFoothold_m{0.25, 0.12, 0.0765};  // 5 cm higher: a step up

SwingTrajectory makeSwing(double depth_m = 0.0, double horizontal_end_phase = 1.0) {
  SwingParams p;
  p.swing_height_m = 0.09;
  p.touchdown_depth_m = depth_m;
  p.horizontal_end_phase = horizontal_end_phase;
  SwingTrajectory swing(p);
  EXPECT_TRUE(swing.start(kLiftoff_m, kFoothold_m, kSwingDuration_s));
  return swing;
}

// A riser hit's restart: back 3 cm by phase 0.25, then on to the foothold, 12 cm above the higher
// end, with the horizontal move ending at 0.85.
SwingTrajectory makeRetry() {
  SwingParams p;
  p.horizontal_end_phase = 0.85;
  SwingTrajectory swing(p);
  SwingShape shape;
  shape.swing_height_m = 0.12;
  shape.retreat_m = Eigen::Vector2d(-0.03, 0.01);
  shape.retreat_phase = 0.25;
  EXPECT_TRUE(swing.start(kLiftoff_m, kFoothold_m, kSwingDuration_s, shape));
  return swing;
}

// Down a ramp: the foothold 10 cm below the lift-off, 8 cm of swing height. It rises 8 cm and
// comes down 18: with apex_phase_min 0.25 the apex comes at 8 / 26 of the swing.
const Eigen::Vector3d kDownhillFoothold_m{0.25, 0.12, 0.0265 - 0.10};
constexpr double kDownhillApexPhase = 0.08 / (0.08 + 0.18);

SwingTrajectory makeDescent(double apex_phase_min) {
  SwingParams p;
  p.horizontal_end_phase = 0.85;
  SwingTrajectory swing(p);
  SwingShape shape;
  shape.swing_height_m = 0.08;
  shape.apex_phase_min = apex_phase_min;
  EXPECT_TRUE(swing.start(kLiftoff_m, kDownhillFoothold_m, kSwingDuration_s, shape));
  return swing;
}

// Each finite-difference test runs with the horizontal move over the whole swing, ending early,
// with a riser hit's retreat in front of it, and with the apex early on a descent.
std::array<SwingTrajectory, 4> finiteDifferenceSwings() {
  return {makeSwing(0.01, 1.0), makeSwing(0.01, 0.85), makeRetry(), makeDescent(0.25)};
}

TEST(SwingTrajectory, VelocityIsTheTimeDerivativeOfPosition) {
  for (const SwingTrajectory& swing : finiteDifferenceSwings()) {
    for (int i = 1; i < 300; ++i) {
      const double t = kSwingDuration_s * i / 300.0;
      const Eigen::Vector3d fd =
          (swing.sampleAt(t + kFdStep_s).pos_m - swing.sampleAt(t - kFdStep_s).pos_m) /
          (2.0 * kFdStep_s);
      EXPECT_LT((fd - swing.sampleAt(t).vel_m_s).norm(), 1e-6) << "t = " << t;
    }
  }
}

TEST(SwingTrajectory, AccelerationIsTheTimeDerivativeOfVelocity) {
  for (const SwingTrajectory& swing : finiteDifferenceSwings()) {
    for (int i = 1; i < 300; ++i) {
      const double t = kSwingDuration_s * i / 300.0;
      const Eigen::Vector3d fd =
          (swing.sampleAt(t + kAccFdStep_s).vel_m_s - swing.sampleAt(t - kAccFdStep_s).vel_m_s) /
          (2.0 * kAccFdStep_s);
      EXPECT_LT((fd - swing.sampleAt(t).acc_m_s2).norm(), 1e-4) << "t = " << t;
    }
  }
}

TEST(SwingTrajectory, HorizontalMoveEndsAtItsEndPhaseWhileTheFootStillDescends) {
  const double end_phase = 0.85;
  const SwingTrajectory swing = makeSwing(0.0, end_phase);
  for (int i = 0; i <= 15; ++i) {
    const double phi = end_phase + (1.0 - end_phase) * i / 15.0;
    const SwingSample s = swing.sample(phi);
    EXPECT_LT((s.pos_m.head<2>() - kFoothold_m.head<2>()).norm(), 1e-15) << "phi = " << phi;
    EXPECT_LT(s.vel_m_s.head<2>().norm(), 1e-15) << "phi = " << phi;
    EXPECT_LT(s.acc_m_s2.head<2>().norm(), 1e-12) << "phi = " << phi;
  }
  // Still on its way down after the horizontal end, and horizontally half way at phase e / 2.
  EXPECT_LT(swing.sample(0.9).vel_m_s.z(), -0.1);
  EXPECT_GT(swing.sample(0.9).pos_m.z(), kFoothold_m.z() + 1e-3);
  const Eigen::Vector2d half = 0.5 * (kLiftoff_m + kFoothold_m).head<2>();
  EXPECT_LT((swing.sample(0.5 * end_phase).pos_m.head<2>() - half).norm(), 1e-15);
  // Before the end it moves faster than the whole-swing move, by 1 / e at the same blend value.
  const SwingTrajectory whole = makeSwing(0.0, 1.0);
  EXPECT_NEAR(swing.sample(0.5 * end_phase).vel_m_s.head<2>().norm(),
              whole.sample(0.5).vel_m_s.head<2>().norm() / end_phase, 1e-12);
}

TEST(SwingTrajectory, StartsAtLiftoffAndEndsAtTheFootholdAtRest) {
  const double depth_m = 0.01;
  const SwingTrajectory swing = makeSwing(depth_m);
  const SwingSample start = swing.sample(0.0);
  const SwingSample end = swing.sample(1.0);
  EXPECT_LT((start.pos_m - kLiftoff_m).norm(), 1e-15);
  EXPECT_LT((end.pos_m - (kFoothold_m - Eigen::Vector3d{0.0, 0.0, depth_m})).norm(), 1e-15);
  EXPECT_LT(start.vel_m_s.norm(), 1e-15);
  EXPECT_LT(end.vel_m_s.norm(), 1e-15);
  EXPECT_LT(start.acc_m_s2.norm(), 1e-15);
  EXPECT_LT(end.acc_m_s2.norm(), 1e-12);
  // Outside [0, 1] it holds the ends at rest.
  EXPECT_LT((swing.sample(-0.5).pos_m - kLiftoff_m).norm(), 1e-15);
  EXPECT_LT(swing.sample(-0.5).vel_m_s.norm(), 1e-15);
  EXPECT_LT(swing.sample(-0.5).acc_m_s2.norm(), 1e-15);
  const SwingTrajectory retry = makeRetry();
  EXPECT_LT((retry.sample(-0.5).pos_m - kLiftoff_m).norm(), 1e-15);
  EXPECT_LT(retry.sample(-0.5).vel_m_s.norm(), 1e-15);
  EXPECT_LT((swing.sample(1.5).pos_m - end.pos_m).norm(), 1e-15);
  EXPECT_LT(swing.sample(1.5).vel_m_s.norm(), 1e-15);
}

TEST(SwingTrajectory, ReachesTheApexAtMidSwingWithZeroVerticalVelocity) {
  const SwingTrajectory swing = makeSwing();
  const double apex_m = kFoothold_m.z() + 0.09;  // the higher end plus the swing height
  const SwingSample mid = swing.sample(0.5);
  EXPECT_NEAR(mid.pos_m.z(), apex_m, 1e-15);
  EXPECT_NEAR(swing.apexHeight_m(), apex_m, 1e-15);
  EXPECT_NEAR(mid.vel_m_s.z(), 0.0, 1e-15);
  // Horizontally half way at mid-swing (s(1/2) = 1/2).
  EXPECT_LT((mid.pos_m.head<2>() - 0.5 * (kLiftoff_m + kFoothold_m).head<2>()).norm(), 1e-15);
  // And it is the highest point of the whole swing.
  double highest = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 1000; ++i) highest = std::max(highest, swing.sample(i / 1000.0).pos_m.z());
  EXPECT_NEAR(highest, apex_m, 1e-15);
}

TEST(SwingTrajectory, IsContinuousInVelocityAndAccelerationAcrossTheApex) {
  const SwingTrajectory swing = makeSwing();
  const double eps = 1e-9;
  const SwingSample before = swing.sample(0.5 - eps);
  const SwingSample after = swing.sample(0.5 + eps);
  EXPECT_LT((before.pos_m - after.pos_m).norm(), 1e-8);
  EXPECT_LT((before.vel_m_s - after.vel_m_s).norm(), 1e-6);
  EXPECT_LT(std::abs(before.acc_m_s2.z() - after.acc_m_s2.z()), 1e-5);
}

TEST(SwingTrajectory, ADescentPeaksEarlySoThatItsRiseAndDescentPeakAtTheSameSpeed) {
  const SwingTrajectory swing = makeDescent(0.25);
  EXPECT_NEAR(swing.apexPhase(), kDownhillApexPhase, 1e-15);
  const double apex_m = kLiftoff_m.z() + 0.08;  // the higher end (the lift-off) plus the height
  EXPECT_NEAR(swing.apexHeight_m(), apex_m, 1e-15);
  const SwingSample top = swing.sample(kDownhillApexPhase);
  EXPECT_NEAR(top.pos_m.z(), apex_m, 1e-15);
  EXPECT_NEAR(top.vel_m_s.z(), 0.0, 1e-15);
  // C2 across the early apex, as across the mid-swing one.
  const double eps = 1e-9;
  const SwingSample before = swing.sample(kDownhillApexPhase - eps);
  const SwingSample after = swing.sample(kDownhillApexPhase + eps);
  EXPECT_LT((before.pos_m - after.pos_m).norm(), 1e-8);
  EXPECT_LT((before.vel_m_s - after.vel_m_s).norm(), 1e-6);
  EXPECT_LT(std::abs(before.acc_m_s2.z() - after.acc_m_s2.z()), 1e-5);
  // Sampled finely, the fastest rise and the fastest descent are the same speed, 1.875 H / tau
  // for each part (H its height, tau its time), and the apex is the highest point.
  double up = 0.0, down = 0.0, highest = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 20000; ++i) {
    const SwingSample s = swing.sample(i / 20000.0);
    up = std::max(up, s.vel_m_s.z());
    down = std::max(down, -s.vel_m_s.z());
    highest = std::max(highest, s.pos_m.z());
  }
  const double peak_m_s = 1.875 * 0.08 / (kDownhillApexPhase * kSwingDuration_s);
  EXPECT_NEAR(up, peak_m_s, 1e-6);
  EXPECT_NEAR(down, peak_m_s, 1e-6);
  EXPECT_LE(highest, apex_m + 1e-15);
  EXPECT_NEAR(highest, apex_m, 1e-12);  // the grid misses the apex phase by up to 2.5e-5
  // With the apex at mid-swing the same swing comes down at 18 / 8 of its rising speed, 1.38
  // times the early apex's peak.
  const SwingTrajectory mid = makeDescent(0.5);
  EXPECT_NEAR(mid.apexPhase(), 0.5, 1e-15);
  EXPECT_NEAR(-mid.sample(0.75).vel_m_s.z(), 1.875 * 0.18 / (0.5 * kSwingDuration_s), 1e-12);
  EXPECT_NEAR(mid.sample(0.25).vel_m_s.z(), 1.875 * 0.08 / (0.5 * kSwingDuration_s), 1e-12);
  EXPECT_GT(-mid.sample(0.75).vel_m_s.z(), 1.35 * peak_m_s);
}

TEST(SwingTrajectory, TheApexComesNoEarlierThanTheShapeAllowsAndNeverAfterMidSwing) {
  EXPECT_NEAR(makeDescent(0.4).apexPhase(), 0.4, 1e-15);
  EXPECT_NEAR(makeDescent(0.4).sample(0.4).vel_m_s.z(), 0.0, 1e-15);
  // A step up rises further than it comes down: its apex stays at mid-swing.
  SwingTrajectory up;
  SwingShape shape;
  shape.apex_phase_min = 0.25;
  ASSERT_TRUE(up.start(kLiftoff_m, kFoothold_m, kSwingDuration_s, shape));
  EXPECT_NEAR(up.apexPhase(), 0.5, 1e-15);
  // Level ground: rise and descent are equal, the apex at mid-swing.
  SwingTrajectory level;
  ASSERT_TRUE(level.start(kLiftoff_m, kLiftoff_m + Eigen::Vector3d(0.15, 0.0, 0.0),
                          kSwingDuration_s, shape));
  EXPECT_NEAR(level.apexPhase(), 0.5, 1e-15);
}

TEST(SwingTrajectory, ChainRuleScalesWithTheDuration) {
  // The same path in half the time: twice the velocity, four times the acceleration.
  SwingTrajectory slow = makeSwing();
  SwingTrajectory fast = makeSwing();
  ASSERT_TRUE(fast.start(kLiftoff_m, kFoothold_m, 0.5 * kSwingDuration_s));
  for (double phi : {0.1, 0.3, 0.7, 0.9}) {
    EXPECT_LT((fast.sample(phi).vel_m_s - 2.0 * slow.sample(phi).vel_m_s).norm(), 1e-12);
    EXPECT_LT((fast.sample(phi).acc_m_s2 - 4.0 * slow.sample(phi).acc_m_s2).norm(), 1e-10);
  }
}

TEST(SwingTrajectory, QuinticBlendMatchesItsDefinition) {
  for (int i = 0; i <= 20; ++i) {
    const double u = i / 20.0;
    const Blend b = quinticBlend(u);
    EXPECT_NEAR(b.s, 10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5), 1e-14);
    const double h = 1e-6;
    if (i > 0 && i < 20) {
      EXPECT_NEAR(b.ds, (quinticBlend(u + h).s - quinticBlend(u - h).s) / (2 * h), 1e-8);
      EXPECT_NEAR(b.dds, (quinticBlend(u + h).ds - quinticBlend(u - h).ds) / (2 * h), 1e-7);
    }
  }
}

TEST(SwingTrajectory, RejectsInvalidParametersWithTheFieldName) {
  SwingParams p;
  p.swing_height_m = -0.01;
  try {
    SwingTrajectory swing(p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("SwingParams.swing_height_m"), std::string::npos) << msg;
    EXPECT_NE(msg.find("got -0.01"), std::string::npos) << msg;
  }
  p = SwingParams{};
  p.touchdown_depth_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SwingTrajectory{p}, std::invalid_argument);
  for (double bad : {0.0, -0.2, 1.01, std::numeric_limits<double>::quiet_NaN()}) {
    p = SwingParams{};
    p.horizontal_end_phase = bad;
    try {
      SwingTrajectory swing(p);
      FAIL() << "no exception for " << bad;
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("SwingParams.horizontal_end_phase"), std::string::npos) << msg;
      EXPECT_NE(msg.find("(0, 1]"), std::string::npos) << msg;
    }
  }
  p.horizontal_end_phase = 1.0;
  EXPECT_NO_THROW(SwingTrajectory{p});
}

TEST(SwingTrajectory, RefusesABadStartAndKeepsTheLastSwing) {
  SwingTrajectory swing = makeSwing();
  EXPECT_FALSE(swing.start(kLiftoff_m, kFoothold_m, 0.0));
  EXPECT_FALSE(swing.start(kLiftoff_m, kFoothold_m, std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(swing.start(Eigen::Vector3d::Constant(std::nan("")), kFoothold_m, 0.3));
  EXPECT_EQ(swing.duration_s(), kSwingDuration_s);
  EXPECT_LT((swing.foothold_m() - kFoothold_m).norm(), 1e-15);
}

// Its derivatives against finite differences: with the others, above.
TEST(SwingTrajectory, ARetreatingSwingIsC2AcrossTheEndOfItsRetreat) {
  const SwingTrajectory swing = makeRetry();
  const double eps = 1e-9;
  const SwingSample before = swing.sample(0.25 - eps), after = swing.sample(0.25 + eps);
  EXPECT_LT((before.pos_m - after.pos_m).norm(), 1e-8);
  EXPECT_LT((before.vel_m_s - after.vel_m_s).norm(), 1e-6);
  EXPECT_LT((before.acc_m_s2 - after.acc_m_s2).norm(), 1e-4);
}

TEST(SwingTrajectory, ARetreatingSwingBacksOffThenRisesToItsOwnApexAndLands) {
  const SwingTrajectory swing = makeRetry();
  // At rest, back by the retreat, at its phase; it never goes further back than that.
  const SwingSample back = swing.sample(0.25);
  const Eigen::Vector2d via = kLiftoff_m.head<2>() + Eigen::Vector2d(-0.03, 0.01);
  EXPECT_LT((back.pos_m.head<2>() - via).norm(), 1e-15);
  EXPECT_LT(back.vel_m_s.head<2>().norm(), 1e-15);
  const Eigen::Vector2d dir = (kFoothold_m - kLiftoff_m).head<2>().normalized();
  for (int i = 0; i <= 100; ++i) {
    const double along = dir.dot(swing.sample(i / 100.0).pos_m.head<2>() - kLiftoff_m.head<2>());
    EXPECT_GE(along, dir.dot(via - kLiftoff_m.head<2>()) - 1e-15) << "phi = " << i / 100.0;
  }
  // Its own apex height, at mid-swing, and the foothold from the horizontal end phase on.
  EXPECT_NEAR(swing.apexHeight_m(), kFoothold_m.z() + 0.12, 1e-15);
  EXPECT_NEAR(swing.sample(0.5).pos_m.z(), kFoothold_m.z() + 0.12, 1e-15);
  EXPECT_LT((swing.sample(0.85).pos_m.head<2>() - kFoothold_m.head<2>()).norm(), 1e-15);
  EXPECT_LT((swing.sample(1.0).pos_m - kFoothold_m).norm(), 1e-15);
  EXPECT_LT(swing.sample(1.0).vel_m_s.norm(), 1e-15);
}

TEST(SwingTrajectory, AShapeWithoutARetreatIsTheParametersSwingAtItsHeight) {
  SwingTrajectory plain = makeSwing(0.0, 0.85);
  SwingTrajectory shaped = makeSwing(0.0, 0.85);
  SwingShape shape;
  shape.swing_height_m = 0.09;  // makeSwing's
  ASSERT_TRUE(shaped.start(kLiftoff_m, kFoothold_m, kSwingDuration_s, shape));
  for (int i = 0; i <= 50; ++i) {
    const double phi = i / 50.0;
    EXPECT_LT((plain.sample(phi).pos_m - shaped.sample(phi).pos_m).norm(), 1e-15);
    EXPECT_LT((plain.sample(phi).vel_m_s - shaped.sample(phi).vel_m_s).norm(), 1e-13);
  }
}

TEST(SwingTrajectory, RefusesABadShapeAndKeepsTheLastSwing) {
  SwingTrajectory swing = makeRetry();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto shape = [](double height, Eigen::Vector2d retreat, double phase) {
    SwingShape s;
    s.swing_height_m = height;
    s.retreat_m = retreat;
    s.retreat_phase = phase;
    return s;
  };
  const Eigen::Vector2d back(-0.03, 0.0);
  const Eigen::Vector3d other = kFoothold_m + Eigen::Vector3d(0.1, 0.0, 0.0);
  EXPECT_FALSE(swing.start(kLiftoff_m, other, 0.3, shape(-0.01, back, 0.25)));
  EXPECT_FALSE(swing.start(kLiftoff_m, other, 0.3, shape(nan, back, 0.25)));
  EXPECT_FALSE(swing.start(kLiftoff_m, other, 0.3, shape(0.1, Eigen::Vector2d(nan, 0.0), 0.25)));
  EXPECT_FALSE(swing.start(kLiftoff_m, other, 0.3, shape(0.1, back, 0.0)));   // no time to back
  EXPECT_FALSE(swing.start(kLiftoff_m, other, 0.3, shape(0.1, back, 0.85)));  // none to go on
  EXPECT_FALSE(swing.start(kLiftoff_m, other, 0.3, shape(0.1, Eigen::Vector2d::Zero(), 0.25)));
  for (double bad_apex : {0.0, 0.09, -0.1, 0.51, nan}) {
    SwingShape s = shape(0.1, back, 0.25);
    s.apex_phase_min = bad_apex;
    EXPECT_FALSE(swing.start(kLiftoff_m, other, 0.3, s)) << "apex_phase_min " << bad_apex;
  }
  EXPECT_LT((swing.foothold_m() - kFoothold_m).norm(), 1e-15);
  EXPECT_NEAR(swing.apexHeight_m(), kFoothold_m.z() + 0.12, 1e-15);
}

TEST(SwingTrajectory, StartAndSampleAllocateNothing) {
  SwingTrajectory swing = makeSwing();
  test::AllocationScope scope;
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    swing.start(kLiftoff_m, kFoothold_m + Eigen::Vector3d::Constant(1e-3 * i), kSwingDuration_s);
    sum += swing.sample(i / 100.0).pos_m.z();
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace quadarm::plan
