// The arm's holding torques and their rates (wbc/arm_holding_torque.h) against MuJoCo: the
// torques against its gravity forces at rest, the load's share against the transposed Jacobian
// of its point, and the rates against central finite differences of the torques along each of
// the governor's coordinates (the trunk's translation and rotation in v's coordinates, the arm's
// joints), with the load carried by the hand.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include <Eigen/Geometry>

#include "../model/test_configurations.h"
#include "quadarm/wbc/arm_holding_torque.h"
#include "quadarm/wbc/var_layout.h"

namespace quadarm::wbc {
namespace {

constexpr int kArmV = VarLayout::jointVdot(control::kFirstArmJoint);  // first arm row of v

const model::RobotModel& robot() {
  static const model::RobotModel model(std::string(QUADARM_MODELS_DIR) + "/quadarm.xml");
  return model;
}

int handBody() {
  return mj_name2id(&robot().mj(), mjOBJ_BODY, "arm_hand");
}

// A load fixed to the hand, offset from its frame (hand frame, m).
Eigen::Vector3d loadPoint(const model::RobotDynamics& dyn, const Eigen::Vector3d& offset_m) {
  const mjData& d = dyn.mjdata();
  const int hand = handBody();
  const Eigen::Vector3d pos(d.xpos + 3 * hand);
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R(d.xmat + 9 * hand);
  return pos + R * offset_m;
}

TEST(ArmHoldingTorqueTest, TorquesAreMujocosGravityForcesAtRestPlusTheLoadsJacobianShare) {
  std::mt19937 rng(3);
  const ArmHoldingTorqueModel holding(robot());
  model::RobotDynamics dyn(robot());
  const Eigen::Vector3d offset(0.02, -0.03, -0.05);
  const Eigen::Vector3d g(0.0, 0.0, robot().mj().opt.gravity[2]);
  for (int trial = 0; trial < 20; ++trial) {
    dyn.update(test::randomConfiguration(robot(), rng), model::VectorV::Zero());
    ArmHoldingTorque bare, loaded;
    holding.compute(dyn, 0.0, Eigen::Vector3d::Zero(), bare);
    // At rest MuJoCo's bias force is gravity's alone: the torque that holds the arm.
    const Eigen::Matrix<double, 6, 1> mujoco = dyn.h.segment<6>(kArmV);
    EXPECT_LT((bare.tau_Nm - mujoco).norm(), 1e-9 * (1.0 + mujoco.norm())) << "trial " << trial;
    const Eigen::Vector3d point = loadPoint(dyn, offset);
    holding.compute(dyn, 2.0, point, loaded);
    Eigen::Matrix<double, 3, model::kNv, Eigen::RowMajor> jacp;
    mj_jac(&robot().mj(), &dyn.mjdata(), jacp.data(), nullptr, point.data(), handBody());
    const Eigen::Matrix<double, 6, 1> load_share =
        -jacp.middleCols<6>(kArmV).transpose() * (2.0 * g);
    EXPECT_LT((loaded.tau_Nm - bare.tau_Nm - load_share).norm(), 1e-9 * (1.0 + load_share.norm()))
        << "trial " << trial;
  }
}

TEST(ArmHoldingTorqueTest, RatesAreFiniteDifferencesOfTheTorquesWithTheLoadCarried) {
  std::mt19937 rng(5);
  const ArmHoldingTorqueModel holding(robot());
  model::RobotDynamics dyn(robot());
  const Eigen::Vector3d offset(0.01, 0.04, -0.08);
  constexpr double kLoad_kg = 1.5, kStep = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const model::VectorQ q0 = test::randomConfiguration(robot(), rng);
    dyn.update(q0, model::VectorV::Zero());
    ArmHoldingTorque at;
    holding.compute(dyn, kLoad_kg, loadPoint(dyn, offset), at);
    // x's coordinate c moved by s: trunk translation (world), trunk rotation (trunk frame), or
    // an arm joint.
    const auto torqueAt = [&](int c, double s) {
      model::VectorQ q = q0;
      if (c < 3) {
        q[c] += s;
      } else if (c < 6) {
        Eigen::Quaterniond quat(q0[3], q0[4], q0[5], q0[6]);
        quat = quat * Eigen::Quaterniond(Eigen::AngleAxisd(s, Eigen::Vector3d::Unit(c - 3)));
        q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
      } else {
        q[7 + 12 + (c - 6)] += s;
      }
      dyn.update(q, model::VectorV::Zero());
      ArmHoldingTorque out;
      holding.compute(dyn, kLoad_kg, loadPoint(dyn, offset), out);
      return Eigen::Matrix<double, 6, 1>(out.tau_Nm);
    };
    for (int c = 0; c < 12; ++c) {
      const Eigen::Matrix<double, 6, 1> fd =
          (torqueAt(c, kStep) - torqueAt(c, -kStep)) / (2 * kStep);
      EXPECT_LT((at.rate.col(c) - fd).norm(), 1e-5 * (1.0 + fd.norm()))
          << "trial " << trial << ", coordinate " << c << ": " << at.rate.col(c).transpose()
          << " vs " << fd.transpose();
    }
  }
}

}  // namespace
}  // namespace quadarm::wbc
