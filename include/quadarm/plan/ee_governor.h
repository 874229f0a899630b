#pragma once
// The end-effector reference governor (DESIGN.md style rule 12: operator input is untrusted).
// The operator's 6-D twist (the joystick) is turned into a reference pose that the robot can
// follow, every tick:
//   1. speed: the twist is scaled down (direction kept) until the joint speeds that produce it,
//      by the weighted least-norm solution over the arm's joints and the torso's six degrees of
//      freedom at the current configuration, are within `speed_margin` of their limits. Near a
//      singular arm the arm's share costs more and the reference slows down instead of asking for
//      unbounded accelerations. Each share is also capped by the room left on the side it would
//      move to, at sqrt(2 a (d - margin)): the torso's inside its safe set, an arm joint's to
//      its position limit (and the elbow's to its stretch band: wbc/manipulation_stack.cpp).
//      A torso at the edge of its height or tilt band, or a joint at its stop, gives no
//      share there, and what the rest cannot do is refused. Before, the governor promised hand
//      speeds that only a joint at its stop or the torso could give; the torso met its band,
//      and the hand's task then took the trunk's tilt (manip_soak seed 2 pitched at 0.9 rad/s
//      and drove the shoulder 66 % past its speed limit);
//      The twist is also scaled so that no arm joint's holding torque (gravity, with the load
//      the controller estimates in the hand) grows toward its bound faster than
//      hold_torque_gain (bound - |tau|): the hand is kept out of poses that a motor could only
//      just hold, with no torque left to brake, to carry a push or to move (an unmodelled 1.5 kg
//      under random teleoperation held the shoulder at 29 of its 30.5 Nm, and a 25 N push on
//      the hand then tipped the robot);
//   2. acceleration: the reference velocity moves toward that twist by at most acc_max dt
//      (linear) and alpha_max dt (angular) per tick, so a joystick step becomes a ramp;
//   3. reachable set: the reference stays inside a box around where manipulation began, above a
//      minimum height, within a sphere around the shoulder (the arm's reach plus the torso's
//      range), within a cone of orientations around the start orientation, and out of keep-out
//      boxes around the robot's own body (trunk and legs, the arm's base), given in the measured
//      base frame. Each boundary caps the velocity toward it at sqrt(2 a d) (d: distance left), so
//      the reference brakes within its acceleration limit and stops on the boundary;
//   4. it never runs away: the component of the velocity that would increase the tracking error
//      beyond max_tracking_error_m is removed the same way, and so is the component of the angular
//      velocity that would turn the reference further than max_tracking_error_rad from the measured
//      hand's orientation (a hand that cannot turn any further stops the reference's rotation,
//      instead of leaving the end-effector task an orientation error that grows until the torso
//      tips to reduce it);
//   5. frozen: while the whole-body controller is in its fallback the reference does not move.
// What was refused is reported: the integral of |v_cmd - v_ref| since the operator's command last
// changed (linear in m, angular in rad). Nothing accumulates beyond that: when the operator lets go
// or reverses, the reference only has its own velocity to brake, at most acc_max.
#include <array>
#include <limits>

#include <Eigen/Core>

namespace quadarm::plan {

// An axis-aligned box in the base frame (m).
struct KeepOutBox {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

struct EeGovernorLimits {
  // Half extents of the allowed box around the start position, world axes (m).
  Eigen::Vector3d box_half_extent_m{0.35, 0.30, 0.30};
  double min_height_m = 0.02;     // above z = 0 (m)
  double reach_radius_m = 1.0;    // from the shoulder (arm j2) at the start (m)
  double max_rotation_rad = 1.2;  // from the start orientation
  double acc_max_m_s2 = 6.0;      // linear acceleration of the reference
  double alpha_max_rad_s2 = 3.0;  // angular acceleration of the reference
  double speed_margin = 0.8;      // fraction of each joint's speed limit the reference uses
  double torso_speed_m_s = 0.10;  // the torso's share: its "speed limit" per axis
  double torso_rate_rad_s = 0.15;
  // The braking that bounds each share by its room (EeGovernorInput::room_*): a rate toward a
  // bound d away is at most sqrt(2 a (d - margin)).
  double torso_acc_m_s2 = 0.5;
  double torso_alpha_rad_s2 = 1.5;
  double torso_room_margin_m = 0.01;
  double torso_room_margin_rad = 0.03;
  double arm_acc_rad_s2 = 2.0;
  double arm_room_margin_rad = 0.02;
  double max_tracking_error_m = 0.03;    // the reference does not run further ahead than this
  double max_tracking_error_rad = 0.10;  // nor turn further ahead of the measured orientation
  double hand_radius_m = 0.06;           // the hand's size around the EE point, for the keep-outs
  // A joint's holding torque may grow at most at this rate times what is left to its bound
  // (EeGovernorInput::hold_torque_max_Nm): it nears the bound exponentially, never past it.
  double hold_torque_gain_1_s = 3.0;
  // Trunk and legs (trunk box 0.647 x 0.150 x 0.112 m, legs to 0.45 m below, feet at y +-0.14 m),
  // and the arm's base column; base frame (m).
  std::array<KeepOutBox, 2> keep_out{KeepOutBox{{-0.40, -0.20, -0.55}, {0.40, 0.20, 0.06}},
                                     KeepOutBox{{0.00, -0.07, 0.06}, {0.20, 0.07, 0.22}}};
};

// What the governor needs of the robot each tick.
struct EeGovernorInput {
  Eigen::Matrix<double, 6, 1> twist_cmd = Eigen::Matrix<double, 6, 1>::Zero();  // world
  // d(ee twist, world)/d(x) for x = [base twist in v's coordinates (6); arm joint rates (6)].
  Eigen::Matrix<double, 6, 12> J = Eigen::Matrix<double, 6, 12>::Zero();
  Eigen::Matrix<double, 6, 1> arm_speed_limit_rad_s = Eigen::Matrix<double, 6, 1>::Ones();
  Eigen::Vector3d base_pos_m = Eigen::Vector3d::Zero();  // measured
  Eigen::Matrix3d base_R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d ee_pos_m = Eigen::Vector3d::Zero();  // measured
  Eigen::Matrix3d ee_R = Eigen::Matrix3d::Identity();  // measured
  bool frozen = false;                                 // the controller is in its fallback
  // The room left along each of x's twelve coordinates (the columns of J), toward the negative
  // and the positive side (infinity: no bound): for the torso the room inside its safe set
  // (linear world m, angular base frame rad; wbc::baseSafeSetRoom), for the arm the distance to
  // what stops its joints (rad): their position limits, and for the elbow its stretch band.
  Eigen::Matrix<double, 12, 1> room_neg =
      Eigen::Matrix<double, 12, 1>::Constant(std::numeric_limits<double>::infinity());
  Eigen::Matrix<double, 12, 1> room_pos =
      Eigen::Matrix<double, 12, 1>::Constant(std::numeric_limits<double>::infinity());
  // The arm joints' holding torque against gravity (the load in the hand included), its rate per
  // coordinate of x (Nm per m or rad; wbc::ArmHoldingTorqueModel), and the most the governor lets
  // it reach (Nm; infinity: no bound).
  Eigen::Matrix<double, 6, 1> hold_torque_Nm = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 12> hold_torque_rate = Eigen::Matrix<double, 6, 12>::Zero();
  Eigen::Matrix<double, 6, 1> hold_torque_max_Nm =
      Eigen::Matrix<double, 6, 1>::Constant(std::numeric_limits<double>::infinity());
};

class EeGovernor {
 public:
  explicit EeGovernor(const EeGovernorLimits& limits = {}) : limits_(limits) {}

  // Starts at the measured pose, at rest. shoulder_m: the arm's shoulder (world) now.
  void reset(const Eigen::Vector3d& pos_m, const Eigen::Matrix3d& R,
             const Eigen::Vector3d& shoulder_m);
  // One tick of dt_s. Allocates nothing.
  void update(const EeGovernorInput& in, double dt_s);

  const Eigen::Vector3d& pos_m() const { return pos_; }
  const Eigen::Matrix3d& R() const { return R_; }
  const Eigen::Vector3d& vel_m_s() const { return vel_; }
  const Eigen::Vector3d& omega_rad_s() const { return omega_; }
  const Eigen::Vector3d& start_m() const { return start_; }
  // The scale the speed limit put on the operator's twist this tick (1: none).
  double speedScale() const { return speed_scale_; }
  // What was refused since the operator's command last changed: integral of |v_cmd - v_ref|.
  double refusedSinceCommand_m() const { return refused_m_; }
  double refusedSinceCommand_rad() const { return refused_rad_; }
  // True when a boundary of the reachable set capped the velocity this tick.
  bool atBoundary() const { return at_boundary_; }
  const EeGovernorLimits& limits() const { return limits_; }

 private:
  double speedScaleFor(const EeGovernorInput& in) const;
  // Caps the component of v along the outward unit normal n so that it can stop within distance.
  void capToward(const Eigen::Vector3d& n, double distance, double acc_max, Eigen::Vector3d& v);
  void applyPositionBounds(const EeGovernorInput& in, Eigen::Vector3d& v);
  void applyOrientationBound(const EeGovernorInput& in, Eigen::Vector3d& w);

  EeGovernorLimits limits_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_start_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d shoulder_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pos_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d vel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> last_cmd_ = Eigen::Matrix<double, 6, 1>::Zero();
  double dt_s_ = 0.002;  // of the current update
  double speed_scale_ = 1.0;
  double refused_m_ = 0.0;
  double refused_rad_ = 0.0;
  bool at_boundary_ = false;
};

}  // namespace quadarm::plan
