// The end-effector reference governor against independent checks: a pseudo-inverse for the
// speed limit, finite differences of its own trajectory for the acceleration limit, and the
// geometry of its bounds.
#include "quadarm/plan/ee_governor.h"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/QR>

#include "alloc_counter.h"

namespace quadarm::plan {
namespace {

constexpr double kDt = 0.002;

// A governor at the stand pose's EE position (world), base at the origin, a well-conditioned J.
struct Fixture {
  EeGovernorLimits limits;
  EeGovernorInput in;
  EeGovernor gov;
  Eigen::Vector3d start{0.58, 0.0, 0.915};
  Fixture() : gov(limits) {
    in.base_pos_m = Eigen::Vector3d(0.0, 0.0, 0.424);
    in.J.leftCols<6>().setIdentity();
    in.J.rightCols<6>() = 2.0 * Eigen::Matrix<double, 6, 6>::Identity();
    in.arm_speed_limit_rad_s.setConstant(0.6);
    gov.reset(start, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1, 0.0, 0.7));
    in.ee_pos_m = start;
  }
  // Runs n ticks with the measured hand following the reference exactly.
  void run(int n) {
    for (int k = 0; k < n; ++k) {
      gov.update(in, kDt);
      in.ee_pos_m = gov.pos_m();
      in.ee_R = gov.R();
    }
  }
};

TEST(EeGovernorTest, SpeedIsScaledToTheJointLimitsOfTheLeastNormRates) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Fixture f;
  for (int c = 0; c < 50; ++c) {
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 12; ++j) f.in.J(i, j) = normal(rng);
    for (int i = 0; i < 6; ++i) f.in.twist_cmd[i] = 0.5 * normal(rng);
    EeGovernor gov(f.limits);
    gov.reset(f.start, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1, 0.0, 0.7));
    gov.update(f.in, kDt);
    // Oracle: the weighted least-norm rates from a pseudo-inverse of J W^(1/2).
    Eigen::Matrix<double, 12, 1> limit;
    limit << Eigen::Vector3d::Constant(f.limits.torso_speed_m_s),
        Eigen::Vector3d::Constant(f.limits.torso_rate_rad_s), f.in.arm_speed_limit_rad_s;
    const Eigen::MatrixXd JW = f.in.J * limit.asDiagonal();
    const auto pinv = JW.completeOrthogonalDecomposition();
    // |x_i| / limit_i with x = W^(1/2) u, for the operator's twist and for the governed one.
    const double asked = pinv.solve(Eigen::VectorXd(f.in.twist_cmd)).cwiseAbs().maxCoeff();
    const double usage =
        pinv.solve(Eigen::VectorXd(gov.speedScale() * f.in.twist_cmd)).cwiseAbs().maxCoeff();
    // Scaled to exactly the margin when it asked for more, untouched otherwise.
    EXPECT_NEAR(usage, std::min(asked, f.limits.speed_margin), 1e-9);
  }
}

TEST(EeGovernorTest, AShareIsCappedByTheRoomLeftOnItsSide) {
  // Only the torso's linear z (column 2) and the arm's joint 3 (column 8) move the hand in z:
  // J's z row is [0 0 1 0 ... 0 | 0 0 2 0 0 0], the other rows as the fixture's. A z twist's
  // least-norm rates are then known in closed form, x = W J^T (J W J^T)^-1 t, so the governed
  // speed that each room allows can be computed by hand.
  const auto governedZ = [](double torso_room_up_m, double joint_room_up_rad) {
    Fixture f;
    f.in.J.row(2).setZero();
    f.in.J(2, 2) = 1.0;
    f.in.J(2, 8) = 2.0;
    f.in.room_pos[2] = torso_room_up_m;
    f.in.room_pos[8] = joint_room_up_rad;
    f.in.twist_cmd << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;  // far beyond the limits: always scaled
    f.gov.update(f.in, kDt);
    return f.gov.speedScale() * f.in.twist_cmd[2];
  };
  const EeGovernorLimits lim;
  // The z twist t_z is made by x_2 = l2^2 t_z / g and x_8 = 2 l8^2 t_z / g, g = l2^2 + 4 l8^2,
  // scaled until the larger of |x_i| / l_i is the margin: t_z = margin g / max(l2, 2 l8).
  const auto expected = [&](double l2, double l8) {
    const double g = l2 * l2 + 4.0 * l8 * l8;
    return lim.speed_margin * g / std::max(l2, 2.0 * l8);
  };
  const double l2 = lim.torso_speed_m_s, l8 = 0.6;  // the fixture's arm limit
  // Unbounded rooms: the nominal limits.
  EXPECT_NEAR(governedZ(1.0, 10.0), expected(l2, l8), 1e-9);
  // The torso at its bound: its share vanishes (its limit floored at 1e-3 of the nominal).
  EXPECT_NEAR(governedZ(0.0, 10.0), expected(1e-3 * l2, l8), 1e-9);
  // The joint at its stop: the torso alone is left.
  EXPECT_NEAR(governedZ(1.0, 0.0), expected(l2, 1e-3 * l8), 1e-9);
  // Part of the way: a share of sqrt(2 a (d - margin)).
  const double d = lim.torso_room_margin_m + 0.004;  // sqrt(2 0.5 0.004) = 0.063 < 0.1
  EXPECT_NEAR(governedZ(d, 10.0), expected(std::sqrt(2.0 * lim.torso_acc_m_s2 * 0.004), l8), 1e-9);
  // A room on the other side changes nothing.
  Fixture f;
  f.in.room_neg.setZero();
  f.in.twist_cmd << 0.0, 0.0, 0.05, 0.0, 0.0, 0.0;
  f.gov.update(f.in, kDt);
  EXPECT_EQ(f.gov.speedScale(), 1.0);
}

TEST(EeGovernorTest, AHoldingTorqueNearsItsBoundAndNeverPassesIt) {
  // j2's holding torque grows with the hand's height, 50 Nm/m from 10 Nm; its bound is 20 Nm.
  // The operator asks the hand up at 0.1 m/s for 5 s, then down.
  Fixture f;
  constexpr double kTau0_Nm = 10.0, kGain_Nm_m = 50.0, kBound_Nm = 20.0;
  f.in.hold_torque_max_Nm[1] = kBound_Nm;
  f.in.hold_torque_rate.row(1) = kGain_Nm_m * f.in.J.row(2);
  const auto torque = [&] { return kTau0_Nm + kGain_Nm_m * (f.gov.pos_m().z() - f.start.z()); };
  f.in.twist_cmd << 0.0, 0.0, 0.1, 0.0, 0.0, 0.0;
  double tau_max = 0.0;
  for (int k = 0; k < 2500; ++k) {
    f.in.hold_torque_Nm[1] = torque();
    f.run(1);
    tau_max = std::max(tau_max, torque());
  }
  // The approach is exponential, at 3/s: it never passes the bound.
  EXPECT_LE(tau_max, kBound_Nm);
  EXPECT_GT(torque(), kBound_Nm - 0.05);
  // Down unloads it: not refused (the speed limit allows 0.1 m/s here); sideways does not load
  // it: not refused either, even at the bound.
  f.in.twist_cmd[2] = -0.1;
  f.in.hold_torque_Nm[1] = torque();
  f.run(1);
  EXPECT_EQ(f.gov.speedScale(), 1.0);
  f.in.twist_cmd << 0.0, 0.1, 0.0, 0.0, 0.0, 0.0;
  f.in.hold_torque_Nm[1] = kBound_Nm;
  f.run(1);
  EXPECT_EQ(f.gov.speedScale(), 1.0);
  // Up at the bound: refused entirely.
  f.in.twist_cmd << 0.0, 0.0, 0.1, 0.0, 0.0, 0.0;
  f.run(1);
  EXPECT_EQ(f.gov.speedScale(), 0.0);
}

TEST(EeGovernorTest, AJoystickStepBecomesARampWithinTheAccelerationLimit) {
  Fixture f;
  f.in.twist_cmd << 0.05, 0.0, 0.0, 0.0, 0.0, 0.1;
  Eigen::Vector3d v_prev = Eigen::Vector3d::Zero(), w_prev = Eigen::Vector3d::Zero();
  for (int k = 0; k < 200; ++k) {
    f.run(1);
    EXPECT_LE((f.gov.vel_m_s() - v_prev).norm(), f.limits.acc_max_m_s2 * kDt + 1e-12);
    EXPECT_LE((f.gov.omega_rad_s() - w_prev).norm(), f.limits.alpha_max_rad_s2 * kDt + 1e-12);
    v_prev = f.gov.vel_m_s();
    w_prev = f.gov.omega_rad_s();
  }
  EXPECT_NEAR(f.gov.vel_m_s().x(), 0.05, 1e-12);  // reached, nothing refused at steady state
  // What was refused is the ramp alone: v^2 / (2 a) for each part.
  EXPECT_NEAR(f.gov.refusedSinceCommand_m(), 0.05 * 0.05 / (2.0 * f.limits.acc_max_m_s2), 1e-4);
}

TEST(EeGovernorTest, StopsOnTheBoxBoundaryBrakingWithinItsLimitAndDoesNotWindUp) {
  Fixture f;
  f.in.twist_cmd << 0.2, 0.0, 0.0, 0.0, 0.0, 0.0;  // far past the box's +x face
  const double face = f.start.x() + f.limits.box_half_extent_m.x();
  double v_prev = 0.0, refused_prev = 0.0;
  for (int k = 0; k < 2500; ++k) {  // 5 s
    f.run(1);
    EXPECT_LE(f.gov.pos_m().x(), face + 1e-9);
    EXPECT_LE(std::abs(f.gov.vel_m_s().x() - v_prev), f.limits.acc_max_m_s2 * kDt + 1e-9);
    EXPECT_GE(f.gov.refusedSinceCommand_m(), refused_prev);
    v_prev = f.gov.vel_m_s().x();
    refused_prev = f.gov.refusedSinceCommand_m();
  }
  EXPECT_NEAR(f.gov.pos_m().x(), face, 1e-3);
  EXPECT_TRUE(f.gov.atBoundary());
  EXPECT_GT(f.gov.refusedSinceCommand_m(), 0.5);  // most of 1 m asked was refused
  // Reversing: it leaves the boundary at once, no jump, and the refusal starts again from 0.
  f.in.twist_cmd[0] = -0.05;
  const Eigen::Vector3d before = f.gov.pos_m();
  f.run(1);
  EXPECT_LT(f.gov.pos_m().x(), before.x());
  EXPECT_LT((f.gov.pos_m() - before).norm(), 0.05 * kDt + 1e-12);
  EXPECT_LT(f.gov.refusedSinceCommand_m(), 0.05 * kDt + 1e-12);
}

TEST(EeGovernorTest, KeepsTheHandOutOfTheTrunkAndCloseToTheMeasuredHand) {
  Fixture f;
  f.in.twist_cmd << -0.2, 0.0, -0.2, 0.0, 0.0, 0.0;  // down and back, into the trunk
  const KeepOutBox& trunk = f.limits.keep_out[0];
  for (int k = 0; k < 3000; ++k) {
    f.run(1);
    const Eigen::Vector3d p = f.gov.pos_m() - f.in.base_pos_m;  // base frame (no rotation)
    const Eigen::Vector3d closest = p.cwiseMax(trunk.min_m).cwiseMin(trunk.max_m);
    ASSERT_GE((p - closest).norm(), f.limits.hand_radius_m - 1e-6) << "tick " << k;
  }
  // A hand that does not follow: the reference stops max_tracking_error_m ahead of it.
  Fixture g;
  g.in.twist_cmd << 0.0, 0.1, 0.0, 0.0, 0.0, 0.0;
  for (int k = 0; k < 1500; ++k) g.gov.update(g.in, kDt);  // measured hand stays at the start
  EXPECT_LE((g.gov.pos_m() - g.start).norm(), g.limits.max_tracking_error_m + 1e-9);
  EXPECT_GT((g.gov.pos_m() - g.start).norm(), 0.9 * g.limits.max_tracking_error_m);
}

TEST(EeGovernorTest, ItDoesNotTurnFurtherAheadOfAHandThatCannotTurn) {
  // The measured hand is stuck 0.3 rad into the turn (a stretched arm at its singular band):
  // the reference catches up with it and then goes at most max_tracking_error_rad further, while
  // the operator keeps turning, and it keeps following a hand that does turn.
  Fixture f;
  f.in.twist_cmd << 0.0, 0.0, 0.0, 0.0, 0.0, 0.4;  // yaw at 0.4 rad/s
  const Eigen::Matrix3d stuck(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  double ahead_max = 0.0;
  for (int k = 0; k < 3000; ++k) {  // 6 s: 2.4 rad asked
    f.gov.update(f.in, kDt);
    ahead_max = std::max(ahead_max, Eigen::AngleAxisd(f.gov.R() * f.in.ee_R.transpose()).angle());
    const double turned = Eigen::AngleAxisd(f.gov.R()).angle();
    f.in.ee_R = turned < 0.3 ? f.gov.R() : stuck;  // follows up to 0.3 rad, then stops
  }
  const double turned = Eigen::AngleAxisd(f.gov.R()).angle();
  EXPECT_LE(ahead_max, f.limits.max_tracking_error_rad + 1e-9);
  EXPECT_GT(turned, 0.3 + 0.9 * f.limits.max_tracking_error_rad);
  EXPECT_NEAR(f.gov.omega_rad_s().norm(), 0.0, 1e-9);  // stopped, not creeping
  EXPECT_GT(f.gov.refusedSinceCommand_rad(), 1.5);     // and says what it refused
}

TEST(EeGovernorTest, FrozenItHoldsStillAndAllocatesNothing) {
  Fixture f;
  f.in.twist_cmd << 0.05, 0.02, 0.0, 0.0, 0.1, 0.0;
  f.run(100);
  f.in.frozen = true;
  const Eigen::Vector3d pos = f.gov.pos_m();
  const Eigen::Matrix3d R = f.gov.R();
  const test::AllocationScope scope;
  f.run(50);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(f.gov.pos_m(), pos);
  EXPECT_TRUE(f.gov.R().isApprox(R, 0.0));
  EXPECT_EQ(f.gov.vel_m_s().norm(), 0.0);
}

TEST(EeGovernorTest, OrientationStaysWithinItsConeAroundTheStart) {
  Fixture f;
  f.in.twist_cmd << 0.0, 0.0, 0.0, 0.0, 0.0, 1.0;
  for (int k = 0; k < 3000; ++k) {
    f.run(1);
    ASSERT_LE(Eigen::AngleAxisd(f.gov.R()).angle(), f.limits.max_rotation_rad + 1e-6);
  }
  EXPECT_NEAR(Eigen::AngleAxisd(f.gov.R()).angle(), f.limits.max_rotation_rad, 1e-2);
}

}  // namespace
}  // namespace quadarm::plan
