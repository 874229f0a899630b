#pragma once
// The measured state a controller sees each tick: the same struct a hardware driver or a state
// estimator would fill. Coordinates follow the paper's eq. (1), which is MuJoCo's free-joint
// convention:
//   q = [p_base (3, world, m); quat_base (4, w x y z); q_joints (18, rad)]          (25)
//   v = [v_base (3, world, m/s); w_base (3, base frame, rad/s); qd_joints (18, rad/s)] (24)
// Joint order: FL, FR, HL, HR legs (hip, thigh, calf), then arm j1..j6.
#include <array>
#include <cmath>

#include <Eigen/Core>

namespace quadarm::control {

inline constexpr int kNq = 25;
inline constexpr int kNv = 24;
inline constexpr int kNumJoints = 18;
inline constexpr int kNumLegJoints = 12;
inline constexpr int kNumArmJoints = 6;
inline constexpr int kNumFeet = 4;
inline constexpr int kFirstArmJoint = kNumLegJoints;  // index of arm j1 among the 18 joints

struct RobotState {
  double t_s = 0.0;  // time since the start of the run
  Eigen::Matrix<double, kNq, 1> q = Eigen::Matrix<double, kNq, 1>::Zero();
  Eigen::Matrix<double, kNv, 1> v = Eigen::Matrix<double, kNv, 1>::Zero();
  // Foot contact sensors (sim/foot_contact_sensor.h): each foot's normal force as a foot force
  // sensor reads it (N, with noise) and the contact switch it gives (the force above the
  // sensor's threshold), both one control period old, as a real sensor's reading reaches the
  // controller. contact_sensed is false when the state comes without sensors (a hand-made test
  // state, a log): controllers then keep to their contact schedule.
  bool contact_sensed = false;
  std::array<bool, kNumFeet> foot_contact{true, true, true, true};
  std::array<double, kNumFeet> foot_force_N{};
};

// True when every entry of q and v is finite.
inline bool isFinite(const RobotState& s) {
  return s.q.allFinite() && s.v.allFinite() && std::isfinite(s.t_s);
}

}  // namespace quadarm::control
