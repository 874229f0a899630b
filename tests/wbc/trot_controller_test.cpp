// The trotting controller (issue 9): 3 s of closed-loop trotting on flat ground without a fall,
// at the commanded speed, with the feet actually leaving the ground and the limits kept; a tick
// that allocates nothing through lift-offs, touchdowns and replans; the chicken head (issue 10):
// 3 s of trotting forward and back with the hand held at a world point by the arm's IK; blind on
// stairs (issue 11): a riser hit restarts the swing over the riser, and later swings rise higher;
// stepping off a 15 cm ledge, a front foot searches down until it finds the floor; a push on the
// ramp moves the swings' landings along the feet's estimated ground; stepping back and sideways
// off the ramp's foot reads no side slope; across a ramp's top the command is held to the speed
// the slope lets the trot brake.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "quadarm/sim/simulation.h"
#include "quadarm/wbc/trot_controller.h"

namespace quadarm::wbc {
namespace {

const std::string kModels = QUADARM_MODELS_DIR;

const model::RobotModel& robot() {
  static const model::RobotModel model(kModels + "/quadarm.xml");
  return model;
}

// The operator trotting forward at vx_m_s in loco-manipulation mode.
control::OperatorCommand trottingForward(double vx_m_s) {
  control::OperatorCommand op;
  op.mode = control::Mode::LocoManipulation;
  op.base_velocity = Eigen::Vector3d(vx_m_s, 0.0, 0.0);
  return op;
}

// Puts the robot at rest in its stand pose with its base at x_m along the world's x axis.
void standAt(sim::Simulation& sim, double x_m) {
  model::VectorQ q0 = robot().standPose();
  q0[0] = x_m;
  sim.reset(q0, model::VectorV::Zero());
}

// A trot on models/scenes/<scene>.xml from a stand with its base at x_m (standAt), its
// controller reset to that state. Tests bind its parts: auto& [sim, controller, command] = run.
struct TrotRun {
  TrotRun(const std::string& scene, double x_m, const TrotConfig& config)
      : sim(kModels + "/scenes/" + scene + ".xml", sim::SimConfig{}), controller(robot(), config) {
    standAt(sim, x_m);
    controller.reset(sim.state());
  }
  sim::Simulation sim;
  TrotController controller;
  control::JointCommand command;
};

// The controller refuses `config` with an error naming TrotConfig.<field> and the value it got.
void expectRefusedNaming(const TrotConfig& config, const std::string& field,
                         const std::string& got) {
  try {
    TrotController controller(robot(), config);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("TrotConfig." + field), std::string::npos) << msg;
    EXPECT_NE(msg.find("got " + got), std::string::npos) << msg;
  }
}

TEST(TrotControllerTest, TrotsForwardThreeSecondsAtTheCommandedSpeed) {
  sim::Simulation sim(kModels + "/scenes/flat.xml", sim::SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  TrotController controller(robot(), TrotConfig{});
  controller.reset(sim.state());
  control::JointCommand command;
  control::OperatorCommand op = trottingForward(0.3);
  const double x0 = sim.state().q[0];
  double x_at_1s = 0.0, max_foot_z = 0.0;
  bool saw_two_feet = false;
  while (sim.time_s() < 3.0 - 1e-9) {
    if (std::abs(sim.time_s() - 1.0) < 1e-9) x_at_1s = sim.state().q[0];
    controller.compute(sim.state(), op, command);
    const control::TrackingDiagnostics& d = *controller.tracking();
    int stance = 0;
    for (int f = 0; f < control::kNumFeet; ++f) {
      stance += d.stance[f] ? 1 : 0;
      max_foot_z = std::max(max_foot_z, d.foot_pos_m[f].z());
    }
    saw_two_feet = saw_two_feet || stance == 2;
    ASSERT_TRUE(command.tau_ff_Nm.allFinite());
    ASSERT_TRUE(sim.stepControlPeriod(command)) << sim.counters().fall_reason;
  }
  // Two seconds after the start-up, the mean forward speed is the command's within 0.05 m/s.
  const double speed_m_s = (sim.state().q[0] - x_at_1s) / 2.0;
  EXPECT_NEAR(speed_m_s, 0.3, 0.05);
  EXPECT_GT(sim.state().q[0] - x0, 0.5);
  EXPECT_TRUE(saw_two_feet);          // it trots: a diagonal pair alone carries the robot
  EXPECT_GT(max_foot_z, 0.05);        // and the swing feet lift (0.08 m apex)
  EXPECT_GT(sim.state().q[2], 0.38);  // the trunk stays up
  EXPECT_EQ(controller.counters().qp_fallback_ticks, 0);
  EXPECT_EQ(controller.counters().torque_saturated_ticks, 0);
  EXPECT_EQ(controller.counters().friction_violation_ticks, 0);
  EXPECT_EQ(sim.counters().torque_clipped_ticks, 0);
}

// The hand's world position at the simulation's state, by MuJoCo's forward kinematics.
Eigen::Vector3d simulatedHand_m(const sim::Simulation& sim, mjData* scratch) {
  const mjModel& m = robot().mj();
  for (int i = 0; i < control::kNq; ++i) scratch->qpos[i] = sim.state().q[i];
  mj_kinematics(&m, scratch);
  return Eigen::Vector3d(scratch->site_xpos + 3 * robot().eeSite());
}

struct WalkAroundTheHand {
  double hand_dev_max_m = 0.0;     // from where the hand was at the start
  double base_travel_max_m = 0.0;  // the base's largest distance from its start
};

// The robot stands 0.5 s (it settles from the stand pose, the base moving 3 cm back), then trots
// 1.25 s forward at 0.1 m/s and 1.25 s back, with the arm on `target` from the start. The hand
// is judged from where it was at 0.5 s.
WalkAroundTheHand walkAroundTheHand(control::ArmTarget target) {
  sim::Simulation sim(kModels + "/scenes/flat.xml", sim::SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  TrotController controller(robot(), TrotConfig{});
  controller.reset(sim.state());
  model::MjDataPtr scratch = model::makeData(&robot().mj());
  Eigen::Vector3d hand0 = Eigen::Vector3d::Zero();
  Eigen::Vector2d base0 = Eigen::Vector2d::Zero();
  control::JointCommand command;
  control::OperatorCommand op = trottingForward(0.0);
  op.arm_target = target;
  WalkAroundTheHand out;
  while (sim.time_s() < 3.0 - 1e-9) {
    const double t_s = sim.time_s();
    if (std::abs(t_s - 0.5) < 1e-9) {
      hand0 = simulatedHand_m(sim, scratch.get());
      base0 = sim.state().q.head<2>();
    }
    op.base_velocity = Eigen::Vector3d(t_s < 0.5 ? 0.0 : t_s < 1.75 ? 0.1 : -0.1, 0.0, 0.0);
    controller.compute(sim.state(), op, command);
    EXPECT_TRUE(command.tau_ff_Nm.allFinite());
    if (!sim.stepControlPeriod(command)) {
      ADD_FAILURE() << sim.counters().fall_reason;
      break;
    }
    if (t_s < 0.5) continue;
    out.hand_dev_max_m =
        std::max(out.hand_dev_max_m, (simulatedHand_m(sim, scratch.get()) - hand0).norm());
    out.base_travel_max_m =
        std::max(out.base_travel_max_m, (sim.state().q.head<2>() - base0).norm());
  }
  EXPECT_EQ(controller.counters().qp_fallback_ticks, 0);
  EXPECT_EQ(controller.counters().torque_saturated_ticks, 0);
  EXPECT_EQ(controller.counters().friction_violation_ticks, 0);
  return out;
}

TEST(TrotControllerTest, ChickenHeadHoldsTheHandAtItsWorldPointWhileTheBaseTrots) {
  const WalkAroundTheHand world = walkAroundTheHand(control::ArmTarget::World);
  EXPECT_GT(world.base_travel_max_m, 0.08);  // the base walked away from the hand and back
  EXPECT_LT(world.hand_dev_max_m, 0.01);     // while the hand stayed within 1 cm
  // The same walk with the arm held at its joint angles carries the hand with the base.
  const WalkAroundTheHand joints = walkAroundTheHand(control::ArmTarget::Joints);
  EXPECT_GT(joints.hand_dev_max_m, 0.08);
}

struct StepUp {
  bool fell = false;
  int riser_hits = 0;           // touchdown events 4
  int front_feet_on_tread = 0;  // front feet that stood on the 0.1 m tread (sensed, in stance)
  // The lowest swing apex above the floor of the swings from the floor to the floor (a flat
  // swing rises 0.08 m there) that lifted off after the first hit; 1 with none.
  double raised_apex_min_m = 1.0;
  // The first hit's foot, from the hit to its landing: how far its reference backed off (along
  // x), its reference's height above the hit when it came forward past the hit again, and its
  // landing height.
  int hit_foot = -1;
  double retreat_m = 0.0, rise_over_hit_m = -1.0, hit_landing_z_m = -1.0;
  long qp_fallback_ticks = 0, torque_saturated_ticks = 0, friction_violation_ticks = 0;
  // Heap allocations in the ticks after the first: through the restarts, the stepped ground's
  // footholds and the shaped swings.
  std::size_t allocations = 0;
  // Ticks whose contact forces hold up less than a third of the robot's weight: the trunk falls.
  int unloaded_ticks = 0;
};

// Blind, from 0.17 m before the first 10 cm riser of stairs10 (front feet at x = 0.83, the riser
// at 1.0), 2.5 s of trotting at 0.2 m/s.
StepUp trotUpTheFirstStep(const TrotConfig& config) {
  TrotRun run("stairs10", 0.6, config);
  auto& [sim, controller, command] = run;
  control::OperatorCommand op = trottingForward(0.2);
  StepUp out;
  std::array<double, control::kNumFeet> liftoff_z{}, apex_z{};
  std::array<bool, control::kNumFeet> was_stance{true, true, true, true};
  std::array<bool, 2> on_tread{};
  Eigen::Vector3d hit_m = Eigen::Vector3d::Zero();
  controller.compute(sim.state(), op, command);
  while (sim.time_s() < 2.5 - 1e-9) {
    {
      test::AllocationScope scope;
      controller.compute(sim.state(), op, command);
      out.allocations += scope.allocations();
    }
    const control::TrackingDiagnostics& d = *controller.tracking();
    double normal_N = 0.0;
    for (int f = 0; f < control::kNumFeet; ++f) normal_N += d.foot_force_N[f].z();
    if (sim.time_s() > 0.2 && normal_N < robot().totalMass_kg() * 9.81 / 3.0) ++out.unloaded_ticks;
    for (int f = 0; f < control::kNumFeet; ++f) {
      if (d.touchdown_event[f] == 4 && out.riser_hits == 0) {
        out.hit_foot = f;
        hit_m = d.foot_pos_m[f];
      }
      if (f == out.hit_foot && out.hit_landing_z_m < -0.5) {
        const Eigen::Vector3d& ref = d.foot_ref_pos_m[f];
        out.retreat_m = std::max(out.retreat_m, hit_m.x() - ref.x());
        if (out.rise_over_hit_m < -0.5 && ref.x() > hit_m.x() + 0.005) {
          out.rise_over_hit_m = ref.z() - hit_m.z();
        }
        if (d.stance[f]) out.hit_landing_z_m = d.foot_pos_m[f].z();
      }
      if (d.touchdown_event[f] == 4) ++out.riser_hits;
      if (was_stance[f] && !d.stance[f]) {
        liftoff_z[f] = d.foot_pos_m[f].z();
        apex_z[f] = liftoff_z[f];
      }
      if (!d.stance[f]) apex_z[f] = std::max(apex_z[f], d.foot_ref_pos_m[f].z());
      // A whole swing that lifted off after the first hit (restarted ones excluded: their own
      // apex is above the hit), from the floor to the floor.
      const bool floor_to_floor =
          liftoff_z[f] > -1.0 && liftoff_z[f] < 0.02 && d.foot_pos_m[f].z() < 0.02;
      if (!was_stance[f] && d.stance[f] && out.riser_hits > 0 && floor_to_floor) {
        out.raised_apex_min_m = std::min(out.raised_apex_min_m, apex_z[f] - liftoff_z[f]);
      }
      if (d.touchdown_event[f] == 4 || out.riser_hits == 0) liftoff_z[f] = -2.0;
      was_stance[f] = d.stance[f];
      if (f < 2 && d.stance[f] && sim.state().foot_contact[f] && d.foot_pos_m[f].z() > 0.085) {
        on_tread[f] = true;  // FL, FR
      }
    }
    if (!sim.stepControlPeriod(command)) {
      out.fell = true;
      break;
    }
  }
  out.front_feet_on_tread = on_tread[0] + on_tread[1];
  out.qp_fallback_ticks = controller.counters().qp_fallback_ticks;
  out.torque_saturated_ticks = controller.counters().torque_saturated_ticks;
  out.friction_violation_ticks = controller.counters().friction_violation_ticks;
  return out;
}

TEST(TrotControllerTest, ARiserHitRestartsTheSwingOverTheRiserAndRaisesTheNextSwings) {
  const StepUp up = trotUpTheFirstStep(TrotConfig{});
  EXPECT_FALSE(up.fell);
  EXPECT_GE(up.riser_hits, 1);  // the 0.08 m swing's toe meets the riser
  // The hit foot backs off (3 cm asked), is well above the hit when it comes forward again, and
  // lands on the tread; then the other front foot gets there too.
  EXPECT_GE(up.hit_foot, 0);
  EXPECT_LT(up.hit_foot, 2);
  EXPECT_GT(up.retreat_m, 0.02);
  EXPECT_GT(up.rise_over_hit_m, 0.06);
  EXPECT_GT(up.hit_landing_z_m, 0.085);
  EXPECT_EQ(up.front_feet_on_tread, 2);
  // Stepped ground from the first hit on: the hind feet, still on the floor, swing 0.14 m high.
  EXPECT_GT(up.raised_apex_min_m, 0.135);
  EXPECT_LT(up.raised_apex_min_m, 1.0);  // and there were such swings
  // The raised swings track relative to the trunk's planned motion: where a calf reached its
  // speed limit, the paper's rows took the foot's acceleration from the trunk, and the feet let
  // it fall (24 ticks below a third of its weight here with stepped_swings_trunk_relative off).
  EXPECT_EQ(up.unloaded_ticks, 0);
  EXPECT_EQ(up.qp_fallback_ticks, 0);
  EXPECT_EQ(up.torque_saturated_ticks, 0);
  EXPECT_EQ(up.friction_violation_ticks, 0);
  EXPECT_EQ(up.allocations, 0u);
}

TEST(TrotControllerTest, AStopOnTheStairsKeepsTheirSwingsRaisedForTheNextStart) {
  // Up the first step as above, then no command for 4 s (longer than stepped_memory_s: the
  // trot stops and stands), then on again: the first swings of the new start are still the
  // stairs' 0.14 m ones, not the flat 0.08 m that met the risers.
  TrotConfig config;
  ASSERT_LT(config.stepped_memory_s, 4.0);
  TrotRun run("stairs10", 0.6, config);
  auto& [sim, controller, command] = run;
  control::OperatorCommand op = trottingForward(0.0);
  const double restart_s = 6.5;
  std::array<bool, control::kNumFeet> was_stance{true, true, true, true};
  std::array<double, control::kNumFeet> liftoff_z{}, apex_z{};
  double restart_apex_min_m = 1e9;  // over the swings that start after the restart
  bool fell = false;
  while (sim.time_s() < restart_s + 0.6 - 1e-9) {
    const double t = sim.time_s();
    op.base_velocity = Eigen::Vector3d(t < 2.5 || t >= restart_s ? 0.2 : 0.0, 0.0, 0.0);
    controller.compute(sim.state(), op, command);
    const control::TrackingDiagnostics& d = *controller.tracking();
    for (int f = 0; f < control::kNumFeet; ++f) {
      if (was_stance[f] && !d.stance[f]) {
        liftoff_z[f] = d.foot_pos_m[f].z();
        apex_z[f] = liftoff_z[f];
      }
      if (!d.stance[f]) apex_z[f] = std::max(apex_z[f], d.foot_ref_pos_m[f].z());
      if (!was_stance[f] && d.stance[f] && t > restart_s && liftoff_z[f] > -1.0) {
        restart_apex_min_m = std::min(restart_apex_min_m, apex_z[f] - liftoff_z[f]);
      }
      if (t <= restart_s) liftoff_z[f] = -2.0;  // only swings that lift off after the restart
      was_stance[f] = d.stance[f];
    }
    if (!sim.stepControlPeriod(command)) {
      fell = true;
      break;
    }
  }
  EXPECT_FALSE(fell);
  EXPECT_GT(restart_apex_min_m, 0.135);
  EXPECT_LT(restart_apex_min_m, 1.0);  // and there were such swings
}

// What the front feet's searches came to, stepping blind off ledge15's 15 cm ledge.
struct StepOff {
  bool fell = false;
  int searches = 0;        // touchdown_event 2: no contact at a scheduled touchdown
  int ended_on_floor = 0;  // event 3 (the search over) with the foot at the floor's height
  int ended_in_air = 0;    // event 3 with the foot 1 cm or more above it: a stance foot in the air
  int front_feet_on_floor = 0;
};

// From 0.21 m before the edge (front feet at x = 0.39, the edge at 0.6), 2.5 s at 0.2 m/s.
StepOff trotOffTheLedge(const TrotConfig& config) {
  TrotRun run("ledge15", 0.15, config);
  auto& [sim, controller, command] = run;
  const control::OperatorCommand op = trottingForward(0.2);
  StepOff out;
  std::array<bool, 2> on_floor{};
  while (sim.time_s() < 2.5 - 1e-9) {
    const control::RobotState state = sim.state();
    controller.compute(state, op, command);
    const control::TrackingDiagnostics& d = *controller.tracking();
    for (int f = 0; f < 2; ++f) {  // FL, FR
      // The floor is at z = -0.15; a foot standing on it is at about -0.154 m (its reference
      // point).
      if (d.touchdown_event[f] == 2) ++out.searches;
      if (d.touchdown_event[f] == 3)
        ++(d.foot_pos_m[f].z() < -0.14 ? out.ended_on_floor : out.ended_in_air);
      if (d.stance[f] && state.foot_contact[f] && d.foot_pos_m[f].z() < -0.12) on_floor[f] = true;
    }
    if (!sim.stepControlPeriod(command)) {
      out.fell = true;
      break;
    }
  }
  out.front_feet_on_floor = on_floor[0] + on_floor[1];
  return out;
}

TEST(TrotControllerTest, AFrontFootSteppingOffA15cmLedgeSearchesDownUntilItFindsTheFloor) {
  // Blind, the first front foot aims its landing at the platform's height past the edge, finds
  // nothing there, and searches straight down. The search must reach past the ledge's 15 cm and
  // the foot's lag behind its reference, 4-5 cm at the end: with the 0.12 m it had (TrotConfig::
  // late_touchdown_depth_m) and with 0.17, the first search ended above the floor and the foot
  // became a stance foot in the air.
  const StepOff off = trotOffTheLedge(TrotConfig{});
  EXPECT_FALSE(off.fell);
  EXPECT_GE(off.searches, 2);
  EXPECT_EQ(off.ended_in_air, 0);
  EXPECT_GE(off.ended_on_floor, 2);
  EXPECT_EQ(off.front_feet_on_floor, 2);
}

TEST(TrotControllerTest, APushOnTheRampMovesTheSwingsLandingsAlongTheFeetsGround) {
  // Trot up the 20 degree ramp and push the trunk from behind: the MPC replans mid-step and
  // steers the swing feet to their new footholds. Each such move of a landing keeps it on the
  // foot's estimated ground (its rise along the foot's gradient), as the swing's first landing
  // is: a level move aimed a foot moved 10 cm up the ramp 3.6 cm into it (and down one, 3.6 cm
  // above it, where the foot then searched while the CoM ran on).
  TrotRun run("slope20", 0.4, TrotConfig{});
  auto& [sim, controller, command] = run;
  sim.addPush(sim::Push{"trunk", Eigen::Vector3d(120.0, 0.0, 0.0), 4.5, 0.1});
  control::OperatorCommand op = trottingForward(0.3);
  std::array<bool, control::kNumFeet> was_swing{};
  std::array<Eigen::Vector3d, control::kNumFeet> last_target;
  last_target.fill(Eigen::Vector3d::Zero());
  int moves_on_the_ramp = 0;
  double off_ground_max_m = 0.0;
  bool fell = false;
  while (sim.time_s() < 5.5 - 1e-9) {
    controller.compute(sim.state(), op, command);
    const control::TrackingDiagnostics& d = *controller.tracking();
    for (int f = 0; f < control::kNumFeet; ++f) {
      const bool swing = !d.stance[f];
      if (swing && was_swing[f]) {
        const Eigen::Vector3d move = d.foothold_m[f] - last_target[f];
        const Eigen::Vector3d& n = d.ground_normal[f];
        const Eigen::Vector2d gradient = -n.head<2>() / n.z();
        if (move.head<2>().norm() > 0.005 && gradient.norm() > 0.3) {
          ++moves_on_the_ramp;
          off_ground_max_m =
              std::max(off_ground_max_m, std::abs(move.z() - gradient.dot(move.head<2>())));
        }
      }
      was_swing[f] = swing;
      last_target[f] = d.foothold_m[f];
    }
    if (!sim.stepControlPeriod(command)) {
      fell = true;
      break;
    }
  }
  EXPECT_FALSE(fell);
  EXPECT_GE(moves_on_the_ramp, 2);  // the push moved landings of feet standing on the ramp
  EXPECT_LT(off_ground_max_m, 1e-6);
}

TEST(TrotControllerTest, SteppingBackAndSidewaysOffTheRampsFootReadsNoSideSlope) {
  // slope20's ground has no side slope anywhere: its ramps rise along x only. The trot walks its
  // front feet onto the ramp, then back off it and sideways at once, as a random operator did:
  // each foot's ground must stay about level across the heading. Read along the step's own
  // direction, the height a front foot came down off the ramp was a side slope (in a random
  // operator's run, 8 deg: its cone tilted 17 deg sideways on the level floor, and the trunk
  // dropped 13 cm).
  // The ramp's foot at x = 1.0 m, ahead of the front feet.
  TrotRun run("slope20", 0.7, TrotConfig{});
  auto& [sim, controller, command] = run;
  control::OperatorCommand op = trottingForward(0.2);
  double front_x_max_m = 0.0, front_x_last_m = 0.0;  // the front feet's furthest, and at the end
  double side_tilt_max_rad = 0.0, cone_side_tilt_max_rad = 0.0;
  while (sim.time_s() < 6.0 - 1e-9) {
    if (sim.time_s() >= 2.0) op.base_velocity = Eigen::Vector3d(-0.2, 0.1, 0.0);
    controller.compute(sim.state(), op, command);
    const control::TrackingDiagnostics& d = *controller.tracking();
    for (int f = 0; f < control::kNumFeet; ++f) {
      const Eigen::Vector3d& n = d.ground_normal[f];
      side_tilt_max_rad = std::max(side_tilt_max_rad, std::abs(std::atan2(n.y(), n.z())));
      const Eigen::Vector3d& axis = controller.stack().footCone(f).normal;
      cone_side_tilt_max_rad =
          std::max(cone_side_tilt_max_rad, std::abs(std::atan2(axis.y(), axis.z())));
      if (f < 2) front_x_max_m = std::max(front_x_max_m, d.foot_pos_m[f].x());
      if (f < 2)
        front_x_last_m =
            f == 0 ? d.foot_pos_m[f].x() : std::max(front_x_last_m, d.foot_pos_m[f].x());
    }
    ASSERT_TRUE(sim.stepControlPeriod(command)) << sim.counters().fall_reason;
  }
  EXPECT_GT(front_x_max_m, 1.15);  // the front feet stood on the ramp
  EXPECT_LT(front_x_last_m, 1.0);  // and came back off it, onto the floor
  // Measured 0.056 rad for the ground, 0.084 for the friction cone's axis (which the HQP uses):
  // across the ramp's foot the feet's footholds straddle the fold, and the plane's side slope,
  // which explains a step's sideways part, takes a little of it. Read along each step, they
  // were 0.154 and 0.223.
  EXPECT_LT(side_tilt_max_rad, 0.08);
  EXPECT_LT(cone_side_tilt_max_rad, 0.12);
  EXPECT_EQ(controller.counters().friction_violation_ticks, 0);
}

// Trots from a stand at x = 0.6 m up the 20 degree ramp and onto its 1.5 m top at 0.45 m/s
// asked, for 8.6 s; over the last second (on the top): the CoM's mean speed, the speed limit the
// trot reported, how far its shaped command went past that limit (m/s) and the base's x range.
struct TopCrossing {
  bool fell = false;
  double speed_m_s = 0.0;
  double limit_m_s = std::numeric_limits<double>::infinity();
  double over_m_s = -std::numeric_limits<double>::infinity();
  double x_min_m = std::numeric_limits<double>::infinity();
  double x_max_m = -std::numeric_limits<double>::infinity();
};
TopCrossing crossTheTop(const TrotConfig& config) {
  TrotRun run("slope20", 0.6, config);
  auto& [sim, controller, command] = run;
  const control::OperatorCommand op = trottingForward(0.45);
  TopCrossing top;
  const double end_s = 8.6, window_s = 1.0;
  while (sim.time_s() < end_s - 1e-9) {
    controller.compute(sim.state(), op, command);
    const control::TrackingDiagnostics& d = *controller.tracking();
    if (sim.time_s() >= end_s - window_s) {
      top.limit_m_s = d.base_speed_limit_m_s;
      top.over_m_s = std::max(top.over_m_s, d.base_vel_cmd.head<2>().norm() - top.limit_m_s);
      top.speed_m_s += d.com_vel_m_s.head<2>().norm() * sim.controlPeriod_s() / window_s;
      top.x_min_m = std::min(top.x_min_m, sim.state().q[0]);
      top.x_max_m = std::max(top.x_max_m, sim.state().q[0]);
    }
    if (!sim.stepControlPeriod(command)) {
      top.fell = true;
      break;
    }
  }
  return top;
}

TEST(TrotControllerTest, AcrossTheTopOfARampTheSpeedIsHeldToWhatTheSlopeLetsItBrake) {
  // Asked for 0.45 m/s, the trot climbs the 20 degree ramp (no limit while the ground rises
  // ahead) and then, on the level top, remembers the ramp: its command is held to 1.13 x 2 h
  // tan(atan(0.45) - 20 deg) / T, about 0.3 m/s (plan/slope_speed_limit.h), with the trot's own h
  // (its stand pose's CoM height) and T (0.25 s). Near atan(mu) the bound is steep in the
  // slope, 0.07 m/s a degree: the plane read the ramp to within half a degree.
  const TopCrossing held = crossTheTop(TrotConfig{});
  ASSERT_FALSE(held.fell);
  EXPECT_GT(held.x_min_m, 2.35);  // all four feet on the top (its edges at x = 2.1 and 3.6 m)
  EXPECT_LT(held.x_max_m, 3.35);
  const plan::LipMpcParams mpc = TrotController(robot(), TrotConfig{}).stack().mpc().params();
  const auto bound_m_s = [&](double slope_deg) {
    return 1.13 * 2.0 * mpc.com_height_m * std::tan(std::atan(0.45) - slope_deg * M_PI / 180.0) /
           mpc.step_duration_s;
  };
  EXPECT_GT(held.limit_m_s, bound_m_s(20.5));
  EXPECT_LT(held.limit_m_s, bound_m_s(19.5));
  EXPECT_LE(held.over_m_s, 1e-9);
  EXPECT_LT(held.speed_m_s, held.limit_m_s + 0.02);
  // Without the limit the same crossing runs at about the 0.45 m/s asked.
  TrotConfig unlimited;
  unlimited.slope_speed_allowance = 100.0;
  const TopCrossing free = crossTheTop(unlimited);
  ASSERT_FALSE(free.fell);
  EXPECT_GT(free.speed_m_s, held.limit_m_s + 0.08);
}

TEST(TrotControllerTest, RefusesAChordOrLookAheadRunThatCouldBeNoRunAtAll) {
  // A foot's chord and its look-ahead divide their rise by their run along the heading.
  TrotConfig config;
  config.foot_slope_min_step_m = 0.0;
  expectRefusedNaming(config, "foot_slope_min_step_m", "0");
  config = TrotConfig{};
  config.foot_ahead_min_m = -0.1;
  expectRefusedNaming(config, "foot_ahead_min_m", "-0.1");
}

TEST(TrotControllerTest, RefusesASlopeSpeedLimitNamingTheTrotsOwnField) {
  TrotConfig config;
  config.slope_speed_allowance = -1.0;
  expectRefusedNaming(config, "slope_speed_allowance", "-1");
  config = TrotConfig{};
  config.slope_memory_m = std::numeric_limits<double>::quiet_NaN();
  expectRefusedNaming(config, "slope_memory_m", "nan");
  config = TrotConfig{};
  config.slope_level_rad = -0.1;
  expectRefusedNaming(config, "slope_level_rad", "-0.1");
}

TEST(TrotControllerTest, RefusesASwingCorrectionThatWouldEndPastTheHorizontalMove) {
  // A push correction begun at retarget_max_phase must have 0.1 of the swing left before the
  // horizontal move ends, or it would move the foot sideways in its last few ticks.
  TrotConfig config;
  config.swing.horizontal_end_phase = 0.75;
  config.retarget_max_phase = 0.7;
  expectRefusedNaming(config, "retarget_max_phase", "0.7");
  config.retarget_max_phase = 0.65;
  EXPECT_NO_THROW(TrotController(robot(), config));
}

TEST(TrotControllerTest, RefusesARiserRestartThatNoSwingCouldRun) {
  // The restart's retreat must end inside the horizontal move, or SwingTrajectory would refuse
  // it and a riser hit would silently go unanswered.
  TrotConfig config;
  config.riser_retreat_phase = config.swing.horizontal_end_phase;
  expectRefusedNaming(config, "riser_retreat_phase", "0.85");
  config = TrotConfig{};
  config.riser_retry_duration_s = 0.0;
  EXPECT_THROW(TrotController(robot(), config), std::invalid_argument);
  config = TrotConfig{};
  config.riser_hit_min_phase = config.early_touchdown_min_phase;
  EXPECT_THROW(TrotController(robot(), config), std::invalid_argument);
}

TEST(TrotControllerTest, RefusesAnApexPhaseNoSwingCouldRun) {
  // SwingTrajectory refuses an apex_phase_min outside [0.1, 0.5]: every lift-off would be refused.
  TrotConfig config;
  config.swing_apex_phase_min = 0.6;
  expectRefusedNaming(config, "swing_apex_phase_min", "0.6");
  config.swing_apex_phase_min = 0.05;
  EXPECT_THROW(TrotController(robot(), config), std::invalid_argument);
  config.swing_apex_phase_min = 0.5;
  EXPECT_NO_THROW(TrotController(robot(), config));
}

TEST(TrotControllerTest, RefusesAZmpRollTheMpcWouldRefuseAtEveryReplan) {
  // LipMpc refuses a roll outside [0, 1] as invalid input and keeps its plan: the trot would
  // walk on a stale plan without a word.
  TrotConfig config;
  config.zmp_roll = 1.5;
  expectRefusedNaming(config, "zmp_roll", "1.5");
  config.zmp_roll = -0.1;
  EXPECT_THROW(TrotController(robot(), config), std::invalid_argument);
  config.zmp_roll = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TrotController(robot(), config), std::invalid_argument);
  config.zmp_roll = 0.5;
  EXPECT_NO_THROW(TrotController(robot(), config));
}

TEST(TrotControllerTest, TickAllocatesNothingThroughLiftOffsTouchdownsAndReplans) {
  sim::Simulation sim(kModels + "/scenes/flat.xml", sim::SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  TrotController controller(robot(), TrotConfig{});
  controller.reset(sim.state());
  control::JointCommand command;
  control::OperatorCommand op;
  op.base_velocity = Eigen::Vector3d(0.2, 0.0, 0.3);
  op.arm_target = control::ArmTarget::World;  // the IK and the arm's base-velocity governor too
  op.ee_twist << 0.01, 0.0, 0.0, 0.0, 0.0, 0.0;
  controller.compute(sim.state(), op, command);
  ASSERT_TRUE(sim.stepControlPeriod(command));
  long touchdowns = 0;
  std::size_t allocations = 0;
  // 0.8 s: more than a gait period, so every foot lifts off and lands, and the MPC replans.
  for (int i = 0; i < 400; ++i) {
    {
      test::AllocationScope scope;
      controller.compute(sim.state(), op, command);
      allocations += scope.allocations();
    }
    for (int f = 0; f < control::kNumFeet; ++f) {
      touchdowns += controller.tracking()->scheduled_touchdown[f] ? 1 : 0;
    }
    ASSERT_TRUE(sim.stepControlPeriod(command));
  }
  EXPECT_GE(touchdowns, 4);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace quadarm::wbc
