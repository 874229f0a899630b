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

// Base orientation (23): the angular rows of the base pose (21), in v's base-frame coordinates.
// Reference R_ref with world angular velocity and acceleration. 3 rows, rad/s^2.
void updateBaseOrientationTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                               const PoseReference& ref, const PoseGains& gains, qp::Task& task);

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

// Joint PD as an acceleration task on a range of joints: qdd = Kp (q_ref - q) + Kd (qd_ref - qd).
// `count` rows, rad/s^2.
void updateJointPdTask(const model::VectorQ& q, const model::VectorV& v, int first_joint, int count,
                       const Eigen::VectorXd& q_ref_rad, const Eigen::VectorXd& qd_ref_rad_s,
                       const PointGains& gains, qp::Task& task);

}  // namespace quadarm::wbc
