// Oracle tests for RobotDynamics: every quantity against something computed another way:
// Jacobians against finite differences of positions along the configuration manifold,
// "Jdot v" terms and Adot_G v against finite differences in time, A_G v against momentum summed
// body by body and MuJoCo's subtree momentum, M and h against MuJoCo's forward dynamics and the
// kinetic energy summed body by body.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "alloc_counter.h"
#include "quadarm/model/robot_dynamics.h"
#include "test_configurations.h"

namespace quadarm::model {
namespace {

constexpr int kConfigurations = 20;
constexpr double kStep = 1e-6;         // finite-difference step (rad, m, s)
constexpr double kFdTolerance = 1e-5;  // relative to the quantity's scale

const RobotModel& robot() {
  static const RobotModel model(std::string(QUADARM_MODELS_DIR) + "/quadarm.xml");
  return model;
}

VectorQ integrate(const VectorQ& q, const VectorV& v, double dt) {
  VectorQ out = q;
  mj_integratePos(&robot().mj(), out.data(), v.data(), dt);
  return out;
}

// Rotation vector of R_plus R_minus^T (world frame), for angular finite differences.
Eigen::Vector3d rotationDelta(const Eigen::Matrix3d& plus, const Eigen::Matrix3d& minus) {
  const Eigen::AngleAxisd aa(plus * minus.transpose());
  return aa.angle() * aa.axis();
}

// The contact point is where the foot sphere touches the ground: a different material point of the
// calf at every configuration. Its Jacobian is that of the material point at the contact point
// now, so the oracle follows the body-fixed point (offset fixed in the calf's frame).
struct BodyPoint {
  int body;
  Eigen::Vector3d offset_local;
};

BodyPoint contactMaterialPoint(const RobotDynamics& dyn, int foot) {
  const mjModel& m = robot().mj();
  const int body = m.site_bodyid[robot().footSite(foot)];
  const mjData& d = dyn.mjdata();
  const Eigen::Matrix3d R =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.xmat + 9 * body);
  return {body, R.transpose() * (dyn.foot_pos_m[foot] - Eigen::Vector3d(d.xpos + 3 * body))};
}

Eigen::Vector3d worldPosition(const RobotDynamics& dyn, const BodyPoint& p) {
  const mjData& d = dyn.mjdata();
  const Eigen::Matrix3d R =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.xmat + 9 * p.body);
  return Eigen::Vector3d(d.xpos + 3 * p.body) + R * p.offset_local;
}

// Linear Jacobian of a body-fixed point, from MuJoCo's mj_jac at that point.
Matrix3xV pointJacobian(const RobotDynamics& dyn, const BodyPoint& p) {
  Eigen::Matrix<double, 3, kNv, Eigen::RowMajor> jac;
  const Eigen::Vector3d x = worldPosition(dyn, p);
  mj_jac(&robot().mj(), &dyn.mjdata(), jac.data(), nullptr, x.data(), p.body);
  return jac;
}

double scale(const Eigen::MatrixXd& x) {
  return std::max(1.0, x.cwiseAbs().maxCoeff());
}

class RobotDynamicsTest : public ::testing::Test {
 protected:
  RobotDynamics dyn{robot()};
  RobotDynamics plus{robot()};
  RobotDynamics minus{robot()};
  std::mt19937 rng{42};
};

TEST_F(RobotDynamicsTest, JacobiansMatchFiniteDifferencesOfPositions) {
  for (int c = 0; c < kConfigurations; ++c) {
    const VectorQ q = test::randomConfiguration(robot(), rng);
    dyn.update(q, VectorV::Zero());
    Matrix6xV fd_ee, fd_base;
    std::array<Matrix3xV, kNumFeet> fd_foot;
    std::array<BodyPoint, kNumFeet> contact;
    for (int f = 0; f < kNumFeet; ++f) contact[f] = contactMaterialPoint(dyn, f);
    for (int k = 0; k < kNv; ++k) {
      const VectorV e = VectorV::Unit(k);
      plus.update(integrate(q, e, kStep), VectorV::Zero());
      minus.update(integrate(q, e, -kStep), VectorV::Zero());
      fd_ee.col(k) << (plus.ee_pos_m - minus.ee_pos_m) / (2 * kStep),
          rotationDelta(plus.ee_R, minus.ee_R) / (2 * kStep);
      fd_base.col(k) << (plus.base_pos_m - minus.base_pos_m) / (2 * kStep),
          rotationDelta(plus.base_R, minus.base_R) / (2 * kStep);
      for (int f = 0; f < kNumFeet; ++f) {
        fd_foot[f].col(k) =
            (worldPosition(plus, contact[f]) - worldPosition(minus, contact[f])) / (2 * kStep);
      }
    }
    EXPECT_LT((dyn.J_ee - fd_ee).cwiseAbs().maxCoeff(), kFdTolerance * scale(fd_ee))
        << "config " << c;
    EXPECT_LT((dyn.J_base - fd_base).cwiseAbs().maxCoeff(), kFdTolerance * scale(fd_base));
    for (int f = 0; f < kNumFeet; ++f) {
      EXPECT_LT((dyn.J_foot[f] - fd_foot[f]).cwiseAbs().maxCoeff(),
                kFdTolerance * scale(fd_foot[f]))
          << "foot " << kFootNames[f] << " config " << c;
    }
  }
}

TEST_F(RobotDynamicsTest, JdotVMatchesFiniteDifferenceOfJacobianTimesV) {
  constexpr double dt = 1e-6;
  for (int c = 0; c < kConfigurations; ++c) {
    const VectorQ q = test::randomConfiguration(robot(), rng);
    const VectorV v = test::randomVelocity(rng);
    dyn.update(q, v);
    plus.update(integrate(q, v, dt), v);
    minus.update(integrate(q, v, -dt), v);
    const Vector6d fd_ee = (plus.J_ee * v - minus.J_ee * v) / (2 * dt);
    EXPECT_LT((dyn.Jdot_v_ee - fd_ee).cwiseAbs().maxCoeff(), kFdTolerance * scale(fd_ee))
        << "config " << c;
    for (int f = 0; f < kNumFeet; ++f) {
      const BodyPoint contact = contactMaterialPoint(dyn, f);
      const Eigen::Vector3d fd =
          (pointJacobian(plus, contact) * v - pointJacobian(minus, contact) * v) / (2 * dt);
      EXPECT_LT((dyn.Jdot_v_foot[f] - fd).cwiseAbs().maxCoeff(), kFdTolerance * scale(fd))
          << "foot " << kFootNames[f] << " config " << c;
    }
    const Vector6d fd_momentum = (plus.A_G * v - minus.A_G * v) / (2 * dt);
    EXPECT_LT((dyn.Adot_G_v - fd_momentum).cwiseAbs().maxCoeff(), kFdTolerance * scale(fd_momentum))
        << "config " << c;
  }
}

TEST_F(RobotDynamicsTest, CentroidalMomentumMatchesBodyByBodySum) {
  const mjModel& m = robot().mj();
  MjDataPtr d = makeData(&m);
  for (int c = 0; c < kConfigurations; ++c) {
    const VectorQ q = test::randomConfiguration(robot(), rng);
    const VectorV v = test::randomVelocity(rng);
    dyn.update(q, v);
    mju_copy(d->qpos, q.data(), kNq);
    mju_copy(d->qvel, v.data(), kNv);
    mj_forward(&m, d.get());
    mj_subtreeVel(&m, d.get());

    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    for (int b = 1; b < m.nbody; ++b) {
      mass += m.body_mass[b];
      com += m.body_mass[b] * Eigen::Vector3d(d->xipos + 3 * b);
    }
    com /= mass;
    Eigen::Vector3d linear = Eigen::Vector3d::Zero(), angular = Eigen::Vector3d::Zero();
    for (int b = 1; b < m.nbody; ++b) {
      mjtNum vel[6];  // [angular; linear] at the body's CoM, world axes
      mj_objectVelocity(&m, d.get(), mjOBJ_BODY, b, vel, 0);
      const Eigen::Vector3d w(vel), vc(vel + 3);
      const Eigen::Matrix3d R =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->ximat + 9 * b);
      const Eigen::Matrix3d I =
          R * Eigen::Vector3d(m.body_inertia + 3 * b).asDiagonal() * R.transpose();
      linear += m.body_mass[b] * vc;
      angular += (Eigen::Vector3d(d->xipos + 3 * b) - com).cross(m.body_mass[b] * vc) + I * w;
    }
    const Vector6d hG = dyn.A_G * v;
    EXPECT_NEAR(dyn.mass_kg, mass, 1e-12);
    EXPECT_LT((dyn.com_pos_m - com).norm(), 1e-12);
    EXPECT_LT((hG.head<3>() - linear).norm(), 1e-9 * std::max(1.0, linear.norm()));
    EXPECT_LT((hG.tail<3>() - angular).norm(), 1e-9 * std::max(1.0, angular.norm()));
    // MuJoCo's own subtree quantities for the trunk's subtree (the whole robot).
    const int trunk = robot().trunkBody();
    EXPECT_LT((dyn.com_vel_m_s - Eigen::Vector3d(d->subtree_linvel + 3 * trunk)).norm(), 1e-9);
    EXPECT_LT((hG.tail<3>() - Eigen::Vector3d(d->subtree_angmom + 3 * trunk)).norm(),
              1e-9 * std::max(1.0, angular.norm()));
  }
}

TEST_F(RobotDynamicsTest, MassMatrixAndBiasSatisfyMujocoForwardDynamics) {
  const mjModel& m = robot().mj();
  MjDataPtr d = makeData(&m);
  for (int c = 0; c < kConfigurations; ++c) {
    const VectorQ q = test::randomConfiguration(robot(), rng);
    const VectorV v = test::randomVelocity(rng);
    dyn.update(q, v);
    mju_copy(d->qpos, q.data(), kNq);
    mju_copy(d->qvel, v.data(), kNv);
    mju_zero(d->ctrl, m.nu);
    mj_forward(&m, d.get());  // zero torque, no contacts in the robot-only model
    ASSERT_EQ(d->ncon, 0);
    const VectorV qacc = Eigen::Map<const VectorV>(d->qacc);
    const VectorV residual = dyn.M * qacc + dyn.h;
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-8 * std::max(1.0, dyn.h.cwiseAbs().maxCoeff()))
        << "config " << c;
    EXPECT_LT((dyn.M - dyn.M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_F(RobotDynamicsTest, KineticEnergyMatchesBodyByBodySum) {
  const mjModel& m = robot().mj();
  MjDataPtr d = makeData(&m);
  for (int c = 0; c < kConfigurations; ++c) {
    const VectorQ q = test::randomConfiguration(robot(), rng);
    const VectorV v = test::randomVelocity(rng);
    dyn.update(q, v);
    mju_copy(d->qpos, q.data(), kNq);
    mju_copy(d->qvel, v.data(), kNv);
    mj_forward(&m, d.get());
    double energy = 0.0;
    for (int b = 1; b < m.nbody; ++b) {
      mjtNum vel[6];  // [angular; linear], local (inertial-frame) axes
      mj_objectVelocity(&m, d.get(), mjOBJ_BODY, b, vel, 1);
      const Eigen::Vector3d w(vel), vc(vel + 3);
      energy += 0.5 * m.body_mass[b] * vc.squaredNorm() +
                0.5 * w.dot(Eigen::Vector3d(m.body_inertia + 3 * b).cwiseProduct(w));
    }
    // Rotor inertia (armature) is a per-joint term of M with no body of its own.
    for (int i = 0; i < kNv; ++i) energy += 0.5 * m.dof_armature[i] * v[i] * v[i];
    EXPECT_NEAR(0.5 * v.dot(dyn.M * v), energy, 1e-9 * std::max(1.0, energy)) << "config " << c;
  }
}

TEST_F(RobotDynamicsTest, UpdateAllocatesNothing) {
  const VectorQ q = test::randomConfiguration(robot(), rng);
  const VectorV v = test::randomVelocity(rng);
  dyn.update(q, v);
  test::AllocationScope scope;
  for (int i = 0; i < 10; ++i) dyn.update(q, v);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace quadarm::model
