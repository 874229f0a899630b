#pragma once
// Builders of the trotting stack's tasks (paper Table 2, METHOD.md "Tasks as values"), in the
// style of tasks.h: fixed shapes, values overwritten each tick, no allocation.
#include <array>

#include <Eigen/Core>

#include "quadarm/model/robot_dynamics.h"
#include "quadarm/qp/task.h"
#include "quadarm/wbc/contacts.h"
#include "quadarm/wbc/tasks.h"

namespace quadarm::wbc {

inline constexpr int kSwingFootRows = 3 * control::kNumFeet;  // 12
inline constexpr int kOrientationRows = 3;
inline constexpr int kMomentumRows = 6;

// A point's reference: position, velocity, acceleration (world).
struct PointReference {
  Eigen::Vector3d pos_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_m_s2 = Eigen::Vector3d::Zero();
};

struct PointGains {
  double kp = 350.0;  // 1/s^2
  double kd = 37.0;   // 1/s
};

// Swing feet (22): [J_f, 0] y = a_ref + Kd (v_ref - v) + Kp (p_ref - p) - Jdot_f v for each swing
// foot; a stance foot's 3 rows are zero (its motion is the contact level's). 12 rows, m/s^2.
void updateSwingFootTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                         const Contacts& contacts,
                         const std::array<PointReference, control::kNumFeet>& refs,
                         const PointGains& gains, qp::Task& task);
// The same, except that the swing feet marked trunk_relative track their references relative to
// the trunk's planned motion: their rows have no base columns, and the base's acceleration is
// taken as trunk_vdot_planned (v's base part: world linear, base-frame angular). Why: a raised
// swing (stairs: 0.14 m in 0.2 s) runs the calves near their speed limit. Where the joint-limit
// level's speed row stopped a calf, the full rows of (22) took the foot's missing acceleration
// from the trunk, one level above its orientation and momentum: the trunk fell at g for a few
// ticks, both stance feet dropped to their 5 N minimum, and the torques stepped by up to 1.7 of
// a limit (stairs10_up_down, 45 % of its torque chatter). Relative to the trunk, a stopped calf
// leaves the foot behind its reference instead, and the trunk follows its own levels.
void updateSwingFootTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                         const Contacts& contacts,
                         const std::array<PointReference, control::kNumFeet>& refs,
                         const PointGains& gains,
                         const std::array<bool, control::kNumFeet>& trunk_relative,
                         const Eigen::Matrix<double, 6, 1>& trunk_vdot_planned, qp::Task& task);

// Base orientation (23): the angular rows of the base pose (21), in v's base-frame coordinates.
// Reference R_ref with world angular velocity and acceleration. 3 rows, rad/s^2.
void updateBaseOrientationTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                               const PoseReference& ref, const PoseGains& gains, qp::Task& task);
// That task's command: the base's world angular acceleration (rad/s^2).
Eigen::Vector3d baseOrientationCommand(const model::RobotDynamics& dyn, const model::VectorV& v,
                                       const PoseReference& ref, const PoseGains& gains);

// Centroidal momentum (24-26): [A_G, 0] y = hdot_cmd - Adot_G v with
//   ldot_cmd = m (pdd_ref + D_l (pd_ref - pd) + K_l (p_ref - p)),  kdot_cmd = -D_k k_G
// (zero angular momentum reference). Scaled so the rows compare in one level: the linear rows are
// divided by the mass (m/s^2 of the CoM), the angular rows by m r^2 with r = kMomentumRadius_m
// (a rad/s^2 of the whole robot turning as a ring of that radius), times kMomentumAngularWeight.
// On a diagonal pair of feet no contact force has a moment about the line between them, so part
// of the angular command cannot be met; at full weight its residual pulls the CoM off its
// reference (measured: the trot then walks 10 % slower than commanded). 6 rows.
inline constexpr double kMomentumRadius_m = 0.25;
inline constexpr double kMomentumAngularWeight = 0.1;
struct MomentumGains {
  double kp_lin = 100.0;  // K_l, 1/s^2
  double kd_lin = 20.0;   // D_l, 1/s
  double kd_ang = 10.0;   // D_k, 1/s
};
void updateCentroidalMomentumTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                                  const PointReference& com_ref, const MomentumGains& gains,
                                  qp::Task& task);
// That task's linear command: the CoM's acceleration (m/s^2, world).
Eigen::Vector3d comAccelerationCommand(const model::RobotDynamics& dyn,
                                       const PointReference& com_ref, const MomentumGains& gains);

// Joint PD as an acceleration task on a range of joints: qdd = Kp (q_ref - q) + Kd (qd_ref - qd).
// `count` rows, rad/s^2.
void updateJointPdTask(const model::VectorQ& q, const model::VectorV& v, int first_joint, int count,
                       const Eigen::VectorXd& q_ref_rad, const Eigen::VectorXd& qd_ref_rad_s,
                       const PointGains& gains, qp::Task& task);

}  // namespace quadarm::wbc
