#include "quadarm/wbc/trot_stack.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "quadarm/wbc/clamp_norm.h"
#include "quadarm/wbc/yaw.h"

namespace quadarm::wbc {

using control::kFirstArmJoint;
using control::kNumArmJoints;
using control::kNumFeet;

namespace {

constexpr int kLevelSafeSet = 0;
constexpr int kLevelSwingArm = 1;
constexpr int kLevelOrientation = 2;
constexpr int kLevelMomentum = 3;
// A step shorter than this (m) is in place: its direction is the heading's.
constexpr double kStepInPlace_m = 0.01;

// The base's yaw rate (world z of its angular velocity); qvel[3:6] is in the base frame.
double baseYawRate_rad_s(const model::RobotDynamics& dyn) {
  const mjtNum* w = dyn.mjdata().qvel + 3;
  return (dyn.base_R * Eigen::Vector3d(w[0], w[1], w[2])).z();
}

// The CoM's height above the mean foot height at the model's stand pose (m).
double standComHeight_m(const model::RobotModel& model) {
  model::RobotDynamics dyn(model);
  dyn.update(model::withUnitQuaternion(model.standPose()), model::VectorV::Zero());
  double feet_z_m = 0.0;
  for (int f = 0; f < kNumFeet; ++f) feet_z_m += dyn.foot_pos_m[f].z() / kNumFeet;
  return dyn.com_pos_m.z() - feet_z_m;
}

plan::LipMpcParams mpcParamsFor(const model::RobotModel& model, const TrotConfig& config) {
  plan::LipMpcParams p = config.mpc;
  p.step_duration_s = 0.5 * config.gait.period_s;  // a trot steps twice per period
  if (config.com_height_from_stand) p.com_height_m = standComHeight_m(model);
  return p;
}

// Throws std::invalid_argument "TrotConfig.<field>: expected <expected>, got <got>" unless ok
// and got is finite.
void require(bool ok, const char* field, const char* expected, double got) {
  if (ok && std::isfinite(got)) return;
  std::ostringstream msg;
  msg << "TrotConfig." << field << ": expected " << expected << ", got " << got;
  throw std::invalid_argument(msg.str());
}

plan::SlopeSpeedLimitParams slopeSpeedParamsFor(const TrotConfig& config,
                                                const plan::LipMpcParams& mpc) {
  // Refused here, so that the error names the trot's own fields.
  require(config.slope_speed_allowance > 0.0, "slope_speed_allowance", "> 0",
          config.slope_speed_allowance);
  require(config.slope_speed_min_m_s > 0.0, "slope_speed_min_m_s", "> 0 m/s",
          config.slope_speed_min_m_s);
  require(config.slope_memory_m > 0.0, "slope_memory_m", "> 0 m", config.slope_memory_m);
  require(config.slope_level_rad >= 0.0, "slope_level_rad", ">= 0 rad", config.slope_level_rad);
  plan::SlopeSpeedLimitParams p;
  p.mu = config.friction.mu;
  p.com_height_m = mpc.com_height_m;
  p.step_duration_s = mpc.step_duration_s;
  p.allowance = config.slope_speed_allowance;
  p.speed_min_m_s = config.slope_speed_min_m_s;
  p.memory_m = config.slope_memory_m;
  p.level_rad = config.slope_level_rad;
  return p;
}

}  // namespace

TrotConfig::TrotConfig() {
  regularisation.force_continuity = 0.98;
  contact_velocity_gain_1_s = 50.0;
  friction.mu = 0.45;
  friction.facets = kMaxFrictionFacets;
}

TrotStack::TrotStack(const model::RobotModel& model, const TrotConfig& config)
    : config_(config),
      gait_(config_.gait),
      mpc_(mpcParamsFor(model, config_)),
      slope_speed_(slopeSpeedParamsFor(config_, mpc_.params())),
      swing_{plan::SwingTrajectory(config_.swing), plan::SwingTrajectory(config_.swing),
             plan::SwingTrajectory(config_.swing), plan::SwingTrajectory(config_.swing)},
      terrain_(config_.terrain),
      safe_set_(config_.safe_set),
      arm_(model, config_.arm) {
  if (!(config_.retarget_max_phase <= config_.swing.horizontal_end_phase - 0.1)) {
    std::ostringstream msg;
    msg << "TrotConfig.retarget_max_phase: expected at most swing.horizontal_end_phase - 0.1 = "
        << config_.swing.horizontal_end_phase - 0.1 << ", got " << config_.retarget_max_phase;
    throw std::invalid_argument(msg.str());
  }
  // A riser hit's restart must be a swing SwingTrajectory accepts, or no restart would happen.
  require(config_.riser_retry_duration_s > 0.0, "riser_retry_duration_s", "> 0 s",
          config_.riser_retry_duration_s);
  require(config_.riser_retreat_m > 0.0, "riser_retreat_m", "> 0 m", config_.riser_retreat_m);
  require(config_.riser_retreat_phase > 0.0 &&
              config_.riser_retreat_phase < config_.swing.horizontal_end_phase,
          "riser_retreat_phase", "in (0, swing.horizontal_end_phase)", config_.riser_retreat_phase);
  require(config_.riser_retry_height_m >= 0.0, "riser_retry_height_m", ">= 0 m",
          config_.riser_retry_height_m);
  require(config_.stepped_swing_height_m >= 0.0, "stepped_swing_height_m", ">= 0 m",
          config_.stepped_swing_height_m);
  // Above 0: the lift-off's own contact (sensed a tick late) would restart every swing.
  require(config_.riser_hit_min_phase > 0.0 &&
              config_.riser_hit_min_phase < config_.early_touchdown_min_phase,
          "riser_hit_min_phase", "in (0, early_touchdown_min_phase)", config_.riser_hit_min_phase);
  require(config_.riser_landing_past_hit_m >= 0.0, "riser_landing_past_hit_m", ">= 0 m",
          config_.riser_landing_past_hit_m);
  require(config_.riser_rise_min_m >= 0.0, "riser_rise_min_m", ">= 0 m", config_.riser_rise_min_m);
  require(config_.stepped_descent_aim_m >= 0.0, "stepped_descent_aim_m", ">= 0 m",
          config_.stepped_descent_aim_m);
  require(config_.step_rise_min_m > 0.0, "step_rise_min_m", "> 0 m", config_.step_rise_min_m);
  // A chord's and a look-ahead's run along the heading divide their rise (stepGradient).
  require(config_.foot_slope_min_step_m > kStepInPlace_m, "foot_slope_min_step_m",
          "> 0.01 m (a step in place)", config_.foot_slope_min_step_m);
  require(config_.foot_ahead_min_m > 0.0, "foot_ahead_min_m", "> 0 m", config_.foot_ahead_min_m);
  require(config_.step_slope_min_rad > 0.0 && config_.step_slope_min_rad < 1.5,
          "step_slope_min_rad", "in (0, 1.5) rad", config_.step_slope_min_rad);
  require(config_.stepped_memory_s >= 0.0, "stepped_memory_s", ">= 0 s", config_.stepped_memory_s);
  // LipMpcInput's range: outside it every replan would be refused and the plan kept.
  require(config_.zmp_roll >= 0.0 && config_.zmp_roll <= 1.0, "zmp_roll", "in [0, 1]",
          config_.zmp_roll);
  require(config_.swing_apex_phase_min >= 0.1 && config_.swing_apex_phase_min <= 0.5,
          "swing_apex_phase_min", "in [0.1, 0.5]", config_.swing_apex_phase_min);
  arm_q_ref_ = Eigen::VectorXd::Zero(kNumArmJoints);
  arm_qd_ref_ = Eigen::VectorXd::Zero(kNumArmJoints);
  swing_task_ = makeTask("swing_feet", kSwingFootRows, 0);
  arm_task_ = makeTask("arm_hold", kNumArmJoints, 0);
}

std::vector<qp::Task> TrotStack::makeLevels() const {
  return {makeTask("safe_set", 0, kSafeSetRows),
          qp::stackTasks("swing_feet_arm", {swing_task_, arm_task_}),
          makeTask("base_orientation", kOrientationRows, 0),
          makeTask("momentum", kMomentumRows, 0)};
}

void TrotStack::reset(const model::RobotDynamics& dyn, const model::VectorQ& q) {
  t_s_ = 0.0;
  gait_.reset();
  terrain_.reset(dyn.foot_pos_m);
  for (int f = 0; f < kNumFeet; ++f) {
    foot_ground_[f] = FootGround{dyn.foot_pos_m[f], dyn.foot_pos_m[f], Eigen::Vector2d::Zero(),
                                 plan::FootFrictionCone{}};
  }
  history_.reset(dyn.foot_pos_m);
  ground_a_m_ = terrain_.heightAt(Eigen::Vector2d::Zero());
  ground_gradient_ = terrain_.gradient();
  // The height is the MPC's, set at construction: a reset is also a mode switch, in a tick,
  // and from a state far from the stand pose (a fuzzed one) the measured height was negative.
  com_height_m_ = mpc_.params().com_height_m;
  const double yaw = yawOf(dyn.base_R);
  mpc_.reset(t_s_, dyn.com_pos_m, yaw);
  yaw_ref_rad_ = yaw;
  yaw_rate_ref_rad_s_ = 0.0;
  command_.setZero();
  shaped_command_.setZero();
  velocity_bias_.setZero();
  have_plan_ = false;
  previous_plan_command_.setZero();
  com_ref_ = PointReference{};
  com_ref_.pos_m = dyn.com_pos_m;
  orientation_ref_ = PoseReference{};
  orientation_ref_.R = terrainOrientation(yaw);
  for (int f = 0; f < kNumFeet; ++f) {
    foot_ref_[f] = PointReference{};
    foot_ref_[f].pos_m = dyn.foot_pos_m[f];
    swing_[f].start(dyn.foot_pos_m[f], dyn.foot_pos_m[f], gait_.schedule().swingDuration_s());
  }
  scheduled_touchdown_.fill(false);
  com_rows_on_ = false;
  correction_.fill(SwingCorrections{});
  touchdown_.fill(TouchdownState{});
  touchdown_event_.fill(0);
  retry_.fill(RiserRetry{});
  swing_trunk_relative_.fill(false);
  stepped_s_ = 0.0;
  stepped_down_ = false;
  slope_speed_.reset();
  speed_limit_m_s_ = slope_speed_.limit_m_s();
  ticks_since_plan_ = 0;
  mid_step_replans_ = 0;
  arm_.reset(dyn, q);
  arm_q_ref_ = arm_.qRef_rad();
  arm_qd_ref_.setZero();
  heading_ = HeadingFrame{
      Eigen::Vector3d(dyn.base_pos_m.x(), dyn.base_pos_m.y(), groundAt(dyn.base_pos_m.head<2>())),
      yaw};
  ee_pos_m_ = dyn.ee_pos_m;
  ee_R_ = dyn.ee_R;
  com_pos_m_ = dyn.com_pos_m;
  com_vel_m_s_ = dyn.com_vel_m_s;
  base_pos_m_ = dyn.base_pos_m;
  base_R_ = dyn.base_R;
}

double TrotStack::forceBoundScale(double ramp) const {
  // The gait's ramp runs from 1/n to 1; the bound runs from just above the normal-force minimum
  // to the full f_max, so that a lifting foot carries almost nothing at its last stance tick.
  const double n = std::max(1, config_.gait.contact_ramp_ticks);
  const double floor = std::min(1.0, 1.5 * config_.friction.f_min_N / config_.friction.f_max_N);
  if (n <= 1.0 || ramp >= 1.0) return 1.0;
  const double r = std::clamp((ramp - 1.0 / n) / (1.0 - 1.0 / n), 0.0, 1.0);
  return floor + (1.0 - floor) * r;
}

void TrotStack::updateVelocityBias(const model::RobotDynamics& dyn) {
  const double elapsed_s = t_s_ - plan_t_s_;
  // Only over steps in steady state: the same command over this step and the one before (a
  // step that accelerates toward a new command is not an offset to learn).
  const bool steady = plan_command_.squaredNorm() > 0.0 && command_ == plan_command_ &&
                      previous_plan_command_ == plan_command_;
  previous_plan_command_ = plan_command_;
  if (!have_plan_ || !steady || elapsed_s < 0.5 * gait_.schedule().stanceDuration_s()) return;
  // The step's mean velocity in the heading frame it was planned in.
  const Eigen::Vector2d v_world = (dyn.com_pos_m - plan_com_m_).head<2>() / elapsed_s;
  const Eigen::Vector2d v_heading = Eigen::Rotation2Dd(-plan_yaw_rad_).toRotationMatrix() * v_world;
  double dyaw = yawOf(dyn.base_R) - plan_yaw_rad_;
  dyaw = std::atan2(std::sin(dyaw), std::cos(dyaw));
  Eigen::Vector3d error;
  error << plan_command_.head<2>() - v_heading, plan_command_.z() - dyaw / elapsed_s;
  // An offset is small: a larger error is a transient (a push, a stop), not one to learn.
  if (error.head<2>().norm() > config_.velocity_feedback_max_error_m_s) return;
  velocity_bias_ += config_.velocity_feedback_gain * error;
  for (int i = 0; i < 3; ++i) {
    velocity_bias_[i] =
        std::clamp(velocity_bias_[i], -config_.velocity_bias_max[i], config_.velocity_bias_max[i]);
  }
}

void TrotStack::replan(const model::RobotDynamics& dyn) {
  if (!plan::fillContactsFromGait(gait_, mpc_in_)) return;
  updateVelocityBias(dyn);
  mpc_in_.t_s = t_s_;
  mpc_in_.com_pos_m = dyn.com_pos_m;
  mpc_in_.com_vel_m_s = dyn.com_vel_m_s;
  for (int f = 0; f < kNumFeet; ++f) mpc_in_.foot_pos_m[f] = dyn.foot_pos_m[f];
  const bool commanded = command_.squaredNorm() > 0.0;
  mpc_in_.command = commanded ? Eigen::Vector3d(command_ + velocity_bias_) : command_;
  // The bias too: learned on the way up (up to 0.08 m/s), it carried the trot onto the top at
  // 0.45 m/s on a 0.4 m/s command. This cut is not shaped (at most the bias's 0.08 m/s in one
  // replan), and the bias goes on learning while it is cut, so it may still hold 0.08 m/s
  // when the limit is forgotten. Cutting the bias itself to what the limit let through (an
  // anti-windup) was measured and dropped: slope20 slid 2.7-3.5 cm (docs/wbc.md).
  clampNorm(speedLimit_m_s(mpc_in_.command.head<2>()), mpc_in_.command.head<2>());
  mpc_in_.heading_yaw_rad = yaw_ref_rad_;
  mpc_in_.zmp_roll = config_.zmp_roll;
  mpc_.replan(mpc_in_);  // on a failed QP the MPC holds its ZMP (no stepping on): still safe
  have_plan_ = true;
  plan_t_s_ = t_s_;
  plan_yaw_rad_ = yawOf(dyn.base_R);
  plan_com_m_ = dyn.com_pos_m;
  plan_command_ = command_;
  ticks_since_plan_ = 0;
}

void TrotStack::replanAfterDisturbance(const model::RobotDynamics& dyn) {
  replan(dyn);
  ++mid_step_replans_;
  for (int f = 0; f < kNumFeet; ++f) {
    const plan::FootGait& g = gait_.foot(f);
    SwingCorrections& c = correction_[f];
    if (g.stance || touchdown_[f].early_ticks > 0 || retry_[f].ticks > 0 ||
        c.count == kMaxSwingCorrections || g.swing_phase > config_.retarget_max_phase) {
      continue;
    }
    // The MPC plans in the horizontal plane; the moved landing stays on the foot's estimated
    // ground, as the swing's first one (a correction kept level aimed 3.6 cm above a 20 deg
    // down-ramp per 10 cm forward: the foot searched for it while the CoM ran on downhill).
    Eigen::Vector3d delta = mpc_.foothold_m(f) - swing_[f].foothold_m() - c.total_m();
    delta.z() = foot_ground_[f].gradient.dot(delta.head<2>());
    c.items[c.count++] = SwingCorrection{delta, g.swing_phase};
  }
}

double TrotStack::swingPhase(int foot) const {
  const RiserRetry& r = retry_[foot];
  if (r.ticks == 0) return gait_.foot(foot).swing_phase;
  return std::min(1.0, r.ticks * config_.control_dt_s / config_.riser_retry_duration_s);
}

bool TrotStack::startRiserRetry(int foot, const Eigen::Vector3d& hit_m) {
  // Where the swing was going, with its corrections; along its step (or the heading).
  Eigen::Vector3d land = swing_[foot].foothold_m() + correction_[foot].total_m();
  const Eigen::Vector2d along = stepDirection(land.head<2>() - swing_[foot].liftoff_m().head<2>());
  // Clear of the riser: a foot landing just past its edge slips off it.
  const double past_m = along.dot(land.head<2>() - hit_m.head<2>());
  if (past_m < config_.riser_landing_past_hit_m) {
    land.head<2>() += along * (config_.riser_landing_past_hit_m - past_m);
  }
  // The riser is at least as high as the hit: the foot comes down onto it or lands early.
  land.z() = std::max(land.z(), hit_m.z());
  plan::SwingShape shape;
  shape.swing_height_m = config_.riser_retry_height_m;
  shape.retreat_m = -config_.riser_retreat_m * along;
  shape.retreat_phase = config_.riser_retreat_phase;
  if (!swing_[foot].start(hit_m, land, config_.riser_retry_duration_s, shape)) return false;
  swing_trunk_relative_[foot] = config_.stepped_swings_trunk_relative;
  correction_[foot] = SwingCorrections{};
  retry_[foot].ticks = 1;
  retry_[foot].left_contact = false;
  ++retry_[foot].count;
  // A hit above the foot's tread is a riser: stepped ground, going up. A scuff at the tread's
  // own height (a toe grazing the edge it steps off, on the way down) changes neither.
  if (hit_m.z() > foot_ground_[foot].foothold_m.z() + config_.riser_rise_min_m) {
    stepped_s_ = config_.stepped_memory_s;
    stepped_down_ = false;
  }
  return true;
}

Eigen::Vector2d TrotStack::headingDirection() const {
  return Eigen::Vector2d(std::cos(yaw_ref_rad_), std::sin(yaw_ref_rad_));
}

Eigen::Vector2d TrotStack::worldFromHeading(const Eigen::Vector2d& v) const {
  return Eigen::Rotation2Dd(yaw_ref_rad_).toRotationMatrix() * v;
}

Eigen::Vector2d TrotStack::runDirection(const Eigen::Vector2d& step_m) const {
  const Eigen::Vector2d heading = headingDirection();
  return step_m.dot(heading) < -kStepInPlace_m ? Eigen::Vector2d(-heading) : heading;
}

Eigen::Vector2d TrotStack::stepDirection(const Eigen::Vector2d& step_m) const {
  const double length_m = step_m.norm();
  if (length_m < kStepInPlace_m) return headingDirection();
  return step_m / length_m;
}

bool TrotStack::isTreadStep(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m) const {
  const double rise_m = std::abs(to_m.z() - from_m.z());
  const double length_m = (to_m - from_m).head<2>().norm();
  return rise_m >= config_.step_rise_min_m &&
         rise_m >= std::tan(config_.step_slope_min_rad) * length_m;
}

PointReference TrotStack::swingReference(int foot) const {
  const double phase = swingPhase(foot);
  const plan::SwingSample s = swing_[foot].sample(phase);
  PointReference r{s.pos_m, s.vel_m_s, s.acc_m_s2};
  const SwingCorrections& cs = correction_[foot];
  for (int i = 0; i < cs.count; ++i) {
    const SwingCorrection& c = cs.items[i];
    // delta * blend(u), u = (phase - phase0) / (end - phase0), with d phase / dt = 1 / T_swing:
    // done by the swing's horizontal end phase, so that the foot comes down the rest of its way
    // vertically.
    const double span = config_.swing.horizontal_end_phase - c.phase0;  // >= 0.1 (constructor)
    const plan::Blend b = plan::quinticBlend((phase - c.phase0) / span);
    const double rate = 1.0 / (span * swing_[foot].duration_s());  // du/dt
    r.pos_m += c.delta_m * b.s;
    r.vel_m_s += c.delta_m * (b.ds * rate);
    r.acc_m_s2 += c.delta_m * (b.dds * rate * rate);
  }
  return r;
}

Eigen::Vector3d TrotStack::SwingCorrections::total_m() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i) sum += items[i].delta_m;
  return sum;
}

void TrotStack::updateContacts(const model::RobotDynamics& dyn, const control::RobotState& state,
                               const control::OperatorCommand& op, const VectorY* last,
                               Contacts& contacts) {
  // The normal forces the feet were asked for, two ticks back: what the sensor's reading, one
  // control period old, answers.
  for (int f = 0; f < kNumFeet; ++f) {
    asked_fz_N_[1][f] = asked_fz_N_[0][f];
    asked_fz_N_[0][f] = last != nullptr ? VarLayout::force(*last, f).dot(contacts.normal[f]) : 0.0;
  }
  // The command the gait and the MPC follow: the operator's, with its acceleration limited, so
  // that a joystick step becomes a ramp the LIP plan can follow without overshooting.
  // With a world-fixed hand target, only as fast as the arm can follow (ArmTarget).
  Eigen::Vector3d target = op.base_velocity.allFinite()
                               ? arm_.governBaseVelocity(dyn, yaw_ref_rad_, op.base_velocity)
                               : Eigen::Vector3d::Zero();
  const double dt = config_.control_dt_s;
  // And no faster than the slopes walked let it brake (TrotConfig::slope_speed_allowance).
  if (!(stepped_s_ > 0.0)) {
    slope_speed_.update(ground_gradient_, dyn.com_vel_m_s.head<2>().norm(), dt);
  }
  speed_limit_m_s_ = speedLimit_m_s(target.head<2>());
  clampNorm(speed_limit_m_s_, target.head<2>());
  for (int i = 0; i < 3; ++i) {
    const double step =
        (i < 2 ? config_.command_acc_max_m_s2 : config_.command_yaw_acc_max_rad_s2) * dt;
    shaped_command_[i] += std::clamp(target[i] - shaped_command_[i], -step, step);
  }
  const Eigen::Vector3d& cmd = shaped_command_;
  const bool commanded = cmd.head<2>().norm() > config_.walk_threshold_m_s ||
                         std::abs(cmd.z()) > config_.walk_threshold_rad_s;
  command_ = commanded ? cmd : Eigen::Vector3d::Zero();
  const bool moving = dyn.com_vel_m_s.head<2>().norm() > config_.stop_speed_m_s ||
                      std::abs(baseYawRate_rad_s(dyn)) > config_.stop_yaw_rate_rad_s;
  const plan::GaitMode before = gait_.mode();
  // The schedule waits for a foot still extending its swing to find the ground, and for a
  // restarted swing to end: on the schedule's last swing tick, where the other swing feet's
  // references are at rest (held mid-swing, a reference stood still with its velocity kept, and
  // the foot's PD pulled it ahead of it).
  bool hold = std::any_of(touchdown_.begin(), touchdown_.end(),
                          [](const TouchdownState& td) { return td.late_ticks > 0; });
  for (int f = 0; f < kNumFeet; ++f) {
    if (retry_[f].ticks == 0 || touchdown_[f].early_ticks > 0 || gait_.foot(f).stance) continue;
    const double retry_left_s = config_.riser_retry_duration_s - retry_[f].ticks * dt;
    const double swing_left_s =
        (1.0 - gait_.foot(f).swing_phase) * gait_.schedule().swingDuration_s();
    hold = hold || (retry_left_s > 0.5 * dt && swing_left_s < 1.5 * dt);
  }
  if (commanded) stepped_s_ = std::max(0.0, stepped_s_ - dt);  // TrotConfig::stepped_memory_s
  gait_.update(commanded || (before != plan::GaitMode::Standing && moving), hold);
  t_s_ += config_.control_dt_s;

  bool need_plan = before == plan::GaitMode::Standing && gait_.mode() != plan::GaitMode::Standing;
  for (int f = 0; f < kNumFeet; ++f) {
    scheduled_touchdown_[f] = gait_.foot(f).touchdown;
    need_plan = need_plan || gait_.foot(f).touchdown;
    // A foot that landed early gave its foothold then; one that has not landed yet gives it when
    // it does (applyTouchdownEvents).
    const bool not_landed =
        state.contact_sensed && !(state.foot_force_N[f] > config_.late_touchdown_force_N);
    if (gait_.foot(f).touchdown && touchdown_[f].early_ticks == 0 && !not_landed) {
      addFoothold(f, dyn.foot_pos_m[f]);
    }
  }
  updateGround();
  ++ticks_since_plan_;
  if (need_plan) {
    replan(dyn);
  } else if (gait_.mode() == plan::GaitMode::Trotting &&
             ticks_since_plan_ > config_.gait.contact_ramp_ticks &&
             (dyn.com_vel_m_s - com_ref_.vel_m_s).head<2>().norm() >
                 config_.replan_velocity_error_m_s) {
    replanAfterDisturbance(dyn);
  }
  if (before != plan::GaitMode::Standing && gait_.mode() == plan::GaitMode::Standing) {
    // Stood still: the yaw reference stops where it is (the last plan may still carry a yaw
    // rate, and no touchdown will replan it).
    mpc_.reset(t_s_, dyn.com_pos_m, yaw_ref_rad_);
  }
  for (int f = 0; f < kNumFeet; ++f) {
    const plan::FootGait& g = gait_.foot(f);
    if (g.liftoff) {
      // The MPC plans in the horizontal plane: the foot lands on the estimated ground.
      Eigen::Vector3d land = mpc_.foothold_m(f);
      const FootGround& fg = foot_ground_[f];
      land.z() = fg.foothold_m.z() + fg.gradient.dot(land.head<2>() - fg.foothold_m.head<2>());
      plan::SwingShape shape;
      shape.swing_height_m =
          stepped_s_ > 0.0 ? config_.stepped_swing_height_m : config_.swing.swing_height_m;
      shape.apex_phase_min = stepped_s_ > 0.0 ? 0.5 : config_.swing_apex_phase_min;
      if (stepped_s_ > 0.0 && stepped_down_) {
        // Going down steps: aim a riser lower, so that the foot finds the next tread in its
        // swing (an early touchdown) instead of searching for it after the schedule's touchdown
        // with the CoM running on over the stance feet behind it.
        land.z() -= config_.stepped_descent_aim_m;
        shape.swing_height_m = config_.swing.swing_height_m;
      }
      swing_[f].start(dyn.foot_pos_m[f], land, gait_.schedule().swingDuration_s(), shape);
      swing_trunk_relative_[f] = config_.stepped_swings_trunk_relative && stepped_s_ > 0.0;
      correction_[f] = SwingCorrections{};
      touchdown_[f] = TouchdownState{};
      retry_[f] = RiserRetry{};
    }
    contacts.stance[f] = g.stance;
    // The cone common to the grounds the foot may stand on (plan/foot_friction_cone.h).
    const FootGround& fg = foot_ground_[f];
    contacts.normal[f] = fg.cone.normal;
    const double half_angle = std::atan(config_.friction.mu) - fg.cone.narrow_rad;
    contacts.mu_scale[f] =
        std::tan(std::max(0.1 * std::atan(config_.friction.mu), half_angle)) / config_.friction.mu;
    contacts.force_max_scale[f] = g.stance ? forceBoundScale(g.contact_ramp) : 0.0;
  }
  applyTouchdownEvents(dyn, state, contacts);
}

void TrotStack::applyTouchdownEvents(const model::RobotDynamics& dyn,
                                     const control::RobotState& state, Contacts& contacts) {
  touchdown_event_.fill(0);
  if (!state.contact_sensed || gait_.mode() == plan::GaitMode::Standing) {
    // Without the sensors a restart's clock would stop, and the schedule wait for it.
    retry_.fill(RiserRetry{});
    return;
  }
  const double n = std::max(1, config_.gait.contact_ramp_ticks);
  const double dt = config_.control_dt_s;
  for (int f = 0; f < kNumFeet; ++f) {
    const plan::FootGait& g = gait_.foot(f);
    TouchdownState& td = touchdown_[f];
    const bool sensed = state.foot_contact[f];
    RiserRetry& retry = retry_[f];
    if (g.stance) retry.ticks = 0;
    if (!g.stance) {
      if (retry.ticks > 0) ++retry.ticks;
      const double phase = swingPhase(f);
      // A restart begins against the riser: only a new contact, after the foot left it, is a
      // new hit.
      if (retry.ticks > 0 && !sensed) retry.left_contact = true;
      const bool new_contact = retry.ticks == 0 || retry.left_contact;
      // A riser: contact in the first half of the swing (past the lift-off's own) restarts it.
      if (td.early_ticks == 0 && sensed && new_contact && phase >= config_.riser_hit_min_phase &&
          phase < config_.early_touchdown_min_phase && retry.count < config_.riser_retries_max &&
          startRiserRetry(f, dyn.foot_pos_m[f])) {
        touchdown_event_[f] = 4;
        continue;
      }
      // Early: contact in the second half of the swing ends it.
      if (td.early_ticks == 0 && sensed && phase >= config_.early_touchdown_min_phase) {
        td.early_ticks = 1;
        td.early_ramp = true;
        touchdown_event_[f] = 1;
        addFoothold(f, dyn.foot_pos_m[f]);
      } else if (td.early_ticks > 0) {
        ++td.early_ticks;
      }
      if (td.early_ticks > 0) {
        contacts.stance[f] = true;
        contacts.force_max_scale[f] = forceBoundScale(std::min(1.0, td.early_ticks / n));
      }
      continue;
    }
    if (td.early_ramp) {
      // In the schedule's stance now: its own ramp restarts at touchdown; keep the early one's.
      const double early = std::min(1.0, (td.early_ticks + 1) / n);
      ++td.early_ticks;
      contacts.force_max_scale[f] = forceBoundScale(std::max(g.contact_ramp, early));
      if (g.contact_ramp >= 1.0) td.early_ramp = false;
      continue;
    }
    // Late: the schedule says stance, the foot has not touched within the grace, and the swing
    // has not yet gone its extra depth. The foot keeps moving down; the gait waits for it.
    const bool extending = td.late_ticks > 0;
    const bool touching = state.foot_force_N[f] > config_.late_touchdown_force_N;
    // Asked to carry load, and nothing pushes back: the foot is in the air.
    const bool unanswered = asked_fz_N_[1][f] > config_.late_touchdown_asked_N && !touching;
    if (g.touchdown && td.early_ticks == 0) td.unsensed_ticks = touching ? 0 : 1;
    if (td.unsensed_ticks > 0 && touching) {
      td.unsensed_ticks = 0;  // landed within the grace: its foothold is known now
      addFoothold(f, dyn.foot_pos_m[f]);
    } else if (td.unsensed_ticks > 0 &&
               (unanswered || td.unsensed_ticks > config_.late_touchdown_grace_ticks ||
                stepped_s_ > 0.0)) {
      td.unsensed_ticks = 0;
      td.late_ticks = 1;
      td.late_depth_m = 0.0;
      td.late_speed_m_s = 0.0;
      touchdown_event_[f] = 2;
    } else if (td.unsensed_ticks > 0) {
      ++td.unsensed_ticks;
    } else if (extending && (touching || td.late_depth_m >= config_.late_touchdown_depth_m)) {
      // Landed (or gave up): the foot is a stance foot where it is; its foothold is known now,
      // and its force bound ramps in from here, not from the schedule's touchdown.
      td.late_ticks = 0;
      td.late_ramp_ticks = 1;
      touchdown_event_[f] = 3;
      addFoothold(f, dyn.foot_pos_m[f], touching);
      replan(dyn);  // the step ended now, not at its scheduled time
    } else if (extending) {
      ++td.late_ticks;
    }
    if (td.late_ticks > 0) {
      td.late_speed_m_s = std::min(config_.late_touchdown_speed_m_s,
                                   td.late_speed_m_s + config_.late_touchdown_acc_m_s2 * dt);
      td.late_depth_m += td.late_speed_m_s * dt;
      contacts.stance[f] = false;
      contacts.force_max_scale[f] = 0.0;
    } else if (td.late_ramp_ticks > 0) {
      const double late = std::min(1.0, td.late_ramp_ticks / n);
      contacts.force_max_scale[f] = forceBoundScale(std::min(g.contact_ramp, late));
      td.late_ramp_ticks = late >= 1.0 ? 0 : td.late_ramp_ticks + 1;
    }
  }
}

Eigen::Matrix<double, 6, 1> TrotStack::plannedTrunkAcceleration(const model::RobotDynamics& dyn,
                                                                const model::VectorV& v) const {
  Eigen::Matrix<double, 6, 1> vdot;
  vdot.head<3>() = comAccelerationCommand(dyn, com_ref_, config_.momentum_gains);
  vdot.tail<3>() = dyn.base_R.transpose() *
                   baseOrientationCommand(dyn, v, orientation_ref_, config_.orientation_gains);
  return vdot;
}

PointReference TrotStack::lateSwingReference(int foot) const {
  const TouchdownState& td = touchdown_[foot];
  PointReference r;
  r.pos_m = swing_[foot].foothold_m() + correction_[foot].total_m();
  r.pos_m.z() -= td.late_depth_m;
  r.vel_m_s = Eigen::Vector3d(0.0, 0.0, -td.late_speed_m_s);
  const bool accelerating = td.late_speed_m_s < config_.late_touchdown_speed_m_s;
  r.acc_m_s2 = Eigen::Vector3d(0.0, 0.0, accelerating ? -config_.late_touchdown_acc_m_s2 : 0.0);
  return r;
}

void TrotStack::updateComReference(const model::RobotDynamics& dyn) {
  if (gait_.mode() != plan::GaitMode::Standing) {
    const plan::ComReference r = mpc_.comReference(t_s_);
    com_ref_.pos_m = r.pos_m;
    com_ref_.vel_m_s = r.vel_m_s;
    com_ref_.acc_m_s2 = r.acc_m_s2;
  } else {
    // Settle over the support polygon's centre: a critically damped filter from where the
    // reference was, so that the end of a trot does not step the reference.
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (int f = 0; f < kNumFeet; ++f) centre += dyn.foot_pos_m[f].head<2>() / kNumFeet;
    const double w = config_.stand_settle_rad_s, dt = config_.control_dt_s;
    const Eigen::Vector2d acc =
        w * w * (centre - com_ref_.pos_m.head<2>()) - 2.0 * w * com_ref_.vel_m_s.head<2>();
    com_ref_.acc_m_s2.head<2>() = acc;
    com_ref_.vel_m_s.head<2>() += acc * dt;
    com_ref_.pos_m.head<2>() += com_ref_.vel_m_s.head<2>() * dt;
  }
  // The CoM at com height above the ground, vertically, carried up and down the slope as the
  // reference moves over it. The MPC places the feet about the CoM's vertical projection, so
  // the legs stand about vertical and their length is the vertical height: measured along the
  // ramp's normal, the CoM stood 1 / cos(20 deg) higher and the legs reached their straight knees.
  com_ref_.pos_m.z() = groundAt(com_ref_.pos_m.head<2>()) + com_height_m_;
  com_ref_.vel_m_s.z() = ground_gradient_.dot(com_ref_.vel_m_s.head<2>());
  com_ref_.acc_m_s2.z() = ground_gradient_.dot(com_ref_.acc_m_s2.head<2>());
}

Eigen::Vector2d TrotStack::stepGradient(const Eigen::Vector3d& step,
                                        const Eigen::Vector2d& along) const {
  // The plane's slope across `along`; the rise along it is what is left of the height change
  // once the part the step's offset across `along` explains is taken off. The caller makes
  // along.dot(step) at least a chord's or a look-ahead's minimum (both required > 0).
  const Eigen::Vector2d plane = terrain_.gradient();
  const Eigen::Vector2d across = plane - along * along.dot(plane);
  const double rise_m = step.z() - across.dot(step.head<2>());
  Eigen::Vector2d gradient = along * (rise_m / along.dot(step.head<2>())) + across;
  if (gradient.norm() < config_.foot_slope_deadband) gradient.setZero();
  return plan::clampedGradient(gradient, config_.terrain.slope_max_rad);
}

void TrotStack::addFoothold(int foot, const Eigen::Vector3d& p_m, bool sensed) {
  terrain_.addFoothold(foot, p_m);
  if (!p_m.allFinite()) return;
  FootGround& fg = foot_ground_[foot];
  if (sensed && isTreadStep(fg.foothold_m, p_m)) {
    stepped_s_ = config_.stepped_memory_s;
    // Down a tread is a descent only when the foot went down the way the trot walks: at a
    // restart on the stairs, a hind foot that had landed on the first tread's nose came 2.6 cm
    // back off it, and read as a descent it lowered the next swings to the flat ones. A step
    // down against the walk, or with no walking command (turning in place), leaves it as it was.
    const Eigen::Vector2d walk = worldFromHeading(command_.head<2>());
    if (p_m.z() > fg.foothold_m.z()) {
      stepped_down_ = false;
    } else if (walk.dot((p_m - fg.foothold_m).head<2>()) > 0.0) {
      stepped_down_ = true;
    }
  }
  if (stepped_s_ > 0.0) {
    // A tread: level where the foot stands.
    fg = FootGround{p_m, p_m, Eigen::Vector2d::Zero(), plan::FootFrictionCone{}};
    if (sensed) history_.add(foot, p_m);
    return;
  }
  // The chord runs from where the last one ended: short steps (a slow walk) add up to one. Its
  // run counts along the heading only (forward or back): stepping in place, a foot's steps are
  // short and go any way, and one that wandered 5 cm sideways read a centimetre of foothold
  // height as a steep side slope (TrotConfig::foot_slope_min_step_m).
  const Eigen::Vector3d step = p_m - fg.chord_base_m;
  const bool chord_valid =
      std::abs(step.head<2>().dot(headingDirection())) >= config_.foot_slope_min_step_m;
  // The line the chord's rise is read along, and the foot looks ahead along: the heading,
  // forward or back as the foot stepped. Along the step's own direction, a step back and to the
  // side (a sideways command while the trot drifted back off a ramp's foot) read the 2.3 cm it
  // came down off the ramp as an 8 deg side slope, on level floor; the foot's cone tilted 17 deg
  // sideways, the HQP could give it only 7 N, and the trunk dropped 13 cm. Along the heading the
  // step's sideways part is explained by the plane's side slope (stepGradient).
  const Eigen::Vector2d along = runDirection(step.head<2>());
  const Eigen::Vector2d chord = chord_valid ? stepGradient(step, along) : fg.gradient;
  const Eigen::Vector3d* ahead =
      history_.nearestAhead(foot, p_m, along,
                            plan::AheadWindow{config_.foot_ahead_min_m, config_.foot_ahead_max_m,
                                              config_.foot_ahead_lateral_max_m});
  if (ahead != nullptr) {
    // The foot stands on its chord's ground (or, after a short step, the ground it had) or on
    // the one ahead (where another foot stood).
    const Eigen::Vector2d beyond = stepGradient(*ahead - p_m, along);
    // As footFrictionCone: no ground steeper than atan(mu), whose cone still reaches the
    // vertical, so the common cone holds a vertical load.
    const double steepest = std::atan(config_.friction.mu);
    fg.cone = plan::commonFrictionCone(plan::clampedGradient(chord, steepest),
                                       plan::clampedGradient(beyond, steepest),
                                       config_.foot_narrow_max_rad);
    fg.gradient = beyond;
  } else if (chord_valid) {
    fg.cone = plan::footFrictionCone(fg.gradient, chord, config_.friction.mu,
                                     config_.foot_narrow_max_rad);
    fg.gradient = chord;
  }
  if (chord_valid) fg.chord_base_m = p_m;
  fg.foothold_m = p_m;
  if (sensed) history_.add(foot, p_m);
}

Eigen::Vector3d TrotStack::groundNormal() const {
  return plan::normalOfGradient(ground_gradient_);
}

void TrotStack::updateGround() {
  // Each tick the followed plane moves toward the latest fit (first order): planes in between are
  // planes, and a height under a point moves continuously.
  const double alpha = std::min(1.0, config_.control_dt_s / config_.terrain_filter_s);
  ground_a_m_ += alpha * (terrain_.heightAt(Eigen::Vector2d::Zero()) - ground_a_m_);
  ground_gradient_ += alpha * (terrain_.gradient() - ground_gradient_);
}

double TrotStack::speedLimit_m_s(const Eigen::Vector2d& heading_velocity_m_s) const {
  // Climbing, the trot brakes by leaning back onto the slope: no limit while the ground rises
  // along the velocity by more than slope_level_rad (and the velocity bias learned there is
  // what carries a slow climb). The limit is for the way across and down.
  const double speed_m_s = heading_velocity_m_s.norm();
  if (!(speed_m_s > 0.0)) return slope_speed_.limit_m_s();
  const Eigen::Vector2d along = worldFromHeading(heading_velocity_m_s) / speed_m_s;
  const bool climbing = ground_gradient_.dot(along) > std::tan(config_.slope_level_rad);
  return climbing ? std::numeric_limits<double>::infinity() : slope_speed_.limit_m_s();
}

double TrotStack::groundRise_rad(double yaw_rad) const {
  return std::atan(ground_gradient_.dot(Eigen::Vector2d(std::cos(yaw_rad), std::sin(yaw_rad))));
}

Eigen::Matrix3d TrotStack::terrainOrientation(double yaw_rad) const {
  // The ground's slope along the heading (s_h) and across it (s_l): pitch nose-up by atan(s_h)
  // (a negative rotation about the trunk's y axis) and roll by atan(s_l) about its x axis.
  const Eigen::Vector2d left(-std::sin(yaw_rad), std::cos(yaw_rad));
  const double pitch = -groundRise_rad(yaw_rad);
  const double roll = std::atan(ground_gradient_.dot(left));
  return yawMatrix(yaw_rad) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

void TrotStack::updateLevels(const TickContext& tick, std::span<qp::Task> levels) {
  const model::RobotDynamics& dyn = tick.dyn;
  updateComReference(dyn);
  // The yaw reference integrates the shaped command every tick (not the yaw rate the MPC held
  // since its last replan): a rate stepping at a replan stepped the yaw torque, up to a hip's
  // limit in one tick.
  const double rate = gait_.mode() == plan::GaitMode::Standing ? 0.0 : command_.z();
  const double dt = config_.control_dt_s;
  orientation_ref_.alpha_rad_s2 = Eigen::Vector3d{0.0, 0.0, (rate - yaw_rate_ref_rad_s_) / dt};
  yaw_rate_ref_rad_s_ = rate;
  yaw_ref_rad_ += rate * dt;
  orientation_ref_.R = terrainOrientation(yaw_ref_rad_);
  orientation_ref_.omega_rad_s = Eigen::Vector3d{0.0, 0.0, rate};
  // The safe set's tilt band centred on that orientation (world-axis tilts, as the band's rows).
  const Eigen::Vector3d z_ref = orientation_ref_.R.col(2);
  safe_set_.tilt_center_x_rad = std::asin(std::clamp(-z_ref.y(), -1.0, 1.0));
  safe_set_.tilt_center_y_rad = std::asin(std::clamp(z_ref.x(), -1.0, 1.0));
  safe_set_.height_axis = groundNormal();
  // On two feet the CoM cannot stay over a support polygon; the capture point must stay where
  // the next step can reach it: within the MPC's ZMP step bound of the stance feet, in the
  // heading frame. Standing still on four feet, the CoM is kept over them as in manipulation.
  if (gait_.mode() != plan::GaitMode::Standing) {
    com_rows_on_ = false;
  } else if (!com_rows_on_) {
    SafeSetParams with_rows = safe_set_;
    with_rows.com_over_support = true;
    const SafeSetRoom room = baseSafeSetRoom(dyn, tick.contacts, with_rows);
    com_rows_on_ = room.pos[0] > 0.0 && room.neg[0] > 0.0 && room.pos[1] > 0.0 && room.neg[1] > 0.0;
  }
  safe_set_.com_over_support = com_rows_on_;
  const plan::LipMpcParams& lip = mpc_.params();
  safe_set_.capture_omega_1_s =
      config_.capture_point_bound ? std::sqrt(lip.gravity_m_s2 / lip.com_height_m) : 0.0;
  safe_set_.capture_max_m = lip.max_step_m;
  safe_set_.capture_yaw_rad = yaw_ref_rad_;
  for (int f = 0; f < kNumFeet; ++f) {
    if (tick.contacts.stance[f]) {
      foot_ref_[f] = PointReference{};
      foot_ref_[f].pos_m = dyn.foot_pos_m[f];
      continue;
    }
    foot_ref_[f] = touchdown_[f].late_ticks > 0 ? lateSwingReference(f) : swingReference(f);
  }

  updateHeadingFrame(dyn);
  arm_.update(dyn, tick.q, tick.v, tick.op, heading_, tick.in_fallback, dt);
  arm_q_ref_ = arm_.qRef_rad();
  arm_qd_ref_ = arm_.qdRef_rad_s();

  updateBaseSafeSetTask(dyn, tick.v, tick.contacts, safe_set_, levels[kLevelSafeSet]);
  // A search for a late tread follows the paper's rows (TrotConfig::stepped_swings_trunk_relative).
  std::array<bool, kNumFeet> trunk_relative = swing_trunk_relative_;
  for (int f = 0; f < kNumFeet; ++f) trunk_relative[f] &= touchdown_[f].late_ticks == 0;
  updateSwingFootTask(dyn, tick.v, tick.contacts, foot_ref_, config_.swing_gains, trunk_relative,
                      plannedTrunkAcceleration(dyn, tick.v), swing_task_);
  updateJointPdTask(tick.q, tick.v, kFirstArmJoint, kNumArmJoints, arm_q_ref_, arm_qd_ref_,
                    config_.arm_gains, arm_task_);
  copyRowsInto({&swing_task_, &arm_task_}, levels[kLevelSwingArm]);
  updateBaseOrientationTask(dyn, tick.v, orientation_ref_, config_.orientation_gains,
                            levels[kLevelOrientation]);
  updateCentroidalMomentumTask(dyn, tick.v, com_ref_, config_.momentum_gains,
                               levels[kLevelMomentum]);
  com_pos_m_ = dyn.com_pos_m;
  com_vel_m_s_ = dyn.com_vel_m_s;
  base_pos_m_ = dyn.base_pos_m;
  base_R_ = dyn.base_R;
  ee_pos_m_ = dyn.ee_pos_m;
  ee_R_ = dyn.ee_R;
}

void TrotStack::updateHeadingFrame(const model::RobotDynamics& dyn) {
  const double dt = config_.control_dt_s;
  const double walking = gait_.mode() == plan::GaitMode::Standing ? 0.0 : 1.0;
  const Eigen::Vector2d v_cmd = walking * worldFromHeading(command_.head<2>());
  const Eigen::Vector2d pull =
      config_.heading_frame_pull_1_s * (dyn.base_pos_m.head<2>() - heading_.origin_m.head<2>());
  heading_.vel_m_s.head<2>() = v_cmd + pull;
  heading_.vel_m_s.z() = 0.0;
  heading_.origin_m.head<2>() += heading_.vel_m_s.head<2>() * dt;
  heading_.origin_m.z() = groundAt(heading_.origin_m.head<2>());
  heading_.yaw_rad = yaw_ref_rad_;
  heading_.yaw_rate_rad_s = yaw_rate_ref_rad_s_;
}

void TrotStack::writeTracking(control::TrackingDiagnostics& t) const {
  t.loco = true;
  t.gait_mode = plan::toString(gait_.mode());
  t.base_vel_cmd = command_;
  t.com_ref_pos_m = com_ref_.pos_m;
  t.com_ref_vel_m_s = com_ref_.vel_m_s;
  t.com_pos_m = com_pos_m_;
  t.com_vel_m_s = com_vel_m_s_;
  t.yaw_ref_rad = yawOf(orientation_ref_.R);
  t.zmp_m = mpc_.zmpAt_m(t_s_);
  t.ground_height_m = groundAt(base_pos_m_.head<2>());
  t.ground_rise_rad = groundRise_rad(yaw_ref_rad_);
  t.base_speed_limit_m_s = speed_limit_m_s_;
  // The base's reference: the measured position (trotting tracks the CoM, not the base's
  // position) and the reference orientation.
  t.base_ref_pos_m = base_pos_m_;
  t.base_ref_R = orientation_ref_.R;
  t.base_pos_m = base_pos_m_;
  t.base_R = base_R_;
  t.arm_target = control::toString(arm_.source());
  t.ee_ref_pos_m = arm_.targetPos_m();
  t.ee_ref_R = arm_.targetR();
  t.ee_pos_m = ee_pos_m_;
  t.ee_R = ee_R_;
  for (int f = 0; f < kNumFeet; ++f) {
    t.foothold_m[f] = gait_.foot(f).stance
                          ? foot_ref_[f].pos_m
                          : Eigen::Vector3d(swing_[f].foothold_m() + correction_[f].total_m());
    t.foot_ref_pos_m[f] = foot_ref_[f].pos_m;
    t.scheduled_touchdown[f] = scheduled_touchdown_[f];
    t.touchdown_event[f] = touchdown_event_[f];
    t.ground_normal[f] = plan::normalOfGradient(foot_ground_[f].gradient);
  }
}

}  // namespace quadarm::wbc
