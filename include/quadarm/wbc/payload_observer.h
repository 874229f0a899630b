#pragma once
// An estimate of what the hand carries that the model does not know (issue 8 item 6), from what
// a real robot knows: the torques it commanded and its measured motion.
//
// The arm's rows of the floating-base dynamics hold no contact force (the feet's Jacobians have
// no arm columns), so over one control period of constant feed-forward torque
//
//   tau_ext = M_a (v_k - v_{k-1}) / dt + h_a - tau_a          (arm rows, at tick k-1's state)
//
// is the generalised force of everything unmodelled on the arm. It is fitted, in least squares
// over the six arm joints, by the wrench a point load makes at the hand's site: a force along
// world -z and a moment about the world's horizontal axes (w = [0, 0, f_z, m_x, m_y, 0]), then
// rate-limited and low-pass filtered; the fit is held where the hand's pose hides a part of the
// load from the joints, and at a joint's mechanical stop (whose force is in the residual too). The
// envelope is a payload's, not any wrench: f_z in [-max_mass_kg g, 0] and |m_xy| <= |f_z|
// max_lever_m. A push sideways, or the ground or the trunk pushing the hand up, is not a load:
// compensating those would press the hand into what it touches, and the loop through the contact
// would feed itself.
//
// The whole-body core adds J_ee^T w to the model's h, so eq. (11), the torque limits and the
// joint-limit predictions all see the load, base rows included (the feet carry it), and the
// load's mass to the CoM the safe set keeps over the feet (applyTo).
#include <Eigen/Core>

#include "quadarm/control/joint_command.h"
#include "quadarm/model/robot_dynamics.h"
#include "quadarm/wbc/var_layout.h"

namespace quadarm::wbc {

struct PayloadObserverParams {
  bool enabled = false;
  double time_constant_s = 0.15;  // first-order low-pass of the rate-limited fit
  // Before it, the fit's mass changes by at most this (kg/s; the moment in proportion): a load is
  // there to stay, a push on the hand is not. A 25 N push down for 0.1 s, believed at the low-pass
  // alone, read as 1.1 kg and held j2 at its limit lifting it after the push had gone
  // (manip_soak seed 4); at 2 kg/s it reads under 0.1 kg, and 2 kg is learned in about 1.2 s.
  double max_rate_kg_s = 2.0;
  double max_mass_kg = 3.0;   // the heaviest load it will believe in
  double max_lever_m = 0.15;  // the load's furthest distance from the hand's site
  // Each tick's fit stays near the estimate where the joints barely see a part of the wrench
  // (G = J_a^T B, the joint torques of a unit f_z, m_x, m_y): mu in min |G w - r|^2 +
  // mu |w - w_now|^2, in (Nm/N)^2 and (Nm/Nm)^2: a part whose torques are under about
  // sqrt(mu) = 5 cm of lever is held rather than fitted.
  double fit_damping = 0.0025;
  // Within this of an arm joint's position limit the estimate is held (rad).
  double stop_margin_rad = 0.01;
};

class PayloadObserver {
 public:
  using Wrench = Eigen::Matrix<double, 6, 1>;  // [force (N); moment (Nm)], world, at the site

  explicit PayloadObserver(const PayloadObserverParams& params = {});

  // Forgets the load and the last tick.
  void reset();
  // At tick k's state (dyn updated there, its h still the model's): updates the estimate from the
  // last tick remembered, if any. dt_s: the control period.
  void update(const model::RobotDynamics& dyn, const model::VectorV& v, double dt_s);
  // After tick k's command: the eq. (11) torque the joints get until the next tick (constant
  // over the period). h_model: the model's h at tick k (without the estimate).
  void remember(const model::RobotDynamics& dyn, const model::VectorV& h_model,
                const model::VectorV& v, const control::JointCommand::JointVector& tau_Nm);
  // The joints were not driven by a known torque this tick (the damped fallback, the guard): the
  // next update keeps the estimate.
  void forgetLastTick() { have_last_ = false; }

  // Puts the estimate into dyn (updated at (q, v), its quantities still the model's): J_ee^T w
  // into h, and the load's mass, at loadPosition_m, into the mass, the CoM and the linear rows of
  // the centroidal momentum (A_G, Adot_G v), so that the CoM the safe set keeps over the feet is
  // the loaded robot's. The angular rows of A_G stay the model's. Allocates nothing.
  void applyTo(model::RobotDynamics& dyn, const model::VectorV& v) const;

  const Wrench& wrench() const { return wrench_; }
  // The load's mass the estimate amounts to (kg, >= 0), and where a point mass would make the
  // estimated wrench: the hand's site (world, m) moved horizontally by the wrench's lever.
  double massKg() const;
  Eigen::Vector3d loadPosition_m(const Eigen::Vector3d& site_m) const;
  const PayloadObserverParams& params() const { return params_; }

 private:
  static constexpr int kArmV = VarLayout::jointVdot(control::kFirstArmJoint);  // first arm row of v
  PayloadObserverParams params_;
  Wrench slewed_ = Wrench::Zero();  // the fit, rate-limited
  Wrench wrench_ = Wrench::Zero();  // the estimate: slewed_, low-passed
  bool have_last_ = false;
  Eigen::Matrix<double, 6, model::kNv> M_arm_last_;  // arm rows of M at the last tick
  Eigen::Matrix<double, 6, 1> h_arm_last_, tau_arm_last_;
  model::VectorV v_last_;
};

}  // namespace quadarm::wbc
