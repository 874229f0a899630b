#pragma once
// What the operator asks for this tick: the joystick of the paper. Filled by a command source
// (a scenario timeline, a keyboard or a gamepad) and read by the controller's planner.
#include <Eigen/Core>

namespace quadarm::control {

enum class Mode { Stand, Manipulation, LocoManipulation };

const char* toString(Mode mode);

struct OperatorCommand {
  // End-effector twist in the world frame: [linear (m/s); angular (rad/s)].
  Eigen::Matrix<double, 6, 1> ee_twist = Eigen::Matrix<double, 6, 1>::Zero();
  // Base velocity in the heading frame: [vx (m/s), vy (m/s), yaw rate (rad/s)].
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();
  Mode mode = Mode::Stand;
};

}  // namespace quadarm::control
