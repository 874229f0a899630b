#pragma once
// Tracking metrics of a whole-body controller run (manipulation mode, issue 4): end-effector and
// base errors, the torso's shift toward a target beyond reach, foot slip, the lowest EE height.
// A run feeds it the ticks its controller is not in loco mode (TrackingDiagnostics::loco false);
// the hand against its target while trotting is LocoMetrics' (ee_pos_dev_*).
//
// "Inside the arm's fixed-base reach" is decided per tick by the arm IK: the target is inside when
// the arm alone, with the base at its pose when manipulation began, reaches it within 1 mm and
// 0.01 rad (joint limits respected). Base errors are measured over those ticks only: beyond reach
// the base is meant to move (the torso adapts, paper Fig. 3-4).
#include <array>

#include <Eigen/Core>

#include "quadarm/app/metrics.h"
#include "quadarm/control/controller.h"
#include "quadarm/plan/arm_ik.h"
#include "quadarm/sim/simulation.h"

namespace quadarm::app {

class TrackingMetrics {
 public:
  explicit TrackingMetrics(const model::RobotModel& robot);
  void start(const sim::Simulation& sim, const control::TrackingDiagnostics& tracking);
  void update(const sim::Simulation& sim, const control::TrackingDiagnostics& tracking);
  void write(Metrics& metrics) const;

 private:
  plan::ArmIk ik_;
  Eigen::Matrix<double, control::kNq, 1> q_start_;  // configuration when manipulation began
  Eigen::Vector3d ee_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_start_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector2d, control::kNumFeet> slide_{};  // accumulated sliding, world x-y (m)

  long ticks_ = 0;
  long reachable_ticks_ = 0;
  double ee_pos_err_max_ = 0.0, ee_pos_err_sq_sum_ = 0.0, ee_ori_err_max_ = 0.0;
  double base_pos_err_max_ = 0.0, base_ori_err_max_ = 0.0;
  double base_shift_toward_target_ = 0.0;
  double ee_min_z_ = 1e9;
  double foot_slip_max_ = 0.0;
};

}  // namespace quadarm::app
