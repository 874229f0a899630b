// The per-tick arm IK (and the one-shot ArmIk it shares its kinematics with) against independent
// oracles: MuJoCo's own forward kinematics (site poses) and Jacobian (mj_jacSite), MuJoCo's
// integration of the floating base (mj_integratePos), finite differences of the reference's own
// trajectory, and the robot's limits and singular bands as ROBOT.md gives them.
#include "quadarm/plan/arm_tracking_ik.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "alloc_counter.h"
#include "quadarm/plan/arm_ik.h"

namespace quadarm::plan {
namespace {

constexpr double kDt_s = 0.002;  // the controller's period
constexpr double kPi = std::numbers::pi;
constexpr int kArm = control::kNumArmJoints;
constexpr int kArmQpos = 7 + control::kFirstArmJoint;
constexpr int kArmDof = 6 + control::kFirstArmJoint;
// ROBOT.md and the manipulation mode: j3 stays 0.25 rad below pi, j5 0.25 rad from 0 (mod 2 pi).
constexpr double kBandHalfWidth_rad = 0.25;
constexpr int kJ1 = 0, kJ2 = 1, kJ3 = 2, kJ5 = 4, kJ6 = 5;
// Rounding of a step scaled to the cap (rad).
constexpr double kRound_rad = 1e-12;

const model::RobotModel& robot() {
  static const model::RobotModel model(std::string(QUADARM_MODELS_DIR) + "/quadarm.xml");
  return model;
}

ArmVector nominalArm() {
  return robot().standPose().segment<kArm>(kArmQpos);
}

model::VectorQ withArm(model::VectorQ q, const ArmVector& arm) {
  q.segment<kArm>(kArmQpos) = arm;
  return q;
}

// The stand configuration with the trunk at pos, rotated by R (world <- base).
model::VectorQ basePose(const Eigen::Vector3d& pos, const Eigen::Matrix3d& R) {
  model::VectorQ q = robot().standPose();
  q.head<3>() = pos;
  const Eigen::Quaterniond quat(R);
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  return q;
}

struct Pose {
  Eigen::Vector3d pos_m;
  Eigen::Matrix3d R;
};

double angleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(a * b.transpose())).angle();
}

// MuJoCo's forward kinematics and site Jacobian on a data object of the test's own.
class MujocoOracle {
 public:
  MujocoOracle() : d_(model::makeData(&robot().mj())) {}
  Pose hand(const model::VectorQ& q) {
    load(q);
    const int ee = robot().eeSite();
    return {Eigen::Vector3d(d_->site_xpos + 3 * ee),
            Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->site_xmat + 9 * ee)};
  }
  // Rows [linear (world, at the site); angular (world)] over all 24 dofs.
  model::Matrix6xV jacobian(const model::VectorQ& q) {
    load(q);
    mj_comPos(&robot().mj(), d_.get());
    Eigen::Matrix<double, 3, control::kNv, Eigen::RowMajor> jacp, jacr;
    mj_jacSite(&robot().mj(), d_.get(), jacp.data(), jacr.data(), robot().eeSite());
    model::Matrix6xV J;
    J << jacp, jacr;
    return J;
  }

 private:
  void load(const model::VectorQ& q) {
    for (int i = 0; i < control::kNq; ++i) d_->qpos[i] = q[i];
    mj_kinematics(&robot().mj(), d_.get());
  }
  model::MjDataPtr d_;
};

// The joint box of ROBOT.md's limits (minus the settings' margin) and the bands, on the nominal's
// side (j3 below pi, j5 between 0 and 2 pi).
void expectInsideLimitsAndBands(const ArmVector& q, double margin_rad, const std::string& where) {
  for (int j : {kJ2, kJ3}) {
    const model::JointLimits& lim = robot().limits(control::kFirstArmJoint + j);
    EXPECT_GE(q[j], lim.q_min_rad + margin_rad - kRound_rad) << where << " j" << j + 1;
    EXPECT_LE(q[j], lim.q_max_rad - margin_rad + kRound_rad) << where << " j" << j + 1;
  }
  EXPECT_LE(q[kJ3], kPi - kBandHalfWidth_rad + kRound_rad) << where;
  EXPECT_GE(q[kJ5], kBandHalfWidth_rad - kRound_rad) << where;
  EXPECT_LE(q[kJ5], 2.0 * kPi - kBandHalfWidth_rad + kRound_rad) << where;
}

// scale * the model's speed limits (rad/s), read here from the model, not from the tracker.
ArmVector speedCap_rad_s(double scale) {
  ArmVector cap;
  for (int j = 0; j < kArm; ++j) {
    cap[j] = scale * robot().limits(control::kFirstArmJoint + j).qd_max_rad_s;
  }
  return cap;
}

// Runs `ticks` updates at a fixed target, base still at q.
const ArmReference& holdTarget(ArmTrackingIk& ik, const model::VectorQ& q, const Pose& target,
                               int ticks) {
  for (int k = 0; k < ticks - 1; ++k) {
    ik.update(q, model::VectorV::Zero(), target.pos_m, target.R, model::Vector6d::Zero(), kDt_s);
  }
  return ik.update(q, model::VectorV::Zero(), target.pos_m, target.R, model::Vector6d::Zero(),
                   kDt_s);
}

TEST(ArmTrackingIkTest, ReachesForwardKinematicsTargetsFromTheNominal) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> joint(-0.3, 0.3), shift(-0.05, 0.05), tilt(-0.15, 0.15),
      yaw(-0.6, 0.6);
  MujocoOracle oracle;
  ArmTrackingIk ik(robot());
  for (int trial = 0; trial < 20; ++trial) {
    // A measured base off the stand pose: the target is relative to it.
    const Eigen::Matrix3d R_base = (Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
    const model::VectorQ q =
        basePose(Eigen::Vector3d(shift(rng), shift(rng), 0.42 + shift(rng)), R_base);
    ArmVector arm = nominalArm();
    for (int j = 0; j < kArm; ++j) arm[j] += joint(rng);
    const Pose target = oracle.hand(withArm(q, arm));

    ik.reset(nominalArm());
    const ArmReference& ref = holdTarget(ik, q, target, 1000);  // 2 s
    const Pose reached = oracle.hand(withArm(q, ref.q_rad));
    EXPECT_TRUE(ref.reachable) << "trial " << trial;
    EXPECT_FALSE(ref.rate_limited) << "trial " << trial;
    EXPECT_LT((reached.pos_m - target.pos_m).norm(), 1e-6) << "trial " << trial;
    EXPECT_LT(angleBetween(reached.R, target.R), 1e-5) << "trial " << trial;
    EXPECT_NEAR(ref.position_error_m, (reached.pos_m - target.pos_m).norm(), 1e-9);
    expectInsideLimitsAndBands(ref.q_rad, ArmTrackingIkSettings{}.position_margin_rad,
                               "trial " + std::to_string(trial));
  }
}

// Targets the arm cannot reach: the reference stays inside the limits and bands on every tick,
// says it is not reachable, and reports the error the hand really has.
void expectGovernedOnTheWay(const Pose& target, int ticks) {
  const ArmTrackingIkSettings settings;
  MujocoOracle oracle;
  ArmTrackingIk ik(robot(), settings);
  ik.reset(nominalArm());
  const model::VectorQ q = robot().standPose();
  for (int k = 0; k < ticks; ++k) {
    const ArmReference& ref = ik.update(q, model::VectorV::Zero(), target.pos_m, target.R,
                                        model::Vector6d::Zero(), kDt_s);
    expectInsideLimitsAndBands(ref.q_rad, settings.position_margin_rad,
                               "tick " + std::to_string(k));
    if (::testing::Test::HasFailure()) return;
  }
  const ArmReference& ref = ik.reference();
  const Pose reached = oracle.hand(withArm(q, ref.q_rad));
  EXPECT_FALSE(ref.reachable);
  EXPECT_NEAR(ref.position_error_m, (reached.pos_m - target.pos_m).norm(), 1e-9);
  EXPECT_NEAR(ref.orientation_error_rad, angleBetween(target.R, reached.R), 1e-9);
  EXPECT_TRUE(ref.position_error_m > settings.position_tolerance_m ||
              ref.orientation_error_rad > settings.orientation_tolerance_rad);
}

TEST(ArmTrackingIkTest, OutOfReachTargetKeepsLimitsAndBands) {
  MujocoOracle oracle;
  Pose target = oracle.hand(robot().standPose());
  target.pos_m += Eigen::Vector3d(1.5, 0.3, 0.2);  // about 2 m from the shoulder; reach 0.9 m
  expectGovernedOnTheWay(target, 2000);
}

TEST(ArmTrackingIkTest, OutOfReachReferenceSettlesInsteadOfWandering) {
  MujocoOracle oracle;
  Pose target = oracle.hand(robot().standPose());
  target.pos_m += Eigen::Vector3d(1.5, 0.3, 0.2);
  ArmTrackingIk ik(robot());
  ik.reset(nominalArm());
  double last_error = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 6000; ++k) {  // 12 s
    const ArmReference& ref = holdTarget(ik, robot().standPose(), target, 1);
    const double error = std::hypot(ref.position_error_m, ref.orientation_error_rad);
    ASSERT_LE(error, last_error) << "tick " << k;  // a fixed target: the error never grows
    last_error = error;
  }
  const ArmVector settled = ik.reference().q_rad;
  holdTarget(ik, robot().standPose(), target, 500);
  EXPECT_LT((ik.reference().q_rad - settled).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(ik.reference().qd_rad_s.norm(), 1e-9);
}

TEST(ArmTrackingIkTest, TargetNeedingJ3BelowItsLimitStopsJ3NearTheLimit) {
  MujocoOracle oracle;
  ArmVector arm = nominalArm();
  arm[kJ3] = 0.15;  // limit 19 deg = 0.33 rad: the elbow folded further than it can
  expectGovernedOnTheWay(oracle.hand(withArm(robot().standPose(), arm)), 2000);
  ArmTrackingIk ik(robot());
  ik.reset(nominalArm());
  const ArmReference& ref =
      holdTarget(ik, robot().standPose(), oracle.hand(withArm(robot().standPose(), arm)), 2000);
  const model::JointLimits& lim = robot().limits(control::kFirstArmJoint + kJ3);
  // j3 ends pressed toward the bound the target needs (the closest pose the arm can reach is not
  // exactly on it: the other joints trade position against orientation error).
  EXPECT_NEAR(ref.q_rad[kJ3], lim.q_min_rad + ArmTrackingIkSettings{}.position_margin_rad, 0.01);
}

TEST(ArmTrackingIkTest, TargetsInsideTheSingularBandsKeepTheBands) {
  MujocoOracle oracle;
  ArmVector stretched = nominalArm();
  stretched[kJ3] = kPi - 0.05;  // elbow almost straight, inside the j3 band
  expectGovernedOnTheWay(oracle.hand(withArm(robot().standPose(), stretched)), 2000);
  ArmVector wrist = nominalArm();
  wrist[kJ5] = 0.05;  // wrist axes j4, j6 almost aligned, inside the j5 band
  // Only the band is asserted here: whether the pose is reachable from the other side of the
  // wrist depends on the wrist's geometry, so expectGovernedOnTheWay's last checks do not apply.
  const ArmTrackingIkSettings settings;
  ArmTrackingIk ik(robot(), settings);
  ik.reset(nominalArm());
  const Pose target = oracle.hand(withArm(robot().standPose(), wrist));
  for (int k = 0; k < 2000; ++k) {
    const ArmReference& ref = ik.update(robot().standPose(), model::VectorV::Zero(), target.pos_m,
                                        target.R, model::Vector6d::Zero(), kDt_s);
    expectInsideLimitsAndBands(ref.q_rad, settings.position_margin_rad,
                               "tick " + std::to_string(k));
    if (::testing::Test::HasFailure()) return;
  }
}

// Follows the hand of the arm configuration path(t) from the nominal; returns the largest per-tick
// step of each joint over the run and leaves the tracker at the end of the path.
// The path ends at ticks * dt, the duration rounded to whole ticks.
ArmVector followPath(ArmTrackingIk& ik, int ticks, ArmVector (*path)(double)) {
  MujocoOracle oracle;
  const model::VectorQ q = robot().standPose();
  ArmVector largest_step = ArmVector::Zero();
  ArmVector last = ik.reference().q_rad;
  for (int k = 1; k <= ticks; ++k) {
    const Pose target = oracle.hand(withArm(q, path(k * kDt_s)));
    const ArmReference& ref = ik.update(q, model::VectorV::Zero(), target.pos_m, target.R,
                                        model::Vector6d::Zero(), kDt_s);
    largest_step = largest_step.cwiseMax((ref.q_rad - last).cwiseAbs());
    last = ref.q_rad;
  }
  return largest_step;
}

constexpr double kJ1Rate_rad_s = -0.3;
ArmVector j1AcrossPi(double t_s) {
  ArmVector arm = nominalArm();
  arm[kJ1] += kJ1Rate_rad_s * t_s;
  return arm;
}

TEST(ArmTrackingIkTest, J1ReferenceCrossesPiContinuously) {
  ASSERT_GT(nominalArm()[kJ1], kPi);  // the stand pose's j1 is 3.45 rad: the path crosses pi
  constexpr int kTicks = 1250;        // 2.5 s: j1 from 3.45 to 2.70 rad
  ArmTrackingIk ik(robot());
  ik.reset(nominalArm());
  const ArmVector largest_step = followPath(ik, kTicks, j1AcrossPi);
  const ArmVector cap_step = speedCap_rad_s(ArmTrackingIkSettings{}.speed_scale) * kDt_s;
  for (int j = 0; j < kArm; ++j) EXPECT_LE(largest_step[j], cap_step[j] + kRound_rad) << j;
  EXPECT_LT(ik.reference().q_rad[kJ1], kPi - 0.3);
  EXPECT_LT((ik.reference().q_rad - j1AcrossPi(kTicks * kDt_s)).cwiseAbs().maxCoeff(), 1e-4);
}

constexpr double kJ6Rate_rad_s = 0.6;  // below j6's capped limit 0.9 * 0.838
ArmVector j6Spinning(double t_s) {
  ArmVector arm = nominalArm();
  arm[kJ6] += kJ6Rate_rad_s * t_s;
  return arm;
}

TEST(ArmTrackingIkTest, WristSpinsMoreThanATurnWithoutUnwinding) {
  // The hand's target turns 2 pi + 1 rad about the wrist's own axis; the orientation error wraps
  // (the target's pose repeats every turn), the reference must not: it ends one full turn on.
  const int ticks = static_cast<int>(std::ceil((2.0 * kPi + 1.0) / kJ6Rate_rad_s / kDt_s));
  ArmTrackingIk ik(robot());
  ik.reset(nominalArm());
  const ArmVector largest_step = followPath(ik, ticks, j6Spinning);
  const ArmVector cap_step = speedCap_rad_s(ArmTrackingIkSettings{}.speed_scale) * kDt_s;
  for (int j = 0; j < kArm; ++j) EXPECT_LE(largest_step[j], cap_step[j] + kRound_rad) << j;
  EXPECT_GT(ik.reference().q_rad[kJ6], kPi + 2.0 * kPi);
  EXPECT_LT((ik.reference().q_rad - j6Spinning(ticks * kDt_s)).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(ArmTrackingIkTest, TargetJumpIsFollowedAtTheSpeedLimit) {
  const ArmTrackingIkSettings settings;
  MujocoOracle oracle;
  const model::VectorQ q = robot().standPose();
  ArmTrackingIk ik(robot(), settings);
  ik.reset(nominalArm());
  Pose target = oracle.hand(q);
  ASSERT_TRUE(holdTarget(ik, q, target, 10).reachable);
  target.pos_m += Eigen::Vector3d(0.0, 0.3, 0.0);  // 0.3 m to the left, same orientation

  const ArmVector cap = speedCap_rad_s(settings.speed_scale);
  ArmVector last = ik.reference().q_rad;
  int capped_ticks = 0;
  int first_reachable_tick = -1;
  bool first_tick_rate_limited = false;
  constexpr int kTicks = 2000;  // 4 s
  for (int k = 0; k < kTicks; ++k) {
    const ArmReference& ref = ik.update(q, model::VectorV::Zero(), target.pos_m, target.R,
                                        model::Vector6d::Zero(), kDt_s);
    const ArmVector step = ref.q_rad - last;
    last = ref.q_rad;
    for (int j = 0; j < kArm; ++j) {
      ASSERT_LE(std::abs(step[j]), cap[j] * kDt_s + kRound_rad) << "tick " << k << " j" << j + 1;
      ASSERT_LE(std::abs(ref.qd_rad_s[j]), cap[j] * (1.0 + 1e-12)) << "tick " << k;
    }
    if (k == 0) first_tick_rate_limited = ref.rate_limited;
    if (ref.rate_limited) {
      ++capped_ticks;
      // Catching up, qd_ref is the reference's own speed (the target's twist is zero).
      EXPECT_LT((ref.qd_rad_s - step / kDt_s).cwiseAbs().maxCoeff(), 1e-9) << "tick " << k;
    }
    if (ref.reachable && first_reachable_tick < 0) first_reachable_tick = k;
  }
  EXPECT_TRUE(first_tick_rate_limited);
  // 0.3 m at the arm's speed takes most of a second, not one tick.
  EXPECT_GT(capped_ticks, 100);
  EXPECT_GT(first_reachable_tick, 100);
  const ArmReference& ref = ik.reference();
  EXPECT_TRUE(ref.reachable);
  EXPECT_FALSE(ref.rate_limited);
  const Pose reached = oracle.hand(withArm(q, ref.q_rad));
  EXPECT_LT((reached.pos_m - target.pos_m).norm(), 1e-6);
  EXPECT_LT(angleBetween(reached.R, target.R), 1e-5);
  EXPECT_LT(ref.qd_rad_s.norm(), 1e-9);
}

// A smooth target in the world: a sine along a fixed direction and a sine rotation about a fixed
// world axis, R(t) = exp(axis theta(t)) R0, so its world angular velocity is axis theta'(t).
struct MovingTarget {
  Pose start;
  Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  Eigen::Vector3d axis = Eigen::Vector3d(-0.2, 0.7, 0.4).normalized();
  double amplitude_m = 0.03, amplitude_rad = 0.08, omega_rad_s = 2.0 * kPi * 0.25;
  Pose at(double t) const {
    return {start.pos_m + dir * amplitude_m * std::sin(omega_rad_s * t),
            Eigen::AngleAxisd(amplitude_rad * std::sin(omega_rad_s * t), axis) * start.R};
  }
  model::Vector6d twist(double t) const {
    model::Vector6d tw;
    tw << dir * amplitude_m * omega_rad_s * std::cos(omega_rad_s * t),
        axis * amplitude_rad * omega_rad_s * std::cos(omega_rad_s * t);
    return tw;
  }
};

// Follows the moving target while the base moves with the constant twist v (base pose integrated
// by MuJoCo), and checks, after a few ticks, qd_ref against the central differences of
// q_ref and the hand's world twist J v_total (mj_jacSite, arm at qd_ref) against the target's.
void checkVelocityReference(const model::VectorV& v_base) {
  MujocoOracle oracle;
  MovingTarget target;
  target.start = oracle.hand(robot().standPose());
  ArmTrackingIk ik(robot());
  ik.reset(nominalArm());
  model::VectorQ q = robot().standPose();
  constexpr int kTicks = 600, kSettle = 50;  // 1.2 s
  std::vector<ArmVector> q_ref(kTicks), qd_ref(kTicks);
  double worst_twist = 0.0, worst_fd = 0.0, peak_qd = 0.0, worst_pos_m = 0.0;
  for (int k = 0; k < kTicks; ++k) {
    const double t = k * kDt_s;
    const Pose p = target.at(t);
    const ArmReference& ref = ik.update(q, v_base, p.pos_m, p.R, target.twist(t), kDt_s);
    ASSERT_TRUE(ref.reachable) << "tick " << k;
    ASSERT_FALSE(ref.rate_limited) << "tick " << k << " qd_ref " << ref.qd_rad_s.transpose();
    q_ref[k] = ref.q_rad;
    qd_ref[k] = ref.qd_rad_s;
    if (k >= kSettle) {
      model::VectorV v_total = v_base;
      v_total.segment<kArm>(kArmDof) = ref.qd_rad_s;
      const model::Vector6d hand_twist = oracle.jacobian(withArm(q, ref.q_rad)) * v_total;
      worst_twist = std::max(worst_twist, (hand_twist - target.twist(t)).norm());
      // The hand at q_ref on the measured (moving) base stays on the world target.
      worst_pos_m =
          std::max(worst_pos_m, (oracle.hand(withArm(q, ref.q_rad)).pos_m - p.pos_m).norm());
      peak_qd = std::max(peak_qd, ref.qd_rad_s.cwiseAbs().maxCoeff());
    }
    mj_integratePos(&robot().mj(), q.data(), v_base.data(), kDt_s);
  }
  for (int k = kSettle; k < kTicks - 1; ++k) {
    const ArmVector fd = (q_ref[k + 1] - q_ref[k - 1]) / (2.0 * kDt_s);
    worst_fd = std::max(worst_fd, (fd - qd_ref[k]).cwiseAbs().maxCoeff());
  }
  // The joints move at up to half a rad/s; the velocity DLS damping (1e-5 against squared
  // singular values of 0.01 and more) biases qd_ref by about 0.1 percent of that, the central
  // difference's O(dt^2) term by far less.
  EXPECT_GT(peak_qd, 0.1);
  EXPECT_LT(worst_fd, 2e-3 * peak_qd);
  EXPECT_LT(worst_twist, 5e-4);  // m/s and rad/s, against a target twist of up to 0.13
  EXPECT_LT(worst_pos_m, 1e-6);
}

TEST(ArmTrackingIkTest, VelocityReferenceMatchesTheReferenceTrajectoryBaseStill) {
  checkVelocityReference(model::VectorV::Zero());
}

TEST(ArmTrackingIkTest, VelocityReferenceKeepsTheHandOnTheTargetBaseMoving) {
  model::VectorV v = model::VectorV::Zero();
  v.head<3>() << 0.05, -0.03, 0.02;      // trunk origin, world (m/s)
  v.segment<3>(3) << 0.03, -0.05, 0.08;  // trunk axes (rad/s)
  checkVelocityReference(v);
}

TEST(ArmTrackingIkTest, UpdateAllocatesNothing) {
  MujocoOracle oracle;
  ArmTrackingIk ik(robot());
  ik.reset(nominalArm());
  const model::VectorQ q = robot().standPose();
  Pose target = oracle.hand(q);
  model::VectorV v = model::VectorV::Zero();
  v[0] = 0.1;
  const model::Vector6d twist = model::Vector6d::Constant(0.05);
  const test::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    if (k == 100) target.pos_m.y() += 0.3;  // a jump: the capped path too
    ik.update(q, v, target.pos_m, target.R, twist, kDt_s);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(ik.reference().rate_limited);
}

TEST(ArmTrackingIkTest, RejectsBadSettingsAndPeriod) {
  ArmTrackingIkSettings s;
  s.speed_scale = 1.5;
  EXPECT_THROW(ArmTrackingIk(robot(), s), std::invalid_argument);
  s = {};
  s.iterations_per_tick = 0;
  EXPECT_THROW(ArmTrackingIk(robot(), s), std::invalid_argument);
  ArmTrackingIk ik(robot());
  EXPECT_THROW(ik.update(robot().standPose(), model::VectorV::Zero(), Eigen::Vector3d::Zero(),
                         Eigen::Matrix3d::Identity(), model::Vector6d::Zero(), 0.0),
               std::invalid_argument);
}

TEST(ArmIkTest, OneShotSolveReachesForwardKinematicsTargets) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> joint(-0.4, 0.4);
  MujocoOracle oracle;
  ArmIk ik(robot());
  for (int trial = 0; trial < 10; ++trial) {
    ArmVector arm = nominalArm();
    for (int j = 0; j < kArm; ++j) arm[j] += joint(rng);
    const Pose target = oracle.hand(withArm(robot().standPose(), arm));
    const ArmIkResult r = ik.solve(robot().standPose(), target.pos_m, target.R);
    ASSERT_TRUE(r.converged) << "trial " << trial;
    const Pose reached = oracle.hand(withArm(robot().standPose(), r.q_rad));
    EXPECT_LT((reached.pos_m - target.pos_m).norm(), 1e-4 + 1e-12);
    EXPECT_LT(angleBetween(reached.R, target.R), 1e-3 + 1e-12);
  }
}

}  // namespace
}  // namespace quadarm::plan
