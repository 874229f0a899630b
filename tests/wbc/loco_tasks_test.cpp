// The trot's swing-foot rows against the foot's acceleration found by finite differences of its
// material point's position along a motion integrated by MuJoCo (mj_integratePos): the paper's rows
// (22), and the rows of a swing that tracks relative to the trunk's planned motion.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include <mujoco/mujoco.h>

#include "../model/test_configurations.h"
#include "quadarm/wbc/loco_tasks.h"

namespace quadarm::wbc {
namespace {

using L = VarLayout;
using Vector6d = Eigen::Matrix<double, 6, 1>;

const model::RobotModel& robot() {
  static const model::RobotModel model(std::string(QUADARM_MODELS_DIR) + "/quadarm.xml");
  return model;
}

// The foot's world acceleration at (q, v) while the joints and the base accelerate at vdot: the
// second difference of the position of the foot's material point at the contact (fixed in its
// body at t = 0; the contact site itself stays under the foot as it rolls) along
// q(t) = q (+) (v t + vdot t^2 / 2), whose velocity is v and whose acceleration is vdot at t = 0.
Eigen::Vector3d footAccelerationByFiniteDifference(const model::VectorQ& q, const model::VectorV& v,
                                                   const model::VectorV& vdot, int foot) {
  const double h = 1e-4;
  const mjModel& m = robot().mj();
  const int body = m.site_bodyid[robot().footSite(foot)];
  model::RobotDynamics dyn(robot());
  auto bodyPose = [&](Eigen::Vector3d& pos, Eigen::Matrix3d& R) {
    const mjData& d = dyn.mjdata();
    pos = Eigen::Vector3d(d.xpos + 3 * body);
    R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.xmat + 9 * body);
  };
  dyn.update(q, v);
  Eigen::Vector3d pos;
  Eigen::Matrix3d R;
  bodyPose(pos, R);
  const Eigen::Vector3d local = R.transpose() * (dyn.foot_pos_m[foot] - pos);
  auto pointAt = [&](double t) {
    model::VectorQ qt = q;
    const model::VectorV step = v * t + 0.5 * vdot * t * t;
    mj_integratePos(&m, qt.data(), step.data(), 1.0);
    dyn.update(qt, v);
    bodyPose(pos, R);
    return Eigen::Vector3d(pos + R * local);
  };
  return (pointAt(h) - 2.0 * pointAt(0.0) + pointAt(-h)) / (h * h);
}

class SwingFootTaskTest : public ::testing::Test {
 protected:
  SwingFootTaskTest() {
    contacts.stance = {false, true, true, false};  // FL and HR swing: a trot's diagonal pair
    for (int f = 0; f < control::kNumFeet; ++f) {
      refs[f].pos_m = Eigen::Vector3d(0.1 * f, -0.05, 0.1);
      refs[f].vel_m_s = Eigen::Vector3d(0.3, 0.1, -0.2);
      refs[f].acc_m_s2 = Eigen::Vector3d(2.0, -1.0, 5.0);
    }
  }
  // The swing foot's commanded acceleration (22): the rows ask A y - b = foot acc - this.
  Eigen::Vector3d commanded(const model::RobotDynamics& dyn, const model::VectorV& v, int f) const {
    return refs[f].acc_m_s2 + gains.kd * (refs[f].vel_m_s - dyn.J_foot[f] * v) +
           gains.kp * (refs[f].pos_m - dyn.foot_pos_m[f]);
  }

  Contacts contacts;
  std::array<PointReference, control::kNumFeet> refs{};
  PointGains gains;
  std::mt19937 rng{11};
};

TEST_F(SwingFootTaskTest, PaperRowsGiveTheFootsAccelerationError) {
  model::RobotDynamics dyn(robot());
  qp::Task task = makeTask("swing_feet", kSwingFootRows, 0);
  for (int c = 0; c < 5; ++c) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = test::randomVelocity(rng);
    const model::VectorV vdot = 5.0 * test::randomVelocity(rng);
    dyn.update(q, v);
    updateSwingFootTask(dyn, v, contacts, refs, gains, task);
    VectorY y = VectorY::Zero();
    L::vdot(y) = vdot;
    for (int f = 0; f < control::kNumFeet; ++f) {
      const Eigen::Vector3d residual = task.A.middleRows<3>(3 * f) * y - task.b.segment<3>(3 * f);
      if (contacts.stance[f]) {
        EXPECT_EQ(task.A.middleRows<3>(3 * f).norm(), 0.0);  // the contact level's foot
        EXPECT_EQ(task.b.segment<3>(3 * f).norm(), 0.0);
        continue;
      }
      const Eigen::Vector3d expected =
          footAccelerationByFiniteDifference(q, v, vdot, f) - commanded(dyn, v, f);
      EXPECT_LT((residual - expected).norm(), 1e-3 * (1.0 + expected.norm())) << "foot " << f;
    }
  }
}

TEST_F(SwingFootTaskTest, TrunkRelativeRowsTakeThePlannedBaseAccelerationAsKnown) {
  model::RobotDynamics dyn(robot());
  qp::Task full = makeTask("swing_feet", kSwingFootRows, 0);
  qp::Task relative = makeTask("swing_feet", kSwingFootRows, 0);
  const std::array<bool, control::kNumFeet> trunk_relative{true, false, false, false};
  for (int c = 0; c < 5; ++c) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = test::randomVelocity(rng);
    const model::VectorV vdot = 5.0 * test::randomVelocity(rng);
    const Vector6d planned = 5.0 * test::randomVelocity(rng).head<6>();
    dyn.update(q, v);
    updateSwingFootTask(dyn, v, contacts, refs, gains, full);
    updateSwingFootTask(dyn, v, contacts, refs, gains, trunk_relative, planned, relative);
    // FL's rows: no base columns, so no base acceleration the solve picks can move its foot...
    const double base_columns = relative.A.block<3, L::kBaseDofs>(0, 0).norm();
    EXPECT_EQ(base_columns, 0.0);
    // ... and they hold the foot's acceleration error when the base accelerates as planned,
    // whatever base acceleration y itself carries.
    model::VectorV as_planned = vdot;
    as_planned.head<6>() = planned;
    VectorY y = VectorY::Zero();
    L::vdot(y) = vdot;
    const Eigen::Vector3d residual = relative.A.topRows<3>() * y - relative.b.head<3>();
    const Eigen::Vector3d expected =
        footAccelerationByFiniteDifference(q, v, as_planned, 0) - commanded(dyn, v, 0);
    EXPECT_LT((residual - expected).norm(), 1e-3 * (1.0 + expected.norm()));
    // HR, not marked, keeps the paper's rows; the stance feet's rows stay empty.
    EXPECT_EQ((relative.A.bottomRows<9>() - full.A.bottomRows<9>()).norm(), 0.0);
    EXPECT_EQ((relative.b.tail<9>() - full.b.tail<9>()).norm(), 0.0);
  }
}

}  // namespace
}  // namespace quadarm::wbc
