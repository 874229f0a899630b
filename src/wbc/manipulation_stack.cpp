#include "quadarm/wbc/manipulation_stack.h"

#include <algorithm>

#include "quadarm/model/singular_band.h"
#include "quadarm/wbc/clamp_norm.h"

namespace quadarm::wbc {

using control::kFirstArmJoint;
using control::kNumArmJoints;
using L = VarLayout;

namespace {

constexpr int kLevelSafeSet = 0;
constexpr int kLevelEndEffector = 1;
constexpr int kLevelBase = 2;
constexpr int kElbow = control::kFirstArmJoint + 2;  // j3, whose stretch band the governor counts

}  // namespace

// The internal forces the tasks leave free change smoothly, and a switch from the trot
// (ModeSupervisor) takes over its force distribution instead of stepping to its own.
ManipulationConfig::ManipulationConfig() {
  regularisation.force_continuity = 0.98;
  torque_step_max_frac = 0.09;
  payload_observer.enabled = true;
}

ManipulationStack::ManipulationStack(const model::RobotModel& model,
                                     const ManipulationConfig& config)
    : model_(model),
      config_(config),
      base_pose_(makeTask("base_pose", kPoseRows, 0)),
      arm_damping_(makeTask("arm_acceleration_damping", control::kNumArmJoints, 0)),
      governor_(config.ee_limits),
      holding_model_(model) {
  updateArmAccelerationDampingTask(config.arm_acc_damping, arm_damping_);
  shoulder_body_ = mj_name2id(&model.mj(), mjOBJ_BODY, "arm_link2");
  if (shoulder_body_ < 0) throw model::ModelError(model.path() + ": body 'arm_link2' not found");
  for (int i = 0; i < kNumArmJoints; ++i) {
    governor_in_.arm_speed_limit_rad_s[i] = model.limits(kFirstArmJoint + i).qd_max_rad_s;
    governor_in_.hold_torque_max_Nm[i] =
        config.arm_hold_torque_frac * model.limits(kFirstArmJoint + i).tau_max_Nm;
  }
}

std::vector<qp::Task> ManipulationStack::makeLevels() const {
  return {makeTask("safe_set", 0, kSafeSetRows), makeTask("end_effector", kPoseRows, 0),
          makeTask("base_pose", 2 * kPoseRows, 0)};
}

void ManipulationStack::reset(const model::RobotDynamics& dyn, const model::VectorQ& q) {
  // The elbow's side of its stretch band, taken as the core's joint-limit level takes it at reset
  // (the same bands, the same singularBandBounds): the two must agree even when a push carries
  // the elbow across pi.
  JointLimitParams bands;
  singularBandBounds(config_.singular_bands, q, bands);
  elbow_side_ = {bands.band_min_rad[kElbow], bands.band_max_rad[kElbow]};
  const Eigen::Vector3d shoulder(dyn.mjdata().xpos + 3 * shoulder_body_);
  governor_.reset(dyn.ee_pos_m, dyn.ee_R, shoulder);
  base_ref_ = PoseReference{};
  base_ref_.pos_m = dyn.base_pos_m;
  base_ref_.R = dyn.base_R;
  safe_set_ = config_.safe_set;
  safe_set_.yaw_center_rad = std::atan2(dyn.base_R(1, 0), dyn.base_R(0, 0));
  ee_integral_.setZero();
  ee_integral_acc_.setZero();
  ee_ref_ = PoseReference{};
  ee_ref_.pos_m = dyn.ee_pos_m;
  ee_ref_.R = dyn.ee_R;
  ee_pos_m_ = dyn.ee_pos_m;
  ee_R_ = dyn.ee_R;
  base_pos_m_ = dyn.base_pos_m;
  base_R_ = dyn.base_R;
}

void ManipulationStack::updateContacts(const model::RobotDynamics&, const control::RobotState&,
                                       const control::OperatorCommand&, const VectorY*,
                                       Contacts& contacts) {
  contacts = Contacts{};  // four feet on flat ground
}

void ManipulationStack::updateIntegral(const model::RobotDynamics& dyn, bool hold, double dt_s) {
  if (!hold) {
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = ee_ref_.pos_m - dyn.ee_pos_m;
    e.tail<3>() = orientationError(ee_ref_.R, dyn.ee_R);
    const double leak = dt_s / config_.ee_integral_leak_s;
    ee_integral_ = (1.0 - leak) * ee_integral_ + e * dt_s;
    // Anti-windup: the integral never holds more than its term may command.
    clampNorm(config_.ee_integral_max_m_s2 / config_.ee_ki_lin, ee_integral_.head<3>());
    clampNorm(config_.ee_integral_max_rad_s2 / config_.ee_ki_ang, ee_integral_.tail<3>());
  }
  ee_integral_acc_.head<3>() = config_.ee_ki_lin * ee_integral_.head<3>();
  ee_integral_acc_.tail<3>() = config_.ee_ki_ang * ee_integral_.tail<3>();
}

void ManipulationStack::updateLevels(const TickContext& tick, std::span<qp::Task> levels) {
  const model::RobotDynamics& dyn = tick.dyn;
  governor_in_.twist_cmd = tick.op.ee_twist;
  governor_in_.J.leftCols<L::kBaseDofs>() = dyn.J_ee.leftCols<L::kBaseDofs>();
  governor_in_.J.rightCols<kNumArmJoints>() =
      dyn.J_ee.middleCols<kNumArmJoints>(L::jointVdot(kFirstArmJoint));
  governor_in_.base_pos_m = dyn.base_pos_m;
  governor_in_.base_R = dyn.base_R;
  governor_in_.ee_pos_m = dyn.ee_pos_m;
  governor_in_.ee_R = dyn.ee_R;
  governor_in_.frozen = tick.in_fallback;
  const SafeSetRoom room = baseSafeSetRoom(dyn, tick.contacts, safe_set_);
  governor_in_.room_neg.head<L::kBaseDofs>() = room.neg;
  governor_in_.room_pos.head<L::kBaseDofs>() = room.pos;
  // An arm joint's room: to its position limits and, for the elbow, to the stretch band the
  // joint-limit level keeps it out of (model/singular_band.h): an elbow held at the band's edge
  // gives the hand no more reach, however far its range goes on, and the torso must take all of
  // it (manip_soak seed 4 rolled its trunk to 0.35 rad that way). The wrist's band is left out:
  // at it the other wrist joints turn the hand on, and capping it slowed the reach for the ground
  // (9 cm of manip_reach_ground's 0.9 m refused).
  for (int i = 0; i < kNumArmJoints; ++i) {
    const int joint = kFirstArmJoint + i;
    const model::JointLimits& lim = model_.limits(joint);
    const double q = tick.q[7 + joint];
    model::JointInterval free;
    if (lim.position_limited) free = {lim.q_min_rad, lim.q_max_rad};
    if (joint == kElbow) {
      free.min_rad = std::max(free.min_rad, elbow_side_.min_rad);
      free.max_rad = std::min(free.max_rad, elbow_side_.max_rad);
    }
    governor_in_.room_neg[L::kBaseDofs + i] = std::max(0.0, q - free.min_rad);
    governor_in_.room_pos[L::kBaseDofs + i] = std::max(0.0, free.max_rad - q);
  }
  holding_model_.compute(dyn, tick.payload.massKg(), tick.payload.loadPosition_m(dyn.ee_pos_m),
                         holding_);
  governor_in_.hold_torque_Nm = holding_.tau_Nm;
  governor_in_.hold_torque_rate = holding_.rate;
  governor_.update(governor_in_, tick.dt_s);

  ee_ref_.pos_m = governor_.pos_m();
  ee_ref_.R = governor_.R();
  ee_ref_.vel_m_s = governor_.vel_m_s();
  ee_ref_.omega_rad_s = governor_.omega_rad_s();
  updateIntegral(dyn, tick.in_fallback, tick.dt_s);

  updateBaseSafeSetTask(dyn, tick.v, tick.contacts, safe_set_, levels[kLevelSafeSet]);
  updateEndEffectorTask(dyn, tick.v, ee_ref_, config_.ee_gains, ee_integral_acc_,
                        levels[kLevelEndEffector]);
  updateBasePoseTask(dyn, tick.v, base_ref_, config_.base_gains, base_pose_);
  copyRowsInto({&base_pose_, &arm_damping_}, levels[kLevelBase]);
  ee_pos_m_ = dyn.ee_pos_m;
  ee_R_ = dyn.ee_R;
  base_pos_m_ = dyn.base_pos_m;
  base_R_ = dyn.base_R;
}

void ManipulationStack::writeTracking(control::TrackingDiagnostics& t) const {
  t.ee_ref_pos_m = ee_ref_.pos_m;
  t.ee_ref_R = ee_ref_.R;
  t.ee_pos_m = ee_pos_m_;
  t.ee_R = ee_R_;
  t.base_ref_pos_m = base_ref_.pos_m;
  t.base_ref_R = base_ref_.R;
  t.base_pos_m = base_pos_m_;
  t.base_R = base_R_;
  t.ee_cmd_twist = governor_in_.twist_cmd;
  t.ee_ref_twist.head<3>() = governor_.vel_m_s();
  t.ee_ref_twist.tail<3>() = governor_.omega_rad_s();
  t.ee_refused_m = governor_.refusedSinceCommand_m();
  t.ee_refused_rad = governor_.refusedSinceCommand_rad();
  t.ee_at_boundary = governor_.atBoundary();
}

}  // namespace quadarm::wbc
