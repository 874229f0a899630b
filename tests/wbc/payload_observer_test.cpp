// The payload observer (wbc/payload_observer.h): on synthetic ticks whose torque residual is a
// known wrench at the hand, it converges to that wrench when it is a load's and ignores a hand
// pushed up; in closed loop with the simulator, it finds an unmodelled 2 kg in the hand, and where
// it hangs, and nothing when the hand is empty.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "../model/test_configurations.h"
#include "quadarm/sim/simulation.h"
#include "quadarm/wbc/manipulation_controller.h"
#include "quadarm/wbc/payload_observer.h"

namespace quadarm::wbc {
namespace {

constexpr int kArmV = VarLayout::jointVdot(control::kFirstArmJoint);  // first arm row of v
const std::string kModels = QUADARM_MODELS_DIR;

const model::RobotModel& robot() {
  static const model::RobotModel model(kModels + "/quadarm.xml");
  return model;
}

// Ticks at rest at one state whose commanded torque falls short of the model's by J_a^T w(k): the
// arm's rows then hold exactly the wrench w(k) at the hand's site on tick k. Returns the estimate
// after the last tick and the largest mass it read on the way.
template <typename WrenchOfTick>
std::pair<PayloadObserver::Wrench, double> observe(WrenchOfTick w, int ticks,
                                                   PayloadObserverParams params = {}) {
  model::RobotDynamics dyn(robot());
  dyn.update(robot().standPose(), model::VectorV::Zero());
  params.enabled = true;
  PayloadObserver observer(params);
  const model::VectorV v = model::VectorV::Zero();
  double mass_max_kg = 0.0;
  for (int k = 0; k < ticks; ++k) {
    observer.update(dyn, v, 0.002);
    mass_max_kg = std::max(mass_max_kg, observer.massKg());
    control::JointCommand::JointVector tau = control::JointCommand::JointVector::Zero();
    tau.tail<6>() = dyn.h.segment<6>(kArmV) - dyn.J_ee.middleCols<6>(kArmV).transpose() * w(k);
    observer.remember(dyn, dyn.h, v, tau);
  }
  return {observer.wrench(), mass_max_kg};
}

PayloadObserver::Wrench observeAtRest(const PayloadObserver::Wrench& w, int ticks,
                                      PayloadObserverParams params = {}) {
  return observe([&](int) { return w; }, ticks, params).first;
}

TEST(PayloadObserverTest, ConvergesToALoadsWrenchThroughItsLowPass) {
  PayloadObserver::Wrench load = PayloadObserver::Wrench::Zero();
  load[2] = -15.0;                  // 1.53 kg
  load.segment<2>(3) << 0.6, -0.9;  // a lever of 7 cm, within the 15 cm believed
  // The low-pass alone (the rate limit and the fit's damping out of the way): one time constant,
  // 0.15 s = 75 updates after the first tick that only remembers, is 1 - (1 - alpha)^75 of the way.
  PayloadObserverParams low_pass_only;
  low_pass_only.max_rate_kg_s = 1e9;
  low_pass_only.fit_damping = 1e-12;
  const double alpha = 0.002 / (low_pass_only.time_constant_s + 0.002);
  const double expected = 1.0 - std::pow(1.0 - alpha, 75);
  EXPECT_LT((observeAtRest(load, 76, low_pass_only) - expected * load).norm(), 1e-6 * load.norm());
  // With the rate limit (2 kg/s): slower, and all the way after 6 s.
  EXPECT_GT((observeAtRest(load, 76) - load).norm(), (1.0 - expected) * load.norm());
  EXPECT_LT((observeAtRest(load, 3000) - load).norm(), 1e-6 * load.norm());
}

TEST(PayloadObserverTest, AHandPushedUpOrALeverBeyondTheLoadsIsNotBelieved) {
  PayloadObserver::Wrench up = PayloadObserver::Wrench::Zero();
  up[2] = 20.0;  // the ground or the trunk pushing the hand up
  EXPECT_LT(observeAtRest(up, 3000).norm(), 1e-9);
  PayloadObserver::Wrench lever = PayloadObserver::Wrench::Zero();
  lever[2] = -10.0;
  lever[3] = 5.0;  // 0.5 m of lever: only 0.15 m of it (1.5 Nm) is a load's
  const PayloadObserver::Wrench w = observeAtRest(lever, 3000);
  // The moment is held at the load's lever; the force, fitted with it through the joints'
  // coupled torques, stays within 1 % of the 10 N.
  EXPECT_NEAR(w[2], -10.0, 0.1);
  EXPECT_NEAR(w.segment<2>(3).norm(), 0.15 * std::abs(w[2]), 1e-9);
}

TEST(PayloadObserverTest, APushOnTheHandIsNotTakenForALoad) {
  // 25 N down for 0.1 s (50 ticks), then nothing: the 2 kg/s ramp reaches 0.2 kg, and after the
  // low-pass the estimate reads under 0.1 kg on the way, and forgets it.
  PayloadObserver::Wrench push = PayloadObserver::Wrench::Zero();
  push[2] = -25.0;
  const auto [after, mass_max_kg] =
      observe([&](int k) { return k < 50 ? push : PayloadObserver::Wrench::Zero(); }, 1500);
  EXPECT_LE(mass_max_kg, 0.1);
  EXPECT_GT(mass_max_kg, 0.02);  // it did see it
  EXPECT_LT(after.norm(), 1e-6);
}

TEST(PayloadObserverTest, TheLoadedCentreOfMassMovesAsItsLinearMomentumRowsSay) {
  // The estimate of a load at rest, put into the dynamics at random states (applyTo), against the
  // CoM of MuJoCo's robot plus a point mass fixed to the hand: its position, and its first and
  // second central differences along q + v t (A_G's linear rows times v, and Adot_G v, over the
  // total mass).
  PayloadObserver::Wrench load = PayloadObserver::Wrench::Zero();
  load[2] = -19.62;
  load.segment<2>(3) << 0.5, -1.2;
  std::mt19937 rng(7);
  model::RobotDynamics dyn(robot());
  dyn.update(robot().standPose(), model::VectorV::Zero());
  PayloadObserverParams params;
  params.enabled = true;
  PayloadObserver observer(params);
  control::JointCommand::JointVector tau = control::JointCommand::JointVector::Zero();
  tau.tail<6>() = dyn.h.segment<6>(kArmV) - dyn.J_ee.middleCols<6>(kArmV).transpose() * load;
  for (int k = 0; k < 3000; ++k) {
    observer.update(dyn, model::VectorV::Zero(), 0.002);
    observer.remember(dyn, dyn.h, model::VectorV::Zero(), tau);
  }
  ASSERT_NEAR(observer.massKg(), 2.0, 1e-3);
  const int hand = mj_name2id(&robot().mj(), mjOBJ_BODY, "arm_hand");
  for (int trial = 0; trial < 5; ++trial) {
    const model::VectorQ q = test::randomConfiguration(robot(), rng);
    const model::VectorV v = test::randomVelocity(rng);
    model::RobotDynamics at(robot());
    at.update(q, v);
    // The load's point, fixed to the hand from here on (hand frame offset).
    const auto handPose = [&](const model::RobotDynamics& d) {
      const Eigen::Vector3d pos(d.mjdata().xpos + 3 * hand);
      const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R(d.mjdata().xmat + 9 * hand);
      return std::pair<Eigen::Vector3d, Eigen::Matrix3d>(pos, R);
    };
    const auto [hand_pos, hand_R] = handPose(at);
    const Eigen::Vector3d local =
        hand_R.transpose() * (observer.loadPosition_m(at.ee_pos_m) - hand_pos);
    // The loaded CoM along q + v t (mj_integratePos), from MuJoCo's own CoM and the hand's pose.
    const auto loadedCom = [&](double t) {
      model::VectorQ qt = q;
      mj_integratePos(&robot().mj(), qt.data(), v.data(), t);
      model::RobotDynamics d(robot());
      d.update(qt, v);
      const auto [pos, R] = handPose(d);
      return Eigen::Vector3d((d.mass_kg * d.com_pos_m + 2.0 * (pos + R * local)) /
                             (d.mass_kg + 2.0));
    };
    observer.applyTo(at, v);
    at.update(q, v);  // a new tick: the model's quantities again, the load added once
    observer.applyTo(at, v);
    const double total_kg = at.mass_kg;
    EXPECT_NEAR(total_kg, robot().mj().body_subtreemass[0] + 2.0, 1e-9);
    EXPECT_LT((at.com_pos_m - loadedCom(0.0)).norm(), 1e-9) << "trial " << trial;
    constexpr double kStep = 1e-4;
    const Eigen::Vector3d rate = (loadedCom(kStep) - loadedCom(-kStep)) / (2 * kStep);
    const Eigen::Vector3d acc =
        (loadedCom(kStep) - 2.0 * loadedCom(0.0) + loadedCom(-kStep)) / (kStep * kStep);
    EXPECT_LT((at.com_vel_m_s - rate).norm(), 1e-6 * (1 + rate.norm())) << "trial " << trial;
    EXPECT_LT((at.A_G.topRows<3>() * v - total_kg * rate).norm(),
              1e-6 * total_kg * (1 + rate.norm()))
        << "trial " << trial;
    EXPECT_LT((at.Adot_G_v.head<3>() - total_kg * acc).norm(), 1e-4 * total_kg * (1 + acc.norm()))
        << "trial " << trial;
  }
}

// Stands in manipulation mode for 2.5 s with `mass_kg` in the hand; returns the observer's mass
// and the horizontal distance of its load point from the hand's centre of mass in the simulator.
std::pair<double, double> standWithPayload(double mass_kg) {
  sim::SimConfig config;
  config.payload_body = "arm_hand";
  config.payload_mass_kg = mass_kg;
  sim::Simulation sim(kModels + "/scenes/flat.xml", config);
  sim.reset(robot().standPose(), model::VectorV::Zero());
  ManipulationController controller(robot(), ManipulationConfig{});
  controller.reset(sim.state());
  control::JointCommand command;
  control::OperatorCommand op;
  op.mode = control::Mode::Manipulation;
  while (sim.time_s() < 2.5 - 1e-9) {
    controller.compute(sim.state(), op, command);
    EXPECT_TRUE(sim.stepControlPeriod(command)) << sim.counters().fall_reason;
  }
  const PayloadObserver& observer = controller.core().payloadObserver();
  const model::RobotDynamics& dyn = controller.core().dynamics();
  const int hand = mj_name2id(&robot().mj(), mjOBJ_BODY, "arm_hand");
  const Eigen::Vector3d hand_com(dyn.mjdata().xipos + 3 * hand);  // the payload's point
  const Eigen::Vector3d estimated = observer.loadPosition_m(dyn.ee_pos_m);
  return {observer.massKg(), (estimated - hand_com).head<2>().norm()};
}

TEST(PayloadObserverTest, FindsAnUnmodelledLoadInTheHandAndWhereItHangs) {
  const auto [mass_kg, offset_m] = standWithPayload(2.0);
  EXPECT_NEAR(mass_kg, 2.0, 0.06);
  EXPECT_LT(offset_m, 0.01);
  const auto [empty_kg, empty_offset_m] = standWithPayload(0.0);
  EXPECT_LT(empty_kg, 0.03);
}

}  // namespace
}  // namespace quadarm::wbc
