#include "quadarm/app/tracking_metrics.h"

#include <cmath>

#include <Eigen/Geometry>

namespace quadarm::app {
namespace {

constexpr double kReachPositionTolerance_m = 1e-3;
constexpr double kReachOrientationTolerance_rad = 1e-2;

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

plan::ArmIkSettings reachSettings() {
  plan::ArmIkSettings s;
  s.position_tolerance_m = kReachPositionTolerance_m;
  s.orientation_tolerance_rad = kReachOrientationTolerance_rad;
  s.max_iterations = 60;
  return s;
}

}  // namespace

TrackingMetrics::TrackingMetrics(const model::RobotModel& robot) : ik_(robot, reachSettings()) {}

void TrackingMetrics::start(const sim::Simulation& sim,
                            const control::TrackingDiagnostics& tracking) {
  const mjData& d = sim.mjdata();
  for (int i = 0; i < control::kNq; ++i) q_start_[i] = d.qpos[i];
  ee_start_ = tracking.ee_pos_m;
  base_start_ = tracking.base_pos_m;
  for (Eigen::Vector2d& slide : slide_) slide.setZero();
}

void TrackingMetrics::update(const sim::Simulation& sim, const control::TrackingDiagnostics& t) {
  ++ticks_;
  const double ee_pos_err = (t.ee_ref_pos_m - t.ee_pos_m).norm();
  ee_pos_err_max_ = std::max(ee_pos_err_max_, ee_pos_err);
  ee_pos_err_sq_sum_ += ee_pos_err * ee_pos_err;
  ee_ori_err_max_ = std::max(ee_ori_err_max_, rotationAngle(t.ee_ref_R, t.ee_R));
  ee_min_z_ = std::min(ee_min_z_, t.ee_pos_m.z());

  // The IK is warm-started from its last answer, so it costs a few iterations a tick.
  const plan::ArmIkResult reach = ik_.solve(q_start_, t.ee_ref_pos_m, t.ee_ref_R);
  q_start_.segment<control::kNumArmJoints>(7 + control::kFirstArmJoint) = reach.q_rad;
  if (reach.converged) {
    ++reachable_ticks_;
    base_pos_err_max_ = std::max(base_pos_err_max_, (t.base_ref_pos_m - t.base_pos_m).norm());
    base_ori_err_max_ = std::max(base_ori_err_max_, rotationAngle(t.base_ref_R, t.base_R));
  } else {
    const Eigen::Vector3d toward = t.ee_ref_pos_m - ee_start_;
    if (toward.norm() > 1e-6) {
      base_shift_toward_target_ = std::max(base_shift_toward_target_,
                                           (t.base_pos_m - base_start_).dot(toward.normalized()));
    }
  }
  // Sliding, not rolling (Simulation::footSlideVelocity), integrated over the control period.
  for (int f = 0; f < control::kNumFeet; ++f) {
    slide_[f] += sim.footSlideVelocity(f) * sim.controlPeriod_s();
    foot_slip_max_ = std::max(foot_slip_max_, slide_[f].norm());
  }
}

void TrackingMetrics::write(Metrics& m) const {
  m["ee_pos_err_max_m"] = ee_pos_err_max_;
  m["ee_pos_err_rms_m"] = ticks_ > 0 ? std::sqrt(ee_pos_err_sq_sum_ / ticks_) : 0.0;
  m["ee_ori_err_max_rad"] = ee_ori_err_max_;
  m["base_pos_err_max_m"] = base_pos_err_max_;
  m["base_ori_err_max_rad"] = base_ori_err_max_;
  m["ee_target_reachable_fraction"] = ticks_ > 0 ? double(reachable_ticks_) / ticks_ : 0.0;
  m["base_shift_toward_target_m"] = base_shift_toward_target_;
  m["ee_min_z_m"] = ee_min_z_;
  m["foot_slip_max_m"] = foot_slip_max_;
}

}  // namespace quadarm::app
