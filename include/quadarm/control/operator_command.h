#pragma once
// What the operator asks for this tick: the joystick of the paper. Filled by a command source
// (a scenario timeline, a keyboard or a gamepad) and read by the controller's planner.
#include <Eigen/Core>

namespace quadarm::control {

enum class Mode { Stand, Manipulation, LocoManipulation };

const char* toString(Mode mode);

// What the arm follows in loco-manipulation mode (issue 10):
//   Joints:  held at its joint angles;
//   World:   a hand target fixed in the world, moved only by ee_twist (the chicken head): the arm
//            tracks IK(target relative to the measured base) by joint PD while the legs walk;
//   Heading: a hand target carried in the base's heading frame (walking far with the arm out),
//            moved relative to that frame by ee_twist.
// A switch re-anchors the target at the hand's pose, so it does not jump.
enum class ArmTarget { Joints, World, Heading };

const char* toString(ArmTarget target);

struct OperatorCommand {
  // End-effector twist in the world frame: [linear (m/s); angular (rad/s)].
  Eigen::Matrix<double, 6, 1> ee_twist = Eigen::Matrix<double, 6, 1>::Zero();
  // Base velocity in the heading frame: [vx (m/s), vy (m/s), yaw rate (rad/s)].
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();
  Mode mode = Mode::Stand;
  ArmTarget arm_target = ArmTarget::Joints;
};

}  // namespace quadarm::control
