// Each task's rows against its definition, checked through an independent route: MuJoCo's own
// forward dynamics, eq. (8) evaluated directly, the Taylor prediction of the joint motion, and
// finite differences of the simulated motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "../model/test_configurations.h"
#include "quadarm/qp/hqp.h"
#include "quadarm/wbc/manipulation_stack.h"
#include "quadarm/wbc/tasks.h"

namespace quadarm::wbc {
namespace {

using L = VarLayout;

const model::RobotModel& robot() {
  static const model::RobotModel model(std::string(QUADARM_MODELS_DIR) + "/quadarm.xml");
  return model;
}

VectorY randomY(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  VectorY y;
  for (int i = 0; i < L::kSize; ++i) y[i] = normal(rng) * (i < L::kForceStart ? 5.0 : 50.0);
  return y;
}

class TasksTest : public ::testing::Test {
 protected:
  model::RobotDynamics dyn{robot()};
  std::mt19937 rng{7};
};

TEST_F(TasksTest, DynamicsRowsHoldForMujocosForwardDynamicsUnderContactForces) {
  const mjModel& m = robot().mj();
  model::MjDataPtr d = model::makeData(&m);
  qp::Task task = makeTask("dynamics", kDynamicsRows, 0);
  for (int c = 0; c < 10; ++c) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = test::randomVelocity(rng);
    const VectorY y_forces = randomY(rng);
    dyn.update(q, v);
    // Apply lambda at the feet as generalised forces J_c^T lambda, with zero torque: MuJoCo's
    // qacc must satisfy the floating-base rows [M_b, -J_cb^T] [qacc; lambda] = -h_b.
    mju_copy(d->qpos, q.data(), control::kNq);
    mju_copy(d->qvel, v.data(), control::kNv);
    model::VectorV generalized = model::VectorV::Zero();
    for (int f = 0; f < control::kNumFeet; ++f) {
      generalized += dyn.J_foot[f].transpose() * L::force(y_forces, f);
    }
    mju_copy(d->qfrc_applied, generalized.data(), control::kNv);
    mj_forward(&m, d.get());
    VectorY y = y_forces;
    L::vdot(y) = Eigen::Map<const model::VectorV>(d->qacc);
    updateDynamicsTask(dyn, task);
    const Eigen::VectorXd residual = task.A * y - task.b;
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, task.b.cwiseAbs().maxCoeff()));
  }
}

TEST_F(TasksTest, TorqueLimitRowsAreEquationEightAgainstTheLimits) {
  qp::Task task = makeTask("torque", 0, kTorqueLimitRows);
  for (int c = 0; c < 10; ++c) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = test::randomVelocity(rng);
    dyn.update(q, v);
    updateTorqueLimitTask(dyn, nullptr, 0.0, task);
    const VectorY y = randomY(rng);
    // Eq. (8) directly: tau = M_j vdot + h_j - J_cj^T lambda.
    Eigen::Matrix<double, control::kNumJoints, 1> tau =
        (dyn.M * L::vdot(y) + dyn.h).tail<control::kNumJoints>();
    for (int f = 0; f < control::kNumFeet; ++f) {
      tau -= (dyn.J_foot[f].transpose() * L::force(y, f)).tail<control::kNumJoints>();
    }
    const Eigen::VectorXd slack = task.f - task.D * y;  // >= 0 where the row is met
    for (int j = 0; j < control::kNumJoints; ++j) {
      const double limit = robot().limits(j).tau_max_Nm;
      // Rows are in fractions of the limit.
      EXPECT_NEAR(slack[j] * limit, limit - tau[j], 1e-8 * std::max(1.0, std::abs(tau[j])));
      EXPECT_NEAR(slack[control::kNumJoints + j] * limit, limit + tau[j],
                  1e-8 * std::max(1.0, std::abs(tau[j])));
    }
  }
}

// The slew-rate bound: each row is eq. (8) against min(limit, last + step) and
// max(-limit, last - step), and the physics stays feasible with it: the last torque itself, with
// any forces, and the accelerations of the whole dynamics (MuJoCo-independent: M and h of dyn).
TEST_F(TasksTest, TorqueSlewBoundNarrowsEachBoxAroundTheLastTorqueAndNeverEmptiesIt) {
  qp::Task task = makeTask("torque", 0, kTorqueLimitRows);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  constexpr double kStepFrac = 0.05;
  for (int c = 0; c < 10; ++c) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = test::randomVelocity(rng);
    dyn.update(q, v);
    control::JointCommand::JointVector tau_last;
    for (int j = 0; j < control::kNumJoints; ++j) {
      // Some beyond the limit: a caller's torque is taken as its clamp to the limit.
      tau_last[j] = 1.2 * unit(rng) * robot().limits(j).tau_max_Nm;
    }
    updateTorqueLimitTask(dyn, &tau_last, kStepFrac, task);
    const VectorY y = randomY(rng);
    Eigen::Matrix<double, control::kNumJoints, 1> tau =
        (dyn.M * L::vdot(y) + dyn.h).tail<control::kNumJoints>();
    for (int f = 0; f < control::kNumFeet; ++f) {
      tau -= (dyn.J_foot[f].transpose() * L::force(y, f)).tail<control::kNumJoints>();
    }
    const Eigen::VectorXd slack = task.f - task.D * y;
    for (int j = 0; j < control::kNumJoints; ++j) {
      const double limit = robot().limits(j).tau_max_Nm;
      const double last = std::clamp(tau_last[j], -limit, limit);
      const double hi = std::min(limit, last + kStepFrac * limit);
      const double lo = std::max(-limit, last - kStepFrac * limit);
      const double tol = 1e-8 * std::max(1.0, std::abs(tau[j]));
      EXPECT_NEAR(slack[j] * limit, hi - tau[j], tol);
      EXPECT_NEAR(slack[control::kNumJoints + j] * limit, tau[j] - lo, tol);
    }

    // Feasible: y with the clamped last torque, random forces, vdot = M^-1 (S^T tau + J^T f - h).
    VectorY y_last = randomY(rng);
    model::VectorV generalized = -dyn.h;
    for (int j = 0; j < control::kNumJoints; ++j) {
      const double limit = robot().limits(j).tau_max_Nm;
      generalized[L::kBaseDofs + j] += std::clamp(tau_last[j], -limit, limit);
    }
    for (int f = 0; f < control::kNumFeet; ++f) {
      generalized += dyn.J_foot[f].transpose() * L::force(y_last, f);
    }
    L::vdot(y_last) = dyn.M.ldlt().solve(generalized);
    const Eigen::VectorXd rows = task.D * y_last - task.f;
    EXPECT_LE(rows.maxCoeff(), 1e-8);

    // Off (step 0) with a last torque: the plain limits.
    qp::Task plain = makeTask("torque", 0, kTorqueLimitRows);
    updateTorqueLimitTask(dyn, nullptr, 0.0, plain);
    updateTorqueLimitTask(dyn, &tau_last, 0.0, task);
    EXPECT_EQ(task.f, plain.f);
  }
}

// Below the hand's rows, the base pose and the arm's accelerations share a level: the solve must
// be the weighted least squares of the two under the hand's rows (the KKT system, solved here
// directly), and near a singular arm the damping must keep the arm's accelerations bounded.
TEST_F(TasksTest, ArmDampingBesideTheBasePoseIsTheWeightedSplitUnderTheHand) {
  // The most singular wrist angle near j5 = pi at the stand pose (the arm Jacobian's SVD).
  constexpr int kJ5 = control::kFirstArmJoint + 4;
  model::VectorQ q = robot().standPose();
  double sigma_min = 1e9, best_j5 = 0.0;
  for (double j5 = std::numbers::pi - 0.5; j5 <= std::numbers::pi + 0.5; j5 += 0.005) {
    q[7 + kJ5] = j5;
    dyn.update(q, model::VectorV::Zero());
    Eigen::Matrix<double, 6, 6> j_arm =
        dyn.J_ee.middleCols<6>(L::jointVdot(control::kFirstArmJoint));
    j_arm.bottomRows<3>() *= kEeAngularScale_m;
    const double s = Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>>(j_arm).singularValues()[5];
    if (s < sigma_min) sigma_min = s, best_j5 = j5;
  }
  q[7 + kJ5] = best_j5;
  dyn.update(q, model::VectorV::Zero());
  ASSERT_LT(sigma_min, 0.01);  // the oracle below is about a nearly singular arm

  qp::Task hand = makeTask("end_effector", kPoseRows, 0);
  hand.A.leftCols<L::kNumVdot>() = dyn.J_ee;
  hand.A.bottomRows<3>() *= kEeAngularScale_m;
  hand.b.setZero();  // the hand held still (v = 0, so no Jdot v)
  Eigen::Matrix<double, 6, 1> a_base;
  a_base << 0.5, -0.3, 0.4, 0.8, -0.6, 0.2;  // m/s^2, rad/s^2
  qp::Task base = makeTask("base_pose", kPoseRows, 0);
  base.A.leftCols<6>().setIdentity();
  base.b = a_base;

  for (const double w : {0.0, ManipulationConfig{}.arm_acc_damping}) {
    SCOPED_TRACE("weight " + std::to_string(w));
    qp::Task damping = makeTask("arm_acceleration_damping", control::kNumArmJoints, 0);
    updateArmAccelerationDampingTask(w, damping);
    qp::Task lower = makeTask("base_pose", 2 * kPoseRows, 0);
    copyRowsInto({&base, &damping}, lower);
    const std::vector<qp::Task> levels = {hand, lower};
    qp::HqpSolver solver;
    solver.setup(L::kSize, {qp::shapeOf(hand), qp::shapeOf(lower)});
    ASSERT_EQ(solver.solve(levels), qp::HqpStatus::Solved);
    const VectorY& y = solver.solution();
    EXPECT_LT((hand.A * y - hand.b).norm(), 1e-9);  // the hand's rows first, exactly

    // Oracle: min |x_b - a|^2 + w^2 |x_a|^2 s.t. J_b x_b + J_a x_a = 0 over the base's and the
    // arm's accelerations (the hand's rows have no leg columns).
    Eigen::Matrix<double, 6, 12> j;
    j << hand.A.leftCols<6>(), hand.A.middleCols<6>(L::jointVdot(control::kFirstArmJoint));
    Eigen::Matrix<double, 18, 18> kkt = Eigen::Matrix<double, 18, 18>::Zero();
    kkt.topLeftCorner<6, 6>().setIdentity();
    kkt.block<6, 6>(6, 6) = w * w * Eigen::Matrix<double, 6, 6>::Identity();
    kkt.topRightCorner<12, 6>() = j.transpose();
    kkt.bottomLeftCorner<6, 12>() = j;
    Eigen::Matrix<double, 18, 1> rhs = Eigen::Matrix<double, 18, 1>::Zero();
    rhs.head<6>() = a_base;
    const Eigen::Matrix<double, 18, 1> x = kkt.fullPivLu().solve(rhs);
    const Eigen::Matrix<double, 6, 1> arm = y.segment<6>(L::jointVdot(control::kFirstArmJoint));
    if (w > 0.0) {
      EXPECT_LT((y.head<6>() - x.head<6>()).norm(), 1e-7);
      EXPECT_LT((arm - x.segment<6>(6)).norm(), 1e-6 * std::max(1.0, arm.norm()));
      // At the optimum w^2 |x_a|^2 is at most the cost of x = 0, |a|^2 (the hand's b is 0 here).
      EXPECT_LE(arm.norm(), a_base.norm() / w * (1.0 + 1e-9));
    } else {
      // Undamped, the base's rows hold exactly and the arm pays for them through its inverse:
      // x_a = -J_a^-1 J_b a, far larger than the damped bound |a| / w.
      EXPECT_LT((y.head<6>() - a_base).norm(), 1e-8);
      const Eigen::Matrix<double, 6, 1> undamped =
          -j.rightCols<6>().fullPivLu().solve(j.leftCols<6>() * a_base);
      EXPECT_LT((arm - undamped).norm(), 1e-6 * undamped.norm());
      EXPECT_GT(arm.norm(), a_base.norm() / ManipulationConfig{}.arm_acc_damping);
    }
  }
}

TEST_F(TasksTest, FrictionRowsAreThePolygonInscribedInTheConeAndSwingFeetCarryNothing) {
  for (const int facets : {4, 8}) {
    SCOPED_TRACE("facets " + std::to_string(facets));
    qp::Task task = makeTask("friction", 0, kFrictionRows);
    qp::Task swing = makeTask("swing", kSwingForceRows, 0);
    Contacts contacts;
    contacts.stance = {true, false, true, true};
    contacts.normal[2] = Eigen::Vector3d(0.0, std::sin(0.35), std::cos(0.35));  // a 20 deg slope
    contacts.force_max_scale[3] = 0.5;  // HR ramping in: half the normal-force bound
    const FrictionParams params{0.5, 5.0, 300.0, facets};
    updateFrictionTask(contacts, params, task);
    updateSwingForceTask(contacts, swing);
    const double mu = params.mu;
    for (int f : {0, 2, 3}) {
      const Eigen::Vector3d n = contacts.normal[f];
      const auto rows = [&](const Eigen::Vector3d& force) {
        VectorY y = VectorY::Zero();
        L::force(y, f) = force;
        return Eigen::VectorXd(task.D.middleRows<kFrictionRowsPerFoot>(kFrictionRowsPerFoot * f) *
                                   y -
                               task.f.segment<kFrictionRowsPerFoot>(kFrictionRowsPerFoot * f));
      };
      std::normal_distribution<double> normal(0.0, 1.0);
      for (int k = 0; k < 50; ++k) {
        // A random tangent direction: the polygon contains the circle of slope mu cos(pi / N) (its
        // inscribed cone) and lies inside the true cone of slope mu, so a force just outside the
        // true cone is outside the polygon in every direction.
        const Eigen::Vector3d t =
            n.cross(Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).normalized();
        EXPECT_LE(rows(100.0 * n + 0.999 * mu * std::cos(M_PI / facets) * 100.0 * t).maxCoeff(),
                  0.0);
        EXPECT_GT(rows(100.0 * n + 1.001 * mu * 100.0 * t).maxCoeff(), 0.0);
      }
      // Rows are in fractions of f_max: 3 N short of the minimum, 10 N above the maximum.
      EXPECT_NEAR(rows(2.0 * n)[0] * params.f_max_N, 3.0, 1e-12);
      const double f_max = params.f_max_N * contacts.force_max_scale[f];
      EXPECT_NEAR(rows((f_max + 10.0) * n)[kFrictionRowsPerFoot - 1] * params.f_max_N, 10.0, 1e-12);
      EXPECT_GT(rows(-10.0 * n).maxCoeff(), 0.0);  // pulling on the ground is never allowed
      // The polygon's corners point up and down the slope (on level ground: along x and y), where
      // it reaches the full mu: standing still on 20 deg needs tan(0.35) = 0.365 along the slope.
      const Eigen::Vector3d uphill = (Eigen::Vector3d::UnitZ() - n.z() * n).norm() > 1e-9
                                         ? Eigen::Vector3d(Eigen::Vector3d::UnitZ() - n.z() * n)
                                         : Eigen::Vector3d::UnitX();
      const Eigen::Vector3d u = uphill.normalized();
      EXPECT_LE(rows(100.0 * n + 0.99 * mu * 100.0 * u).maxCoeff(), 0.0);
      EXPECT_LE(rows(100.0 * n - 0.99 * mu * 100.0 * u).maxCoeff(), 0.0);
      EXPECT_LE(rows(100.0 * n + 0.99 * mu * 100.0 * n.cross(u)).maxCoeff(), 0.0);
    }
    {  // HL on the slope holds a vertical (gravity's) force
      VectorY y = VectorY::Zero();
      L::force(y, 2) = Eigen::Vector3d(0.0, 0.0, 100.0);
      EXPECT_LE((task.D.middleRows<kFrictionRowsPerFoot>(kFrictionRowsPerFoot * 2) * y -
                 task.f.segment<kFrictionRowsPerFoot>(kFrictionRowsPerFoot * 2))
                    .maxCoeff(),
                0.0);
    }
    // Swing foot FR: no inequality rows; the equality rows pin its force to zero.
    EXPECT_EQ(task.D.middleRows<kFrictionRowsPerFoot>(kFrictionRowsPerFoot).cwiseAbs().sum(), 0.0);
    VectorY y = VectorY::Zero();
    L::force(y, 1) = Eigen::Vector3d(1.0, -2.0, 3.0);
    EXPECT_TRUE((swing.A * y - swing.b).segment<3>(3).isApprox(Eigen::Vector3d(1.0, -2.0, 3.0)));
    L::force(y, 0) = Eigen::Vector3d(4.0, 5.0, 6.0);  // a stance foot's force is not pinned
    EXPECT_EQ((swing.A * y - swing.b).segment<3>(0).norm(), 0.0);
  }
}

TEST_F(TasksTest, JointLimitBoundsStopTheTaylorPredictionAtTheLimit) {
  qp::Task task = makeTask("joint_limits", 0, kJointLimitRows);
  const JointLimitParams params{0.002, 4.0, 0.0, 0.0, 1.0};  // no margins: the physical limits
  const double dt = params.lookahead_k * params.control_dt_s;
  for (int c = 0; c < 10; ++c) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = test::randomVelocity(rng);
    updateJointLimitTask(robot(), q, v, params, task);
    for (int j = 0; j < control::kNumJoints; ++j) {
      const model::JointLimits& lim = robot().limits(j);
      const double scale = task.D(j, L::jointVdot(j));  // rows divided by qd_max / dt
      const double upper = task.f[j] / scale;
      const double lower = -task.f[control::kNumJoints + j] / scale;
      EXPECT_NEAR(scale, dt / lim.qd_max_rad_s, 1e-15);
      const double qj = q[7 + j], qdj = v[6 + j];
      // At the upper bound, the prediction reaches the position limit or the speed limit exactly,
      // and exceeds neither.
      const double q_pred = qj + qdj * dt + 0.5 * upper * dt * dt;
      const double qd_pred = qdj + upper * dt;
      EXPECT_TRUE(!lim.position_limited || q_pred <= lim.q_max_rad + 1e-9) << robot().jointName(j);
      EXPECT_LE(qd_pred, lim.qd_max_rad_s + 1e-9);
      const bool touches = std::abs(qd_pred - lim.qd_max_rad_s) < 1e-9 ||
                           (lim.position_limited && std::abs(q_pred - lim.q_max_rad) < 1e-9);
      EXPECT_TRUE(touches) << robot().jointName(j);
      const double q_pred_low = qj + qdj * dt + 0.5 * lower * dt * dt;
      EXPECT_TRUE(!lim.position_limited || q_pred_low >= lim.q_min_rad - 1e-9);
      EXPECT_GE(qdj + lower * dt, -lim.qd_max_rad_s - 1e-9);
      // The rows act on that joint's acceleration alone.
      EXPECT_EQ(task.D.row(j).cwiseAbs().sum(), scale);
      EXPECT_EQ(task.D(control::kNumJoints + j, L::jointVdot(j)), -scale);
    }
  }
}

TEST_F(TasksTest, JointLimitBoxNeverInvertsAndBringsAJointBack) {
  qp::Task task = makeTask("joint_limits", 0, kJointLimitRows);
  const JointLimitParams params{0.002, 4.0, 0.0, 0.0, 1.0};  // no margins: the physical limits
  const double dt = params.lookahead_k * params.control_dt_s;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int c = 0; c < 200; ++c) {
    model::VectorQ q = test::randomConfiguration(robot(), rng);
    model::VectorV v = model::VectorV::Zero();
    for (int j = 0; j < control::kNumJoints; ++j) {
      const model::JointLimits& lim = robot().limits(j);
      // Beyond the range by up to 0.3 rad, and up to three times the speed limit either way.
      if (lim.position_limited) {
        q[7 + j] = unit(rng) > 0 ? lim.q_max_rad + 0.3 * std::abs(unit(rng))
                                 : lim.q_min_rad - 0.3 * std::abs(unit(rng));
      }
      v[6 + j] = 3.0 * lim.qd_max_rad_s * unit(rng);
    }
    updateJointLimitTask(robot(), q, v, params, task);
    for (int j = 0; j < control::kNumJoints; ++j) {
      const model::JointLimits& lim = robot().limits(j);
      const double scale = task.D(j, L::jointVdot(j));
      const double upper = task.f[j] / scale;
      const double lower = -task.f[control::kNumJoints + j] / scale;
      ASSERT_LE(lower, upper) << robot().jointName(j);
      if (!lim.position_limited) continue;
      const double qj = q[7 + j], qdj = v[6 + j];
      // Inside the speed box, whatever the state.
      EXPECT_LE(qdj + upper * dt, lim.qd_max_rad_s + 1e-9) << robot().jointName(j);
      EXPECT_GE(qdj + lower * dt, -lim.qd_max_rad_s - 1e-9) << robot().jointName(j);
      // Brought back: at its bound the prediction is back inside the range, or, where it cannot
      // get there within dt, the bound is the fastest return the speed limit allows.
      const double q_up = qj + qdj * dt + 0.5 * upper * dt * dt;
      const double q_low = qj + qdj * dt + 0.5 * lower * dt * dt;
      if (qj > lim.q_max_rad) {
        EXPECT_TRUE(q_up <= lim.q_max_rad + 1e-9 ||
                    std::abs(qdj + upper * dt + lim.qd_max_rad_s) < 1e-9)
            << robot().jointName(j);
      } else {
        EXPECT_TRUE(q_low >= lim.q_min_rad - 1e-9 ||
                    std::abs(qdj + lower * dt - lim.qd_max_rad_s) < 1e-9)
            << robot().jointName(j);
      }
    }
  }
}

// Integrates the robot-only model for one small step with acceleration vdot and returns the new
// dynamics: used to check that a task's solution produces the commanded acceleration.
void stepWith(const model::VectorQ& q, const model::VectorV& v, const model::VectorV& vdot,
              double dt, model::RobotDynamics& out) {
  model::VectorQ q1 = q;
  const model::VectorV v_mid = v + 0.5 * dt * vdot;
  mj_integratePos(&robot().mj(), q1.data(), v_mid.data(), dt);
  out.update(q1, v + dt * vdot);
}

TEST_F(TasksTest, EndEffectorRowsProduceTheCommandedAcceleration) {
  qp::Task task = makeTask("ee", kPoseRows, 0);
  model::RobotDynamics after(robot());
  const PoseGains gains{1000, 75, 1000, 75};
  for (int c = 0; c < 5; ++c) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = 0.3 * test::randomVelocity(rng);
    dyn.update(q, v);
    PoseReference ref;
    ref.pos_m = dyn.ee_pos_m + Eigen::Vector3d(0.01, -0.02, 0.005);
    ref.R = Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() *
            dyn.ee_R;
    updateEndEffectorTask(dyn, v, ref, gains, Eigen::Matrix<double, 6, 1>::Zero(), task);
    // Any vdot meeting the rows gives the commanded EE acceleration: check by stepping forward.
    const model::VectorV vdot =
        task.A.leftCols<L::kNumVdot>().completeOrthogonalDecomposition().solve(task.b);
    const Eigen::Matrix<double, 6, 1> commanded =
        poseAcceleration(ref, gains, dyn.ee_pos_m, dyn.ee_R, dyn.J_ee * v);
    constexpr double dt = 1e-6;
    stepWith(q, v, vdot, dt, after);
    const model::VectorV v1 = v + dt * vdot;
    const Eigen::Matrix<double, 6, 1> measured = (after.J_ee * v1 - dyn.J_ee * v) / dt;
    EXPECT_LT((measured - commanded).cwiseAbs().maxCoeff(), 1e-3 * std::max(1.0, commanded.norm()))
        << "config " << c;
  }
}

TEST_F(TasksTest, BasePoseRowsProduceTheCommandedAcceleration) {
  qp::Task task = makeTask("base", kPoseRows, 0);
  model::RobotDynamics after(robot());
  const PoseGains gains{400, 100, 400, 100};
  for (int c = 0; c < 5; ++c) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = 0.3 * test::randomVelocity(rng);
    dyn.update(q, v);
    PoseReference ref;
    ref.pos_m = dyn.base_pos_m + Eigen::Vector3d(0.0, 0.01, -0.02);
    ref.R = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix() * dyn.base_R;
    updateBasePoseTask(dyn, v, ref, gains, task);
    model::VectorV vdot = model::VectorV::Zero();
    vdot.head<6>() = task.b;  // J_b = [I 0]: the rows fix the base accelerations directly
    EXPECT_LT((task.A.leftCols<L::kNumVdot>() * vdot - task.b).norm(), 1e-12);
    const Eigen::Matrix<double, 6, 1> commanded =
        poseAcceleration(ref, gains, dyn.base_pos_m, dyn.base_R, dyn.J_base * v);
    constexpr double dt = 1e-6;
    stepWith(q, v, vdot, dt, after);
    const Eigen::Matrix<double, 6, 1> measured =
        (after.J_base * (v + dt * vdot) - dyn.J_base * v) / dt;
    EXPECT_LT((measured - commanded).cwiseAbs().maxCoeff(), 1e-3 * std::max(1.0, commanded.norm()));
  }
}

TEST_F(TasksTest, ContactRowsBringAStanceFootToRestAtTheirRate) {
  // The gain's part of a stance foot's acceleration, measured by stepping the configuration with
  // a vdot that meets the rows (finite differences of J v), is -K v: at the same state, the
  // rows with K = 50/s accelerate each stance foot by -50 v more than those with K = 0.
  model::RobotDynamics after(robot());
  constexpr double kGain = 50.0;
  for (int c = 0; c < 3; ++c) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = 0.3 * test::randomVelocity(rng);
    dyn.update(q, v);
    Contacts contacts;
    contacts.stance = {true, false, true, true};
    std::array<std::array<Eigen::Vector3d, control::kNumFeet>, 2> accel{};
    for (int g = 0; g < 2; ++g) {
      qp::Task task = makeTask("contacts", kContactRows, 0);
      updateContactTask(dyn, v, contacts, g * kGain, task);
      const Eigen::MatrixXd A = task.A.leftCols<L::kNumVdot>();
      const model::VectorV vdot = A.completeOrthogonalDecomposition().solve(task.b);
      constexpr double dt = 1e-6;
      stepWith(q, v, vdot, dt, after);
      for (int f = 0; f < control::kNumFeet; ++f) {
        accel[g][f] = (after.J_foot[f] * (v + dt * vdot) - dyn.J_foot[f] * v) / dt;
      }
      dyn.update(q, v);
    }
    for (int f : {0, 2, 3}) {
      const Eigen::Vector3d v0 = dyn.J_foot[f] * v;
      EXPECT_LT((accel[1][f] - accel[0][f] + kGain * v0).norm(),
                1e-3 * std::max(1.0, kGain * v0.norm()))
          << "config " << c << " foot " << f;
      EXPECT_GT(kGain * v0.norm(), 1.0);  // the test can tell the gain from none
    }
  }
}

TEST_F(TasksTest, ContactRowsAreZeroForSwingFeet) {
  qp::Task task = makeTask("contacts", kContactRows, 0);
  const model::VectorQ q = test::randomConfiguration(robot(), rng);
  const model::VectorV v = test::randomVelocity(rng);
  dyn.update(q, v);
  Contacts contacts;
  contacts.stance = {true, true, false, true};
  updateContactTask(dyn, v, contacts, 0.0, task);
  EXPECT_EQ(task.A.middleRows<3>(6).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(task.b.segment<3>(6).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE((task.A.block<3, 24>(0, 0).isApprox(dyn.J_foot[0])));
  EXPECT_TRUE(task.b.segment<3>(9).isApprox(-dyn.Jdot_v_foot[3]));
  EXPECT_EQ(task.A.rightCols<L::kNumForces>().cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace quadarm::wbc

namespace quadarm::wbc {
namespace {

// World-axis tilts of a base orientation, as the safe set defines them.
Eigen::Vector2d worldTilts(const Eigen::Matrix3d& R) {
  return {std::asin(-R(1, 2)), std::asin(R(0, 2))};
}

TEST(SafeSetTaskTest, TiltRowsPredictTheTiltsOfATrunkThatYawsWhileTilted) {
  // A trunk tilted 0.3 rad about both axes, turning mostly about its own z: the predicted tilt in
  // each row must match the tilt the rotation really reaches T later (finite differences of the
  // rotation R(t) = R exp(w_b t)), and the rows' wdot columns its second derivative.
  model::RobotDynamics dyn(robot());
  model::VectorQ q = robot().standPose();
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  model::VectorV v = model::VectorV::Zero();
  const Eigen::Vector3d w_base(0.1, -0.2, 2.0);
  v.segment<3>(3) = w_base;
  dyn.update(q, v);
  SafeSetParams params;
  params.tilt_center_x_rad = 0.05;
  qp::Task task = makeTask("safe_set", 0, kSafeSetRows);
  updateBaseSafeSetTask(dyn, v, Contacts{}, params, task);
  const double T = params.lookahead_s, k = 2.0 / (T * T);
  const Eigen::Matrix3d R = quat.toRotationMatrix();
  const auto at = [&](double t, const Eigen::Vector3d& wdot) {
    // R(t) for a base angular velocity w + wdot t (body frame), by small steps.
    Eigen::Matrix3d Rt = R;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d w = w_base + wdot * (t * (i + 0.5) / n);
      Rt = Rt * Eigen::AngleAxisd(w.norm() * t / n, w.normalized()).toRotationMatrix();
    }
    return worldTilts(Rt);
  };
  const double h = 1e-4;
  const Eigen::Vector2d theta = worldTilts(R);
  const Eigen::Vector2d rate =
      (at(h, Eigen::Vector3d::Zero()) - at(-h, Eigen::Vector3d::Zero())) / (2 * h);
  const double centre[2] = {params.tilt_center_x_rad, params.tilt_center_y_rad};
  const Eigen::Vector3d wdot(0.5, 1.0, -2.0);
  const Eigen::Vector2d acc =
      (at(h, wdot) + at(-h, wdot) - 2.0 * theta) / (h * h) -
      (at(h, Eigen::Vector3d::Zero()) + at(-h, Eigen::Vector3d::Zero()) - 2.0 * theta) / (h * h);
  VectorY y = VectorY::Zero();
  y.segment<3>(3) = wdot;
  for (int axis = 0; axis < 2; ++axis) {
    // Upper row: D y <= k (max - (theta - centre + rate T)).
    const double predicted = params.tilt_max_rad - task.f[2 + 2 * axis] / k;
    EXPECT_NEAR(predicted, theta[axis] - centre[axis] + rate[axis] * T, 1e-4) << "axis " << axis;
    // The wdot columns give the part of the tilt's acceleration that wdot makes.
    EXPECT_NEAR(task.D.row(2 + 2 * axis).dot(y), acc[axis], 2e-2 * acc.norm()) << "axis " << axis;
  }
  // No yaw band by default: its rows are zero.
  EXPECT_EQ(task.D.middleRows<2>(10).cwiseAbs().sum(), 0.0);
  // The small-tilt rate (w_world's x and y) is far off here: the test can tell them apart.
  const Eigen::Vector3d w_world = R * w_base;
  EXPECT_GT((w_world.head<2>() - rate).norm(), 0.2);
}

TEST(SafeSetTaskTest, HeightAlongTheGroundNormalIsTheSameOnARampAsOnTheFloor) {
  // The standing robot, and the same robot turned rigidly by 20 deg about world y, as it stands
  // on a 20 deg ramp. Measured along the ramp's normal its height above its feet is the one it
  // has on the floor (but for the feet's radius); measured vertically it is not (the ramp's trunk
  // is 1/cos(20 deg) higher above its feet's mean, less the feet's spread along the slope).
  const auto heightRead = [](const model::VectorQ& q, const SafeSetParams& params) {
    model::RobotDynamics dyn(robot());
    dyn.update(q, model::VectorV::Zero());
    Contacts contacts;
    contacts.stance.fill(true);
    qp::Task task = makeTask("safe_set", 0, kSafeSetRows);
    updateBaseSafeSetTask(dyn, model::VectorV::Zero(), contacts, params, task);
    const double T = params.lookahead_s, k = 2.0 / (T * T);
    return std::pair{params.height_max_m - task.f[0] / k, task};
  };
  const model::VectorQ flat = robot().standPose();
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(-0.349, Eigen::Vector3d::UnitY()));
  model::VectorQ ramp = flat;
  ramp.head<3>() = tilt * flat.head<3>();
  const Eigen::Quaterniond base(flat[3], flat[4], flat[5], flat[6]);
  const Eigen::Quaterniond turned = tilt * base;
  ramp.segment<4>(3) << turned.w(), turned.x(), turned.y(), turned.z();
  SafeSetParams along_normal;
  along_normal.height_axis = tilt * Eigen::Vector3d::UnitZ();
  const auto [h_flat, flat_task] = heightRead(flat, SafeSetParams{});
  const auto [h_ramp, ramp_task] = heightRead(ramp, along_normal);
  const auto [h_vertical, vertical_task] = heightRead(ramp, SafeSetParams{});
  // The feet's points are their spheres' lowest in world z (robot_dynamics.h): on the ramp they
  // sit r (1 - cos 20 deg) lower along its normal than the rigidly turned ones.
  const double r = robot().footRadius_m();
  EXPECT_NEAR(h_ramp, h_flat - r * (1.0 - std::cos(0.349)), 1e-9);
  EXPECT_GT(std::abs(h_vertical - h_flat), 0.01);
  // Its rows are the axis on the base's world linear acceleration.
  VectorY y = VectorY::Zero();
  y.head<3>() = along_normal.height_axis;
  EXPECT_NEAR(ramp_task.D.row(0).dot(y), 1.0, 1e-12);
  EXPECT_NEAR(ramp_task.D.row(1).dot(y), -1.0, 1e-12);
}

TEST(SafeSetTaskTest, YawBandRowsBoundTheYawAcrossPlusMinusPi) {
  // A band of +-0.35 rad about a centre of 3.0 rad; the trunk at yaw -3.0 (0.28 rad past +pi from
  // the centre, the short way round) turning at 1 rad/s: the predicted offset is
  // 0.283 + 1.0 T, past the band, so the upper row asks for a negative yaw acceleration
  // (world z of wdot), and a level trunk's row is that world z.
  model::RobotDynamics dyn(robot());
  model::VectorQ q = robot().standPose();
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(-3.0, Eigen::Vector3d::UnitZ()));
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  model::VectorV v = model::VectorV::Zero();
  v[5] = 1.0;
  dyn.update(q, v);
  SafeSetParams params;
  params.yaw_max_rad = 0.35;
  params.yaw_center_rad = 3.0;
  qp::Task task = makeTask("safe_set", 0, kSafeSetRows);
  updateBaseSafeSetTask(dyn, v, Contacts{}, params, task);
  const double T = params.lookahead_s, k = 2.0 / (T * T);
  const double offset = 2.0 * M_PI - 6.0;  // -3 - 3 + 2 pi
  EXPECT_NEAR(task.f[10], k * (0.35 - (offset + 1.0 * T)), 1e-9);
  EXPECT_NEAR(task.f[11], k * (0.35 + (offset + 1.0 * T)), 1e-9);
  EXPECT_LT(task.f[10], 0.0);
  VectorY y = VectorY::Zero();
  y[5] = 1.0;  // base-frame wdot about z: the world z for a level trunk
  EXPECT_NEAR(task.D.row(10).dot(y), 1.0, 1e-9);
  EXPECT_NEAR(task.D.row(11).dot(y), -1.0, 1e-9);
}

TEST(SafeSetTaskTest, RateRowsBoundTheTiltRatesAndTheHeightRate) {
  // The tilted, yawing trunk of the test above, also sinking at 0.3 m/s: the rate rows read the
  // tilts' rates from finite differences of the rotation, and the height's from v; their
  // acceleration columns are the band rows' own. Off by default: zero rows.
  model::RobotDynamics dyn(robot());
  model::VectorQ q = robot().standPose();
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  model::VectorV v = model::VectorV::Zero();
  const Eigen::Vector3d w_base(0.1, -0.2, 2.0);
  v.segment<3>(3) = w_base;
  v[2] = -0.3;
  dyn.update(q, v);
  qp::Task off = makeTask("safe_set", 0, kSafeSetRows);
  updateBaseSafeSetTask(dyn, v, Contacts{}, SafeSetParams{}, off);
  EXPECT_EQ(off.D.middleRows<8>(12).cwiseAbs().sum(), 0.0);
  EXPECT_EQ(off.f.segment<8>(12).cwiseAbs().sum(), 0.0);

  SafeSetParams params;
  params.tilt_rate_max_rad_s = 0.4;
  params.height_rate_max_m_s = 0.25;
  params.yaw_rate_max_rad_s = 0.5;
  qp::Task task = makeTask("safe_set", 0, kSafeSetRows);
  updateBaseSafeSetTask(dyn, v, Contacts{}, params, task);
  const Eigen::Matrix3d R = quat.toRotationMatrix();
  const double h = 1e-6;
  const Eigen::Vector3d w_world = R * w_base;
  const auto turned = [&](double t) {
    return worldTilts(Eigen::AngleAxisd(w_world.norm() * t, w_world.normalized()) * R);
  };
  const Eigen::Vector2d rate = (turned(h) - turned(-h)) / (2 * h);
  const double Tr = params.rate_lookahead_s;
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_NEAR(task.f[12 + 2 * axis], (0.4 - rate[axis]) / Tr, 1e-5) << "axis " << axis;
    EXPECT_NEAR(task.f[13 + 2 * axis], (0.4 + rate[axis]) / Tr, 1e-5) << "axis " << axis;
    EXPECT_TRUE(task.D.row(12 + 2 * axis).isApprox(task.D.row(2 + 2 * axis), 1e-12));
    EXPECT_TRUE(task.D.row(13 + 2 * axis).isApprox(-task.D.row(2 + 2 * axis), 1e-12));
  }
  // Sinking at 0.3 m/s, past the 0.25 allowed: the height may accelerate upward by up to
  // 0.55 / Tr, and must by at least 0.05 / Tr.
  EXPECT_NEAR(task.f[16], (0.25 + 0.3) / Tr, 1e-12);
  EXPECT_NEAR(task.f[17], (0.25 - 0.3) / Tr, 1e-12);
  EXPECT_LT(task.f[17], 0.0);
  // The yaw's rate: the world z of the trunk's rate (finite differences of its heading), and the
  // world z of wdot.
  const auto heading = [&](double t) {
    const Eigen::Matrix3d Rt = Eigen::AngleAxisd(w_world.norm() * t, w_world.normalized()) * R;
    return std::atan2(Rt(1, 0), Rt(0, 0));
  };
  const double yaw_rate = (heading(h) - heading(-h)) / (2 * h);
  // A tilted trunk's heading rate differs from the world z of its rate by a fraction of the tilt
  // (the rows read the latter): within 10 % here.
  EXPECT_NEAR(task.f[18] * Tr, 0.5 - yaw_rate, 0.1 * std::abs(yaw_rate));
  EXPECT_NEAR(task.f[19] * Tr, 0.5 + yaw_rate, 0.1 * std::abs(yaw_rate));
  EXPECT_GT(std::abs(yaw_rate), 1.0);  // turning fast enough for 10 % of it to tell rows apart
  VectorY y = VectorY::Zero();
  y.segment<3>(3) = R.transpose() * Eigen::Vector3d::UnitZ();  // wdot about world z
  EXPECT_NEAR(task.D.row(18).dot(y), 1.0, 1e-12);
  EXPECT_NEAR(task.D.row(19).dot(y), -1.0, 1e-12);
}

TEST(SafeSetTaskTest, CapturePointRowsBoundItsPredictionAlongTheHeadingAxes) {
  // Two diagonal stance feet, the trunk moving at 0.9 m/s and turning, the arm moving. For an
  // acceleration vdot, each row's room (T / omega)(f - D y) must be the bound less the capture
  // point's prediction u.(xi + T xid - centre) along its heading axis, with xi = c + cd / omega
  // and xid = cd + cdd / omega, cdd from finite differences of the CoM velocity over a step of
  // vdot (mj_integratePos).
  model::RobotDynamics dyn(robot());
  const model::VectorQ q = model::withUnitQuaternion(robot().standPose());
  model::VectorV v = model::VectorV::Zero();
  v.head<6>() << 0.9, -0.4, 0.05, 0.1, 0.2, 0.5;
  for (int i = 0; i < control::kNumArmJoints; ++i)
    v[6 + control::kFirstArmJoint + i] = 0.3 - 0.1 * i;
  dyn.update(q, v);
  Contacts contacts;
  contacts.stance = {true, true, false, true};  // FL, FR, HR: their centre is not the CoM's
  SafeSetParams params;
  qp::Task off = makeTask("safe_set", 0, kSafeSetRows);
  updateBaseSafeSetTask(dyn, v, contacts, params, off);
  EXPECT_EQ(off.D.bottomRows<4>().cwiseAbs().sum(), 0.0);  // off by default
  EXPECT_EQ(off.f.tail<4>().cwiseAbs().sum(), 0.0);

  params.capture_omega_1_s = 4.67;
  params.capture_max_m = {0.4, 0.35};
  params.capture_yaw_rad = 0.6;
  qp::Task task = makeTask("safe_set", 0, kSafeSetRows);
  updateBaseSafeSetTask(dyn, v, contacts, params, task);
  model::VectorV vdot = model::VectorV::Zero();
  vdot.head<6>() << -3.0, 1.0, 0.5, 2.0, -1.0, 0.7;
  for (int i = 6; i < vdot.size(); ++i) vdot[i] = 0.2 * std::sin(1.3 * i);
  const double dt = 1e-6;
  model::RobotDynamics next(robot());
  stepWith(q, v, vdot, dt, next);
  const Eigen::Vector2d cdd = (next.com_vel_m_s - dyn.com_vel_m_s).head<2>() / dt;
  const double w = params.capture_omega_1_s, T = params.lookahead_s;
  const Eigen::Vector2d centre =
      (dyn.foot_pos_m[0] + dyn.foot_pos_m[1] + dyn.foot_pos_m[3]).head<2>() / 3.0;
  const Eigen::Vector2d cd = dyn.com_vel_m_s.head<2>();
  const Eigen::Vector2d predicted = dyn.com_pos_m.head<2>() + cd / w - centre + T * (cd + cdd / w);
  VectorY y = VectorY::Zero();
  y.head<L::kNumVdot>() = vdot;
  const Eigen::Vector2d axes[2] = {{std::cos(0.6), std::sin(0.6)}, {-std::sin(0.6), std::cos(0.6)}};
  for (int i = 0; i < 2; ++i) {
    const double along = axes[i].dot(predicted);
    EXPECT_NEAR((T / w) * (task.f[20 + 2 * i] - task.D.row(20 + 2 * i).dot(y)),
                params.capture_max_m[i] - along, 1e-5)
        << "axis " << i;
    EXPECT_NEAR((T / w) * (task.f[21 + 2 * i] - task.D.row(21 + 2 * i).dot(y)),
                params.capture_max_m[i] + along, 1e-5)
        << "axis " << i;
  }
  // Moving at about 0.5 m/s along the heading, the capture point's prediction at constant
  // velocity is well ahead of the feet's centre: with the bound at 0.1 m the row's room at
  // y = 0 is negative, and the row needs a deceleration along the heading.
  EXPECT_GT(axes[0].dot(predicted - T * cdd / w), 0.12);
  params.capture_max_m = {0.1, 0.35};
  updateBaseSafeSetTask(dyn, v, contacts, params, task);
  EXPECT_LT(task.f[20], 0.0);
  EXPECT_GT(task.f[21], 0.0);
}

TEST(SafeSetTaskTest, SupportPolygonRowsNeedFourStanceFeetAndComOverSupport) {
  model::RobotDynamics dyn(robot());
  dyn.update(model::withUnitQuaternion(robot().standPose()), model::VectorV::Zero());
  Contacts contacts;
  contacts.stance.fill(true);
  SafeSetParams params;
  qp::Task task = makeTask("safe_set", 0, kSafeSetRows);
  updateBaseSafeSetTask(dyn, model::VectorV::Zero(), contacts, params, task);
  EXPECT_GT(task.D.middleRows<4>(6).cwiseAbs().sum(), 0.0);
  EXPECT_TRUE(std::isfinite(baseSafeSetRoom(dyn, contacts, params).pos[0]));
  params.com_over_support = false;  // the trot while it steps: a four-foot overlap
  params.capture_omega_1_s = 4.67;
  params.capture_max_m = {0.4, 0.35};
  updateBaseSafeSetTask(dyn, model::VectorV::Zero(), contacts, params, task);
  EXPECT_EQ(task.D.middleRows<4>(6).cwiseAbs().sum(), 0.0);
  EXPECT_EQ(task.f.segment<4>(6).cwiseAbs().sum(), 0.0);
  EXPECT_GT(task.D.bottomRows<4>().cwiseAbs().sum(), 0.0);  // the capture point's rows hold
  EXPECT_FALSE(std::isfinite(baseSafeSetRoom(dyn, contacts, params).pos[0]));
  // Three stance feet: no CoM rows, even with com_over_support.
  params.com_over_support = true;
  contacts.stance[2] = false;
  updateBaseSafeSetTask(dyn, model::VectorV::Zero(), contacts, params, task);
  EXPECT_EQ(task.D.middleRows<4>(6).cwiseAbs().sum(), 0.0);
  // No stance foot: no capture point's rows either.
  contacts.stance.fill(false);
  updateBaseSafeSetTask(dyn, model::VectorV::Zero(), contacts, params, task);
  EXPECT_EQ(task.D.bottomRows<4>().cwiseAbs().sum(), 0.0);
}

TEST(SafeSetTaskTest, TheRoomAlongEachBaseCoordinateIsWhereItsBandsAreMet) {
  // The room the safe set leaves along each of the base's coordinates, checked through the safe
  // set's own look-ahead rows: a base velocity of room / T along that coordinate (joints still)
  // makes the tightest of its band rows exactly 0, and none negative. A trunk rolled, pitched and
  // yawed, high, its CoM offset, and a yaw band.
  model::RobotDynamics dyn(robot());
  model::VectorQ q = robot().standPose();
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.10, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitY()));
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  dyn.update(q, model::VectorV::Zero());
  Contacts contacts;
  contacts.stance.fill(true);
  SafeSetParams params;
  params.yaw_max_rad = 0.35;
  params.yaw_center_rad = 0.05;
  params.com_margin_m = 0.05;
  const SafeSetRoom room = baseSafeSetRoom(dyn, contacts, params);
  const double T = params.lookahead_s;
  // The rows each coordinate moves: height for linear z, tilt and yaw for angular, the CoM rows
  // for linear x and y (for the CoM moving with the whole robot the Adot v term vanishes).
  const auto rowsOf = [](int i) -> std::pair<int, int> {
    if (i < 2) return {6, 4};
    if (i == 2) return {0, 2};
    if (i < 5) return {2, 4};
    return {10, 2};
  };
  int finite = 0;
  for (int i = 0; i < 6; ++i) {
    for (const double side : {-1.0, 1.0}) {
      const double r = side > 0 ? room.pos[i] : room.neg[i];
      if (!std::isfinite(r)) continue;
      ++finite;
      EXPECT_GT(r, 0.0) << "coordinate " << i;
      model::VectorV v = model::VectorV::Zero();
      v[i] = side * r / T;
      dyn.update(q, v);
      qp::Task task = makeTask("safe_set", 0, kSafeSetRows);
      updateBaseSafeSetTask(dyn, v, contacts, params, task);
      const auto [first, count] = rowsOf(i);
      const double k = 2.0 / (T * T);
      const double tightest = task.f.segment(first, count).minCoeff() / k;
      EXPECT_NEAR(tightest, 0.0, 1e-9) << "coordinate " << i << " side " << side;
    }
  }
  EXPECT_EQ(finite, 12);  // four stance feet and a yaw band: every coordinate is bounded
  // Beyond a band there is no room toward it.
  params.height_max_m = 0.30;
  dyn.update(q, model::VectorV::Zero());
  EXPECT_EQ(baseSafeSetRoom(dyn, contacts, params).pos[2], 0.0);
}

TEST(SelfCollisionTaskTest, RowsGiveEachGuardsGapAndItsRateFromTheJointsAlone) {
  // Random configurations whose arm brings a guard near the body box, moving with random base and
  // joint velocities. Oracle: the guard's gap to the box from MuJoCo's kinematics at q, and its
  // rate from finite differences along q(t) = q + v t (mj_integratePos): the box moves with the
  // trunk, so the rows' base columns are zero and the joints' columns alone give the rate.
  const mjModel& m = robot().mj();
  model::MjDataPtr d = model::makeData(&m);
  model::RobotDynamics dyn(robot());
  const SelfCollisionParams params = armSelfCollisionParams(robot());
  const double T = params.lookahead_s, k = 2.0 / (T * T), scale = 1.0 / (k * params.margin_m);
  const auto gapAt = [&](const model::VectorQ& q, int i) {
    mju_copy(d->qpos, q.data(), control::kNq);
    mj_kinematics(&m, d.get());
    const ArmPointGuard& g = params.points[i];
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> body_R(d->xmat +
                                                                                9 * g.body);
    const Eigen::Vector3d p_world = Eigen::Vector3d(d->xpos + 3 * g.body) + body_R * g.local_m;
    const int trunk = robot().trunkBody();
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> base_R(d->xmat +
                                                                                9 * trunk);
    const Eigen::Vector3d p = base_R.transpose() * (p_world - Eigen::Vector3d(d->xpos + 3 * trunk));
    const Eigen::Vector3d c = p.cwiseMax(params.box_min_m).cwiseMin(params.box_max_m);
    return (p - c).norm() - g.radius_m;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> j2(0.9, 5.4), j3(0.4, 5.9), any(-3.0, 3.0);
  int checked = 0, far = 0;
  qp::Task task = makeTask("self_collision", 0, kSelfCollisionRows);
  for (int c = 0; c < 4000 && checked < 30; ++c) {
    model::VectorQ q = test::randomConfiguration(robot(), rng);
    const int arm = 7 + control::kFirstArmJoint;
    q[arm] = any(rng);
    q[arm + 1] = j2(rng);
    q[arm + 2] = j3(rng);
    const model::VectorV v = test::randomVelocity(rng);
    dyn.update(q, v);
    updateSelfCollisionTask(dyn, v, params, task);
    for (int i = 0; i < kSelfCollisionRows; ++i) {
      const double gap = gapAt(q, i);
      if (gap > params.activation_m) {  // far away: no row
        ++far;
        EXPECT_EQ(task.D.row(i).cwiseAbs().sum(), 0.0);
        continue;
      }
      if (gap < 0.0) continue;  // inside the box: the random arm passes through the trunk
      ++checked;
      const double h = 1e-6;
      model::VectorQ q_plus = q, q_minus = q;
      mj_integratePos(&m, q_plus.data(), v.data(), h);
      mj_integratePos(&m, q_minus.data(), v.data(), -h);
      const double rate = (gapAt(q_plus, i) - gapAt(q_minus, i)) / (2.0 * h);
      const Eigen::Matrix<double, 1, L::kNumVdot> row = -task.D.row(i).head<L::kNumVdot>() / scale;
      EXPECT_EQ(row.head<L::kBaseDofs>().cwiseAbs().sum(), 0.0);
      EXPECT_NEAR(row.dot(v), rate, 1e-6 * (1.0 + std::abs(rate))) << "guard " << i;
      // f = (gap + rate T - margin) / margin.
      EXPECT_NEAR(task.f[i] * params.margin_m, gap + rate * T - params.margin_m, 1e-6)
          << "guard " << i;
    }
  }
  EXPECT_GE(checked, 30);
  EXPECT_GT(far, 30);
}

}  // namespace
}  // namespace quadarm::wbc
