// LocoMetrics on synthetic ticks: a base that follows closed-form trajectories, feet whose
// contact and sliding are set by hand, a schedule written out tick by tick. The oracles are the
// trajectories' own numbers (speed times time, the offset put in, the slide put in, the delay put
// in), not the metric's output.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Geometry>

#include "quadarm/app/loco_metrics.h"
#include "quadarm/app/run.h"
#include "quadarm/model/robot_model.h"
#include "quadarm/wbc/trot_controller.h"

namespace quadarm::app {
namespace {

constexpr double kDt_s = 0.002;  // 500 Hz
constexpr double kPeriod_s = 0.6;
constexpr double kSwing_s = 0.3;

LocoMetricsSettings settings() {
  LocoMetricsSettings s;
  s.settle_s = 1.0;
  s.gait_period_s = kPeriod_s;
  s.swing_s = kSwing_s;
  s.touchdown_tolerance_s = 0.02;
  return s;
}

// A trotting tick with four feet down and no schedule events.
LocoTickInput trottingTick(long k) {
  LocoTickInput in;
  in.t_s = k * kDt_s;
  in.loco = true;
  in.trotting = true;
  in.stance = {true, true, true, true};
  in.foot_contact = {true, true, true, true};
  return in;
}

// The base moving at a constant heading-frame velocity v_h = [vx, vy] while turning at a constant
// yaw rate w (non-zero) from yaw psi0 at the origin: the world velocity is R(psi) v_h and the
// position its closed-form integral.
struct Turning {
  double vx, vy, w, psi0;
  void fill(LocoTickInput& in) const {
    const double t = in.t_s, psi = psi0 + w * t;
    in.base_yaw_rad = psi;
    in.base_yaw_rate_rad_s = w;
    in.base_vel_xy_m_s = {vx * std::cos(psi) - vy * std::sin(psi),
                          vx * std::sin(psi) + vy * std::cos(psi)};
    in.base_xy_m = {
        (vx * (std::sin(psi) - std::sin(psi0)) + vy * (std::cos(psi) - std::cos(psi0))) / w,
        (vx * (std::cos(psi0) - std::cos(psi)) + vy * (std::sin(psi) - std::sin(psi0))) / w};
  }
};

double number(const Metrics& m, const std::string& key) {
  EXPECT_TRUE(m.contains(key)) << key;
  return m.contains(key) ? m.at(key).get<double>() : std::nan("");
}

TEST(LocoMetricsTest, BaseMovingAtTheCommandHasNoErrorAndTravelsSpeedTimesTime) {
  LocoMetrics metrics(kDt_s, settings());
  const Turning base{0.4, 0.3, 0.5, 0.2};  // 0.5 m/s along a circle, turning at 0.5 rad/s
  constexpr long kTicks = 2000;            // 4 s
  for (long k = 0; k < kTicks; ++k) {
    LocoTickInput in = trottingTick(k);
    in.base_vel_cmd = {base.vx, base.vy, base.w};
    base.fill(in);
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  // Sum of chords of the arc: shorter than the arc by (w dt)^2 / 24 relative, 4e-8 m here.
  EXPECT_NEAR(number(m, "base_travel_m"), 0.5 * (kTicks - 1) * kDt_s, 1e-6);
  EXPECT_NEAR(number(m, "vel_track_err_mean_m_s"), 0.0, 1e-12);
  EXPECT_NEAR(number(m, "vel_track_err_max_m_s"), 0.0, 1e-12);
  EXPECT_NEAR(number(m, "yaw_rate_track_err_mean_rad_s"), 0.0, 1e-12);
  // The command is set at the first tick: its first settle_s (500 ticks) are left out.
  EXPECT_EQ(number(m, "steady_state_ticks"), kTicks - 500);
}

TEST(LocoMetricsTest, AKnownOffsetIsTheError) {
  LocoMetrics metrics(kDt_s, settings());
  // The base runs 0.03 m/s faster and 0.04 m/s to the left of the command, in its heading frame,
  // and turns 0.02 rad/s slower.
  const Turning base{0.53, 0.04, 0.28, -1.0};
  for (long k = 0; k < 2000; ++k) {
    LocoTickInput in = trottingTick(k);
    in.base_vel_cmd = {0.5, 0.0, 0.3};
    base.fill(in);
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "vel_track_err_mean_m_s"), 0.05, 1e-12);
  EXPECT_NEAR(number(m, "vel_track_err_max_m_s"), 0.05, 1e-12);
  EXPECT_NEAR(number(m, "yaw_rate_track_err_mean_rad_s"), 0.02, 1e-12);
  EXPECT_NEAR(number(m, "yaw_rate_track_err_max_rad_s"), 0.02, 1e-12);
}

TEST(LocoMetricsTest, AnOscillationOverOneGaitPeriodAveragesOut) {
  LocoMetrics metrics(kDt_s, settings());
  for (long k = 0; k < 2000; ++k) {
    LocoTickInput in = trottingTick(k);
    in.base_vel_cmd = {0.5, 0.0, 0.0};
    // +-0.2 m/s forward surge and +-0.1 m/s sway at the gait's period, 0.1 rad/s yaw wobble.
    const double phase = 2.0 * std::numbers::pi * in.t_s / kPeriod_s;
    in.base_vel_xy_m_s = {0.5 + 0.2 * std::sin(phase), 0.1 * std::cos(phase)};
    in.base_yaw_rate_rad_s = 0.1 * std::sin(phase);
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "vel_track_err_max_m_s"), 0.0, 1e-12);
  EXPECT_NEAR(number(m, "yaw_rate_track_err_max_rad_s"), 0.0, 1e-12);
}

// 6 s: 0.3 m/s, then 0.5 m/s from tick 1500 on; the base follows the new command 0.3 s late.
void runCommandChange(LocoMetrics& metrics) {
  constexpr long kChange = 1500, kLag = 150;
  for (long k = 0; k < 3000; ++k) {
    LocoTickInput in = trottingTick(k);
    in.base_vel_cmd = {k < kChange ? 0.3 : 0.5, 0.0, 0.0};
    in.base_vel_xy_m_s = {k < kChange + kLag ? 0.3 : 0.5, 0.0};
    metrics.update(in);
  }
}

TEST(LocoMetricsTest, TicksAfterACommandChangeAreLeftOut) {
  LocoMetrics metrics(kDt_s, settings());
  runCommandChange(metrics);
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "vel_track_err_max_m_s"), 0.0, 1e-12);
  // 500 ticks (1 s) after the start and after the change are left out.
  EXPECT_EQ(number(m, "steady_state_ticks"), 3000 - 2 * 500);
}

TEST(LocoMetricsTest, AShorterSettleTimeSeesTheLag) {
  // The positive control of the test above: with 0.2 s of settling the lag is counted. The
  // window must still hold a whole period after the change, so the first steady tick after it is
  // 1500 + 299, whose average has 150 ticks at 0.3 and 150 at 0.5: an error of 0.1 m/s.
  LocoMetricsSettings s = settings();
  s.settle_s = 0.2;
  LocoMetrics metrics(kDt_s, s);
  runCommandChange(metrics);
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "vel_track_err_max_m_s"), 0.1, 1e-9);
  EXPECT_EQ(number(m, "steady_state_ticks"), 3000 - 2 * 299);
}

TEST(LocoMetricsTest, TicksOutsideTheTrotAreLeftOut) {
  LocoMetrics metrics(kDt_s, settings());
  for (long k = 0; k < 3000; ++k) {
    LocoTickInput in = trottingTick(k);
    in.base_vel_cmd = {0.5, 0.0, 0.0};
    // Stopping from 3 s to 3.2 s, with the base stopped: left out, and the window refills after.
    const bool stopping = k >= 1500 && k < 1600;
    in.trotting = !stopping;
    in.base_vel_xy_m_s = {stopping ? 0.0 : 0.5, 0.0};
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "vel_track_err_max_m_s"), 0.0, 1e-12);
  EXPECT_EQ(number(m, "steady_state_ticks"), (1500 - 500) + (3000 - 1600 - 299));
}

TEST(LocoMetricsTest, NoSteadyTickLeavesTheMeansOut) {
  LocoMetrics metrics(kDt_s, settings());
  for (long k = 0; k < 400; ++k) {
    LocoTickInput in = trottingTick(k);
    in.base_vel_cmd = {0.5, 0.0, 0.0};
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_FALSE(m.contains("vel_track_err_mean_m_s"));
  EXPECT_FALSE(m.contains("yaw_rate_track_err_mean_rad_s"));
  EXPECT_EQ(number(m, "steady_state_ticks"), 0);
}

TEST(LocoMetricsTest, AFootSliding2cmInOneStanceGives2cm) {
  LocoMetrics metrics(kDt_s, settings());
  // FL: stance 0.3 s sliding 0.1 m/s for 0.2 s (2 cm), swing 0.3 s, then stance 0.3 s sliding
  // 0.05 m/s all along (1.5 cm). Without the restart at the second stance it would be 3.5 cm.
  for (long k = 0; k < 450; ++k) {
    LocoTickInput in = trottingTick(k);
    const bool first_stance = k < 150, swing = k >= 150 && k < 300;
    in.stance[0] = !swing;
    in.foot_contact[0] = !swing;
    in.foot_slide_m_s[0] = first_stance ? (k < 100 ? 0.1 : 0.0) : (swing ? 0.3 : 0.05);
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "stance_slip_max_m"), 0.02, 1e-12);
}

TEST(LocoMetricsTest, SlidingIsCountedWhileInContactWhateverTheSchedule) {
  LocoMetrics metrics(kDt_s, settings());
  // HR drags on the ground for 50 ticks of its scheduled swing at 0.2 m/s (2 cm), after a clean
  // stance: the drag belongs to the stance it left. Out of contact, sliding velocity is ignored.
  for (long k = 0; k < 300; ++k) {
    LocoTickInput in = trottingTick(k);
    const bool swing = k >= 100 && k < 250;
    in.stance[3] = !swing;
    in.foot_contact[3] = !swing || k < 150;
    in.foot_slide_m_s[3] = swing ? 0.2 : 0.0;
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "stance_slip_max_m"), 0.02, 1e-12);
}

// FR's schedule: touchdown at tick 200 (0.4 s) and 500 (1.0 s). Its physical contact rises at the
// ticks given (or stays in swing), with swings from 50 ticks before each scheduled touchdown.
Metrics runTouchdowns(long rise1, long rise2) {
  LocoMetrics metrics(kDt_s, settings());
  for (long k = 0; k < 700; ++k) {
    LocoTickInput in = trottingTick(k);
    in.stance[1] = !((k >= 150 && k < 200) || (k >= 450 && k < 500));
    in.scheduled_touchdown[1] = k == 200 || k == 500;
    in.foot_contact[1] = !((k >= 150 && k < rise1) || (k >= 450 && k < rise2));
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  return m;
}

TEST(LocoMetricsTest, ATouchdown10msLateGives10ms) {
  const Metrics m = runTouchdowns(205, 500);  // 5 ticks late, then on time
  EXPECT_NEAR(number(m, "touchdown_timing_err_max_s"), 0.010, 1e-12);
  EXPECT_EQ(number(m, "scheduled_touchdown_count"), 2);
  EXPECT_EQ(number(m, "late_touchdown_count"), 0);  // within the 20 ms tolerance
}

TEST(LocoMetricsTest, EarlyAndLateTouchdownsAreCounted) {
  const Metrics m = runTouchdowns(188, 515);  // 24 ms early, 30 ms late
  EXPECT_NEAR(number(m, "touchdown_timing_err_max_s"), 0.030, 1e-12);
  EXPECT_EQ(number(m, "early_touchdown_count"), 1);
  EXPECT_EQ(number(m, "late_touchdown_count"), 1);
  EXPECT_EQ(number(m, "missed_touchdown_count"), 0);
}

TEST(LocoMetricsTest, ATouchdownThatNeverComesCountsAsTheWindow) {
  // The second swing lasts past the end of the window (half a swing, 75 ticks) and longer.
  const Metrics m = runTouchdowns(200, 600);
  EXPECT_NEAR(number(m, "touchdown_timing_err_max_s"), 0.5 * kSwing_s, 1e-12);
  EXPECT_EQ(number(m, "missed_touchdown_count"), 1);
}

TEST(LocoMetricsTest, TheNearestPhysicalTouchdownCounts) {
  LocoMetrics metrics(kDt_s, settings());
  // HL bounces: contact at 12 ms early, lost 2 ms later, back at 6 ms late. The nearest: 6 ms.
  for (long k = 0; k < 400; ++k) {
    LocoTickInput in = trottingTick(k);
    in.stance[2] = !(k >= 150 && k < 200);
    in.scheduled_touchdown[2] = k == 200;
    in.foot_contact[2] = !(k >= 150 && k < 194) && !(k >= 195 && k < 203);
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "touchdown_timing_err_max_s"), 0.006, 1e-12);
}

TEST(LocoMetricsTest, WritesNothingWithoutATrottingStack) {
  LocoMetrics metrics(kDt_s, settings());
  for (long k = 0; k < 100; ++k) {
    LocoTickInput in;
    in.t_s = k * kDt_s;
    in.base_xy_m = {0.01 * k, 0.0};
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_TRUE(m.empty());
}

TEST(LocoMetricsTest, ProgressClimbAndTouchdownEventsOfACourse) {
  // Up a ramp and back down past the start: progress is the furthest x beyond the start, climb
  // the largest height gain (not the final one), and each sensed event is counted once.
  LocoMetrics metrics(kDt_s, settings());
  for (long k = 0; k <= 1000; ++k) {
    LocoTickInput in = trottingTick(k);
    const double u = k / 1000.0;                            // 0..1 over the course
    in.base_xy_m = {1.0 + 4.0 * std::sin(M_PI * u), -0.5};  // out to x = 5, back to 1
    in.base_z_m = 0.42 + 0.4 * std::sin(M_PI * u) - 0.1 * u;
    if (k == 100) in.touchdown_event = {1, 0, 0, 2};
    if (k == 101) in.touchdown_event = {0, 0, 0, 0};
    if (k == 110) in.touchdown_event = {0, 0, 0, 3};
    if (k == 120) in.touchdown_event = {4, 0, 4, 0};
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(m["progress_x_m"].get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(m["climb_z_m"].get<double>(), 0.4 * std::sin(M_PI * 0.5 + 0.0) - 0.05, 1e-2);
  EXPECT_EQ(m["sensed_early_touchdowns"].get<long>(), 1);
  EXPECT_EQ(m["extended_swings"].get<long>(), 1);
  EXPECT_EQ(m["riser_hits"].get<long>(), 2);
}

TEST(LocoMetricsTest, CountsTheTicksWhosePlannedSupportIsUnderAFractionOfTheWeight) {
  // A 300 N robot: 0.3 of its weight is 90 N. Planned sums of 150, 89 (twice) and 0 N on loco
  // ticks, and 0 N on a tick of a stack that does not trot (manipulation reports no loco): only
  // the three loco ticks under 90 N count, and the boundary itself does not.
  LocoMetricsSettings s = settings();
  s.robot_weight_N = 300.0;
  LocoMetrics metrics(kDt_s, s);
  const double sums_N[] = {150.0, 89.0, 90.0, 89.0, 0.0, 0.0};
  for (long k = 0; k < 6; ++k) {
    LocoTickInput in = trottingTick(k);
    in.planned_fz_sum_N = sums_N[k];
    in.loco = k != 5;
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_EQ(m["planned_fall_ticks"].get<long>(), 3);
}

TEST(LocoMetricsTest, TheNormalErrorIsTheLargestAngleUnderAStanceFootOnTheGround) {
  // FL's estimate is 0.3 rad off a 20 deg ramp's normal while it stands on it; FR's is 0.5 off
  // but FR is in its swing, HL's 0.6 off but HL is off the ground: only FL's counts.
  LocoMetrics metrics(kDt_s, settings());
  const Eigen::Vector3d ramp(-std::sin(0.349), 0.0, std::cos(0.349));
  const auto tilted = [&](double rad) {
    return Eigen::Vector3d(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitY()) * ramp);
  };
  for (long k = 0; k < 100; ++k) {
    LocoTickInput in = trottingTick(k);
    in.stance = {true, false, true, true};
    in.foot_contact = {true, true, false, true};
    in.ground_normal = {ramp, ramp, ramp, ramp};
    in.ground_normal_est = {tilted(k == 50 ? 0.3 : 0.1), tilted(0.5), tilted(0.6), ramp};
    const LocoTick& tick = metrics.update(in);
    EXPECT_NEAR(tick.ground_normal_err_rad[0], k == 50 ? 0.3 : 0.1, 1e-9);
    EXPECT_EQ(tick.ground_normal_err_rad[1], 0.0);
    EXPECT_EQ(tick.ground_normal_err_rad[2], 0.0);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(m["terrain_normal_err_max_rad"].get<double>(), 0.3, 1e-9);
}

TEST(LocoMetricsTest, EveryKeyWrittenIsInTheCatalogue) {
  LocoMetrics metrics(kDt_s, settings());
  for (long k = 0; k < 2000; ++k) {
    LocoTickInput in = trottingTick(k);
    in.scheduled_touchdown[0] = k == 1000;
    metrics.update(in);
  }
  Metrics m;
  metrics.write(m);
  EXPECT_EQ(m.size(), 23u);
  for (const auto& [key, value] : m.items()) {
    const MetricInfo* info = findMetric(key);
    ASSERT_NE(info, nullptr) << key;
    EXPECT_EQ(info->type, MetricType::Number) << key;
    EXPECT_TRUE(value.is_number()) << key;
  }
}

TEST(LocoMetricsTest, TheTrotsOwnPlanForATrunkFlyingUpCountsAsAPlannedFall) {
  // The trot's controller, standing on flat ground. At rest it plans the weight onto the feet, and
  // nothing counts. With the trunk rising at 1.5 m/s, its safe set's height band (0.47 m, 0.1 s
  // look-ahead) asks for more than g downward, so the plan takes the support away: that counts.
  const std::string models = QUADARM_MODELS_DIR;
  const model::RobotModel robot(models + "/quadarm.xml");
  sim::Simulation sim(models + "/scenes/flat.xml", sim::SimConfig{});
  wbc::TrotController controller(robot, wbc::TrotConfig{});
  SimHand hand(sim);
  control::OperatorCommand op;
  op.mode = control::Mode::LocoManipulation;
  control::JointCommand command;
  LocoMetricsSettings s = settings();
  s.robot_weight_N = robot.totalMass_kg() * 9.81;
  struct Planned {
    double fz_sum_N;
    long fall_ticks;
  };
  const auto planAt = [&](double base_vz_m_s) {
    model::VectorV v = model::VectorV::Zero();
    v[2] = base_vz_m_s;
    sim.reset(robot.standPose(), v);
    controller.reset(sim.state());
    controller.compute(sim.state(), op, command);
    LocoMetrics metrics(kDt_s, s);
    const LocoTickInput in = locoTickInput(sim, sim.state(), op, controller.tracking(), hand);
    metrics.update(in);
    Metrics m;
    metrics.write(m);
    return Planned{in.planned_fz_sum_N, m["planned_fall_ticks"].get<long>()};
  };
  const Planned at_rest = planAt(0.0);
  EXPECT_GT(at_rest.fz_sum_N, 0.9 * s.robot_weight_N);
  EXPECT_EQ(at_rest.fall_ticks, 0);
  const Planned flying_up = planAt(1.5);
  EXPECT_LT(flying_up.fz_sum_N, 0.3 * s.robot_weight_N);
  EXPECT_EQ(flying_up.fall_ticks, 1);
}

TEST(LocoMetricsTest, ReadsTheBaseInTheWorldFrameAsMujocoDoes) {
  const std::string models = QUADARM_MODELS_DIR;
  const model::RobotModel robot(models + "/quadarm.xml");
  sim::Simulation sim(models + "/scenes/flat.xml", sim::SimConfig{});
  // Heading 2.5 rad (past pi/2, so a sign slip in the yaw shows), rolled 0.3 rad about its own x,
  // so the base-frame angular velocity's z is not the world's.
  constexpr double kYaw_rad = 2.5;
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(kYaw_rad, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  Eigen::Matrix<double, control::kNq, 1> q = robot.standPose();
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  Eigen::Matrix<double, control::kNv, 1> v = Eigen::Matrix<double, control::kNv, 1>::Zero();
  v.head<6>() << 0.2, -0.1, 0.05, 0.4, -0.5, 0.7;
  sim.reset(q, v);
  control::TrackingDiagnostics tracking;
  tracking.loco = true;
  tracking.gait_mode = "Trotting";
  tracking.scheduled_touchdown[2] = true;
  tracking.arm_target = "world";
  tracking.ee_ref_pos_m = {0.4, -0.3, 0.6};
  tracking.foot_force_N = {Eigen::Vector3d(5.0, 1.0, 100.0), Eigen::Vector3d(-3.0, 0.0, 40.0),
                           Eigen::Vector3d(0.0, 2.0, 7.5), Eigen::Vector3d(1.0, 1.0, -0.5)};
  control::OperatorCommand op;
  op.base_velocity = {0.3, 0.1, -0.2};
  SimHand hand(sim);
  const LocoTickInput in = locoTickInput(sim, sim.state(), op, &tracking, hand);

  // MuJoCo's own velocity of the trunk's frame (XBODY: at its origin, not its CoM):
  // [angular; linear], world frame.
  const int trunk = mj_name2id(&sim.mjmodel(), mjOBJ_BODY, "trunk");
  mjtNum vel[6];
  mj_objectVelocity(&sim.mjmodel(), &sim.mjdata(), mjOBJ_XBODY, trunk, vel, 0);
  EXPECT_NEAR(in.base_yaw_rad, kYaw_rad, 1e-12);
  EXPECT_NEAR(in.base_yaw_rate_rad_s, vel[2], 1e-12);
  EXPECT_NEAR(in.base_vel_xy_m_s.x(), vel[3], 1e-12);
  EXPECT_NEAR(in.base_vel_xy_m_s.y(), vel[4], 1e-12);
  EXPECT_EQ(in.base_xy_m, q.head<2>());
  EXPECT_EQ(in.base_vel_cmd, op.base_velocity);
  EXPECT_TRUE(in.loco);
  EXPECT_TRUE(in.trotting);
  EXPECT_TRUE(in.scheduled_touchdown[2]);
  EXPECT_FALSE(in.standing);
  EXPECT_TRUE(in.hand_target);
  EXPECT_EQ(in.ee_target_m, tracking.ee_ref_pos_m);
  EXPECT_DOUBLE_EQ(in.planned_fz_sum_N, 100.0 + 40.0 + 7.5 - 0.5);  // the z components only
  // reset() ran mj_forward at q: the simulation's own site is at this state.
  const int ee = mj_name2id(&sim.mjmodel(), mjOBJ_SITE, "ee");
  EXPECT_EQ(in.ee_sim_m, Eigen::Vector3d(sim.mjdata().site_xpos + 3 * ee));

  tracking.gait_mode = "Standing";
  tracking.arm_target = "joints";
  const LocoTickInput standing = locoTickInput(sim, sim.state(), op, &tracking, hand);
  EXPECT_TRUE(standing.standing);
  EXPECT_FALSE(standing.hand_target);

  const LocoTickInput without = locoTickInput(sim, sim.state(), op, nullptr, hand);
  EXPECT_FALSE(without.loco);
  EXPECT_FALSE(without.trotting);
  EXPECT_FALSE(without.hand_target);
  EXPECT_EQ(without.planned_fz_sum_N, 0.0);
}

// After physics steps the simulation's mjData holds the kinematics of the last step's start;
// SimHand's site is that of the state now: the same as a fresh mj_forward at the simulation's qpos.
TEST(LocoMetricsTest, TheSimulatedHandIsAtTheSimulationsStateNow) {
  const std::string models = QUADARM_MODELS_DIR;
  const model::RobotModel robot(models + "/quadarm.xml");
  sim::Simulation sim(models + "/scenes/flat.xml", sim::SimConfig{});
  Eigen::Matrix<double, control::kNv, 1> v = Eigen::Matrix<double, control::kNv, 1>::Zero();
  v.segment<control::kNumArmJoints>(6 + control::kFirstArmJoint).setConstant(1.0);  // arm moving
  sim.reset(robot.standPose(), v);
  control::JointCommand command;
  for (int k = 0; k < 5; ++k) sim.stepControlPeriod(command);

  const model::MjDataPtr fresh = model::makeData(&sim.mjmodel());
  mju_copy(fresh->qpos, sim.mjdata().qpos, sim.mjmodel().nq);
  mj_forward(&sim.mjmodel(), fresh.get());
  const int ee = mj_name2id(&sim.mjmodel(), mjOBJ_SITE, "ee");
  const Eigen::Vector3d expected(fresh->site_xpos + 3 * ee);
  SimHand hand(sim);
  EXPECT_LT((hand.position() - expected).norm(), 1e-12);
  // The one-step-old site of the simulation's own data is measurably elsewhere (the arm moves).
  EXPECT_GT((Eigen::Vector3d(sim.mjdata().site_xpos + 3 * ee) - expected).norm(), 1e-5);
}

TEST(LocoMetricsTest, ArmTargetCodes) {
  EXPECT_EQ(armTargetCode("joints"), 0);
  EXPECT_EQ(armTargetCode("world"), 1);
  EXPECT_EQ(armTargetCode("heading"), 2);
  EXPECT_EQ(armTargetCode(""), -1);
  EXPECT_EQ(armTargetCode(nullptr), -1);
  EXPECT_EQ(armTargetCode("World"), -1);
  EXPECT_TRUE(followsHandTarget("world"));
  EXPECT_TRUE(followsHandTarget("heading"));
  EXPECT_FALSE(followsHandTarget("joints"));
  EXPECT_FALSE(followsHandTarget(""));
}

// A tick whose simulated hand is `offset` from its target (at a point away from the origin).
LocoTickInput handTick(long k, bool hand_target, bool standing, const Eigen::Vector3d& offset) {
  LocoTickInput in = trottingTick(k);
  in.trotting = !standing;
  in.standing = standing;
  in.hand_target = hand_target;
  in.ee_target_m = {1.2, -0.4, 0.55};
  in.ee_sim_m = in.ee_target_m + offset;
  return in;
}

TEST(LocoMetricsTest, HandDeviationIsOverWalkingTicksWithAHandTarget) {
  LocoMetrics metrics(kDt_s, settings());
  long k = 0;
  // Walking with a world target 5 mm off (a 3-4-5 triangle), then with a heading target 12 mm off.
  for (int i = 0; i < 300; ++i, ++k) {
    EXPECT_NEAR(metrics.update(handTick(k, true, false, {0.003, -0.004, 0.0})).ee_dev_m, 0.005,
                1e-15);
  }
  for (int i = 0; i < 100; ++i, ++k) metrics.update(handTick(k, true, false, {0.0, 0.0, 0.012}));
  // Standing with the arm out 50 mm off: only in the _all_ maximum.
  for (int i = 0; i < 200; ++i, ++k) metrics.update(handTick(k, true, true, {0.05, 0.0, 0.0}));
  // Walking with the arm at its joints (no hand target) 0.3 m off, and a tick outside loco 1 m
  // off: in neither.
  for (int i = 0; i < 200; ++i, ++k) metrics.update(handTick(k, false, false, {0.0, 0.3, 0.0}));
  LocoTickInput outside = handTick(k++, true, false, {1.0, 0.0, 0.0});
  outside.loco = false;
  EXPECT_EQ(metrics.update(outside).ee_dev_m, 0.0);
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "ee_pos_dev_max_m"), 0.012, 1e-15);
  EXPECT_NEAR(number(m, "ee_pos_dev_rms_m"),
              std::sqrt((300 * 0.005 * 0.005 + 100 * 0.012 * 0.012) / 400.0), 1e-15);
  EXPECT_EQ(number(m, "ee_pos_dev_ticks"), 400.0);
  EXPECT_NEAR(number(m, "ee_pos_dev_all_max_m"), 0.05, 1e-15);
}

TEST(LocoMetricsTest, StoppingCountsAsWalking) {
  LocoMetrics metrics(kDt_s, settings());
  LocoTickInput in = handTick(0, true, false, {0.0, 0.02, 0.0});
  in.trotting = false;  // "Stopping": neither trotting nor standing
  metrics.update(in);
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "ee_pos_dev_max_m"), 0.02, 1e-15);
  EXPECT_EQ(number(m, "ee_pos_dev_ticks"), 1.0);
}

TEST(LocoMetricsTest, NoHandTargetGivesZeroDeviation) {
  LocoMetrics metrics(kDt_s, settings());
  for (long k = 0; k < 500; ++k) metrics.update(handTick(k, false, k % 2 == 0, {0.2, 0.1, 0.3}));
  Metrics m;
  metrics.write(m);
  EXPECT_EQ(number(m, "ee_pos_dev_max_m"), 0.0);
  EXPECT_EQ(number(m, "ee_pos_dev_rms_m"), 0.0);
  EXPECT_EQ(number(m, "ee_pos_dev_ticks"), 0.0);
  EXPECT_EQ(number(m, "ee_pos_dev_all_max_m"), 0.0);
}

// A hand that drifts away from its world target at 0.1 m/s while the robot walks for 2 s: the
// deviation is 0.1 t, its maximum that of the last tick and its RMS 0.1 dt sqrt(mean k^2); the
// chicken head's expectations (issue 10: max 0.02 m, RMS 0.005 m) fail on it.
TEST(LocoMetricsTest, AHandDriftingAwayFailsTheChickenHeadExpectations) {
  LocoMetrics metrics(kDt_s, settings());
  constexpr long kTicks = 1000;
  constexpr double kDrift_m_s = 0.1;
  double sq_sum = 0.0;
  for (long k = 0; k < kTicks; ++k) {
    const double d = kDrift_m_s * k * kDt_s;
    sq_sum += d * d;
    metrics.update(handTick(k, true, false, d * Eigen::Vector3d(0.6, 0.0, 0.8)));
  }
  Metrics m;
  metrics.write(m);
  EXPECT_NEAR(number(m, "ee_pos_dev_max_m"), kDrift_m_s * (kTicks - 1) * kDt_s, 1e-12);
  // sum k^2 over 0..n-1 = (n-1) n (2n-1) / 6, in closed form.
  const double n = kTicks;
  EXPECT_NEAR(number(m, "ee_pos_dev_rms_m"),
              kDrift_m_s * kDt_s * std::sqrt((n - 1) * (2 * n - 1) / 6.0), 1e-12);
  EXPECT_NEAR(number(m, "ee_pos_dev_rms_m"), std::sqrt(sq_sum / n), 1e-12);
  const std::vector<Expectation> chicken_head = {
      {"ee_pos_dev_max_m", Expectation::Kind::Max, 0.02},
      {"ee_pos_dev_rms_m", Expectation::Kind::Max, 0.005},
      {"ee_pos_dev_ticks", Expectation::Kind::Min, 500}};
  const std::vector<std::string> failed = checkExpectations(chicken_head, m);
  ASSERT_EQ(failed.size(), 2u);
  EXPECT_EQ(failed[0].rfind("ee_pos_dev_max_m: expected <= ", 0), 0u) << failed[0];
  EXPECT_EQ(failed[1].rfind("ee_pos_dev_rms_m: expected <= ", 0), 0u) << failed[1];
}

TEST(LocoMetricsTest, SettingsFollowTheGait) {
  const LocoMetricsSettings defaults;
  const LocoMetricsSettings from_default_gait =
      locoMetricsSettings(plan::GaitParams{}, defaults.robot_weight_N);
  EXPECT_DOUBLE_EQ(from_default_gait.gait_period_s, defaults.gait_period_s);
  EXPECT_DOUBLE_EQ(from_default_gait.swing_s, defaults.swing_s);
  EXPECT_DOUBLE_EQ(from_default_gait.touchdown_tolerance_s, defaults.touchdown_tolerance_s);
  EXPECT_DOUBLE_EQ(from_default_gait.settle_s, defaults.settle_s);
  // A 0.5 s trot with duty 0.6 and 20-tick ramps at 500 Hz: 0.2 s swings, 40 ms of ramp.
  const LocoMetricsSettings s =
      locoMetricsSettings({0.5, 0.6, {0.0, 0.5, 0.5, 0.0}, 0.002, 20}, 300.0);
  EXPECT_DOUBLE_EQ(s.robot_weight_N, 300.0);
  EXPECT_DOUBLE_EQ(s.gait_period_s, 0.5);
  EXPECT_NEAR(s.swing_s, 0.2, 1e-15);
  EXPECT_NEAR(s.touchdown_tolerance_s, 0.04, 1e-15);
}

TEST(LocoMetricsTest, RefusesBadSettings) {
  LocoMetricsSettings s = settings();
  s.gait_period_s = 0.0;
  EXPECT_THROW(LocoMetrics(kDt_s, s), std::invalid_argument);
  s = settings();
  s.robot_weight_N = 0.0;
  EXPECT_THROW(LocoMetrics(kDt_s, s), std::invalid_argument);
  EXPECT_THROW(LocoMetrics(std::nan(""), settings()), std::invalid_argument);
}

}  // namespace
}  // namespace quadarm::app
