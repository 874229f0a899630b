// The per-tick arm IK (plan::ArmTrackingIk::update), one call per iteration, over three kinds of
// tick:
//   BM_ArmTrackingIk_MovingTarget: the chicken head's usual tick, a target moving smoothly in the
//     world (5 cm and 0.1 rad sines) while the base drifts and turns under it;
//   BM_ArmTrackingIk_Jump: a target jumping 0.3 m every second, so most ticks are rate-limited
//     catch-up steps;
//   BM_ArmTrackingIk_OutOfReach: a target 2 m away, after the reference has settled against its
//     bounds: every tick spends all its iterations (the worst case).
// The target is the hand's pose at the stand configuration, computed once with mj_kinematics.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "quadarm/plan/arm_tracking_ik.h"

namespace {

using namespace quadarm;

constexpr double kDt_s = 0.002;
constexpr int kArmQpos = 7 + control::kFirstArmJoint;

const model::RobotModel& robot() {
  static const model::RobotModel model(std::string(QUADARM_MODELS_DIR) + "/quadarm.xml");
  return model;
}

struct Pose {
  Eigen::Vector3d pos_m;
  Eigen::Matrix3d R;
};

Pose standHand() {
  model::MjDataPtr d = model::makeData(&robot().mj());
  for (int i = 0; i < control::kNq; ++i) d->qpos[i] = robot().standPose()[i];
  mj_kinematics(&robot().mj(), d.get());
  const int ee = robot().eeSite();
  return {Eigen::Vector3d(d->site_xpos + 3 * ee),
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * ee)};
}

void BM_ArmTrackingIk_MovingTarget(benchmark::State& state) {
  plan::ArmTrackingIk ik(robot());
  const plan::ArmVector arm = robot().standPose().segment<6>(kArmQpos);
  ik.reset(arm);
  const Pose start = standHand();
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Eigen::Vector3d axis = Eigen::Vector3d(-0.2, 0.7, 0.4).normalized();
  constexpr double kOmega_rad_s = 2.0 * M_PI * 0.25;
  model::VectorV v = model::VectorV::Zero();
  v.head<3>() << 0.05, -0.03, 0.02;
  v.segment<3>(3) << 0.03, -0.05, 0.08;
  model::VectorQ q = robot().standPose();
  int k = 0;
  for (auto _ : state) {
    const double t = k * kDt_s;
    const double s = std::sin(kOmega_rad_s * t), c = std::cos(kOmega_rad_s * t);
    const Eigen::Vector3d pos = start.pos_m + 0.05 * s * dir;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1 * s, axis) * start.R;
    model::Vector6d twist;
    twist << 0.05 * kOmega_rad_s * c * dir, 0.1 * kOmega_rad_s * c * axis;
    benchmark::DoNotOptimize(ik.update(q, v, pos, R, twist, kDt_s));
    mj_integratePos(&robot().mj(), q.data(), v.data(), kDt_s);
    if (++k == 500) {  // 1 s, then start over from the stand pose
      k = 0;
      q = robot().standPose();
      ik.reset(arm);
    }
  }
  state.counters["rate_limited"] = ik.reference().rate_limited;
}
BENCHMARK(BM_ArmTrackingIk_MovingTarget)->Unit(benchmark::kMicrosecond);

void BM_ArmTrackingIk_Jump(benchmark::State& state) {
  plan::ArmTrackingIk ik(robot());
  ik.reset(robot().standPose().segment<6>(kArmQpos));
  const Pose start = standHand();
  const model::VectorQ q = robot().standPose();
  int k = 0;
  bool away = false;
  for (auto _ : state) {
    const Eigen::Vector3d pos =
        start.pos_m + (away ? Eigen::Vector3d(0.0, 0.3, 0.0) : Eigen::Vector3d::Zero());
    benchmark::DoNotOptimize(
        ik.update(q, model::VectorV::Zero(), pos, start.R, model::Vector6d::Zero(), kDt_s));
    if (++k == 500) {
      k = 0;
      away = !away;
    }
  }
}
BENCHMARK(BM_ArmTrackingIk_Jump)->Unit(benchmark::kMicrosecond);

void BM_ArmTrackingIk_OutOfReach(benchmark::State& state) {
  plan::ArmTrackingIk ik(robot());
  ik.reset(robot().standPose().segment<6>(kArmQpos));
  const Pose start = standHand();
  const Eigen::Vector3d far = start.pos_m + Eigen::Vector3d(1.5, 0.3, 0.2);
  const model::VectorQ q = robot().standPose();
  for (int k = 0; k < 5000; ++k) {  // 10 s: settled
    ik.update(q, model::VectorV::Zero(), far, start.R, model::Vector6d::Zero(), kDt_s);
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ik.update(q, model::VectorV::Zero(), far, start.R, model::Vector6d::Zero(), kDt_s));
  }
  state.counters["rate_limited"] = ik.reference().rate_limited;
}
BENCHMARK(BM_ArmTrackingIk_OutOfReach)->Unit(benchmark::kMicrosecond);

// One mj_kinematics pass of the whole robot, the unit each IK iteration pays.
void BM_MjKinematics(benchmark::State& state) {
  model::MjDataPtr d = model::makeData(&robot().mj());
  for (int i = 0; i < control::kNq; ++i) d->qpos[i] = robot().standPose()[i];
  for (auto _ : state) {
    mj_kinematics(&robot().mj(), d.get());
    benchmark::DoNotOptimize(d->site_xpos[0]);
  }
}
BENCHMARK(BM_MjKinematics)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
