#pragma once
// The per-tick dynamics quantities of the robot at a state (q, v): the data half of the model/data
// split. Sized once at construction; update() allocates nothing.
//
// Conventions (all the paper's eq. 1, MuJoCo's free joint):
//  - v = [v_base (world); w_base (base frame); qd_joints], vdot likewise.
//  - Point Jacobians: linear rows in the world frame at the point ("local world aligned"),
//    angular rows in the world frame.
//  - "Jdot v" terms are classical accelerations of the point (or frame) for vdot = 0 and no
//    gravity: x_ddot = J vdot + Jdot v.
//  - h collects everything that is not inertia, actuation or contact: Coriolis, centrifugal and
//    gravity (MuJoCo's qfrc_bias) minus the passive joint forces (damping), so that
//    M vdot + h = S tau + J_c^T lambda holds exactly for the simulated robot.
#include <array>

#include <Eigen/Core>

#include "quadarm/model/robot_model.h"

namespace quadarm::model {

using Matrix3xV = Eigen::Matrix<double, 3, kNv>;
using Matrix6xV = Eigen::Matrix<double, 6, kNv>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using VectorV = Eigen::Matrix<double, kNv, 1>;
using VectorQ = Eigen::Matrix<double, kNq, 1>;

// q with its base quaternion normalised (a measured or integrated q drifts off unit length).
inline VectorQ withUnitQuaternion(VectorQ q) {
  q.segment<4>(3).normalize();
  return q;
}

class RobotDynamics {
 public:
  explicit RobotDynamics(const RobotModel& model);

  // Recomputes every quantity below at (q, v). q's quaternion is used as given (normalise it first
  // if it comes from outside). No heap allocation.
  void update(const VectorQ& q, const VectorV& v);

  const RobotModel& model() const { return model_; }

  // Joint-space dynamics, eq. (2).
  Eigen::Matrix<double, kNv, kNv> M;  // mass matrix incl. rotor armature (kg, kg m, kg m^2)
  VectorV h;                          // bias forces (N, Nm)

  // Feet: contact point = foot sphere centre minus one radius along world z.
  std::array<Eigen::Vector3d, kNumFeet> foot_pos_m;   // world
  std::array<Matrix3xV, kNumFeet> J_foot;             // 3 x 24
  std::array<Eigen::Vector3d, kNumFeet> Jdot_v_foot;  // m/s^2

  // End effector (site `ee`): rows [linear (world, at the site); angular (world)].
  Eigen::Vector3d ee_pos_m;
  Eigen::Matrix3d ee_R;  // rotation world <- ee
  Matrix6xV J_ee;
  Vector6d Jdot_v_ee;

  // Base (trunk, the free joint's frame).
  Eigen::Vector3d base_pos_m;
  Eigen::Matrix3d base_R;  // world <- base
  // Jacobian of the base frame, rows [linear (world); angular (world)] = [[I 0 0]; [0 R 0]]. The
  // paper's J_b = [I_6 0] is the same task written in v's own coordinates (angular in base axes).
  Matrix6xV J_base;

  // Centre of mass and centroidal momentum [linear (kg m/s); angular about the CoM (kg m^2/s)],
  // both in world axes: h_G = A_G v, hdot_G = A_G vdot + Adot_G v (eq. 6).
  double mass_kg = 0.0;
  Eigen::Vector3d com_pos_m;
  Eigen::Vector3d com_vel_m_s;
  Matrix6xV A_G;
  Vector6d Adot_G_v;

  // The underlying MuJoCo data (the controller's own copy), for diagnostics and tests.
  const mjData& mjdata() const { return *data_; }

 private:
  // Classical linear acceleration (vdot = 0, no gravity) and velocity of a point fixed to a body.
  void pointMotion(int body, const Eigen::Vector3d& point, Eigen::Vector3d& vel,
                   Eigen::Vector3d& acc) const;
  void computeCentroidal();

  const RobotModel& model_;
  MjDataPtr data_;
  // MuJoCo writes Jacobians row-major; these are the landing buffers.
  Eigen::Matrix<double, 3, kNv, Eigen::RowMajor> jacp_;
  Eigen::Matrix<double, 3, kNv, Eigen::RowMajor> jacr_;
  Eigen::Matrix<double, kNv, kNv, Eigen::RowMajor> M_row_;
};

}  // namespace quadarm::model
