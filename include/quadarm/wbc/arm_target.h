#pragma once
// The arm while the robot trots (paper section 3.2, eq. 27; issue 10): the joint reference the
// trot stack's arm rows follow by joint PD, from one of control::ArmTarget's sources:
//   Joints:  the angles the arm had when it was chosen (a hold);
//   World:   IK of a world-fixed hand target relative to the MEASURED base (the chicken head):
//            the legs walk, the base sways, and the arm's joints take the difference;
//   Heading: IK of a hand target carried in the base's heading frame (its origin on the ground
//            under the base, its yaw the base's reference yaw).
// The target is moved by the operator's twist through the end-effector governor
// (plan/ee_governor.h), run in the target's own frame. Each switch re-anchors it at the hand's
// measured pose, so the reference does not jump.
//
// With a world-fixed target the base may only walk as fast as the arm can follow: the operator's
// base velocity is scaled down (direction kept) so that the arm joint rates that hold the hand
// still against it stay within follow_speed_margin of their limits, and so that the target stays
// within the arm's reach (a shell around the shoulder), braking at base_brake_acc_m_s2 toward its
// boundary. What is refused is reported (baseVelocityScale). And the base comes back: a push, or
// the trot stepping on after a stop, carries it away from the hand with no command to undo it,
// so once the target's offset from the base (heading frame) leaves the one it had at the switch
// by more than return_deadband_m, a velocity toward that offset is added to the operator's
// (return_gain_1_s per metre beyond the deadband, at most return_speed_max_m_s). The operator
// moving the target far makes the base follow the same way.
#include "quadarm/control/operator_command.h"
#include "quadarm/control/robot_state.h"
#include "quadarm/model/robot_dynamics.h"
#include "quadarm/plan/arm_tracking_ik.h"
#include "quadarm/plan/ee_governor.h"

namespace quadarm::wbc {

struct ArmTargetParams {
  plan::ArmTrackingIkSettings ik;
  plan::EeGovernorLimits governor;
  // The base's motion may ask this fraction of each arm joint's speed limit to hold a world
  // target still; the rest is left for the trot's sway and the operator's own twist.
  double follow_speed_margin = 0.5;
  // The world target stays between these distances of the shoulder (arm j2), measured (m): the
  // arm's length is about 0.9 m, and j3's band keeps the elbow from stretching.
  double reach_min_m = 0.25;
  double reach_max_m = 0.75;
  double base_brake_acc_m_s2 = 1.0;  // the base's braking toward the reach boundary (m/s^2)
  // ... and each arm joint's braking toward the box the IK keeps it in (its position limits and
  // the singular bands, plan::ArmTrackingIk::qMin_rad / qMax_rad): the base walks only as far
  // as the arm can follow without a joint reaching its bound (rad/s^2). Moving the base back from
  // a forward hand turns j5 toward its band; without this the IK stopped there with the hand
  // 3 cm off its target while the base walked on.
  // The trot does not stop at once (it steps on while the CoM still moves, some 5 cm at 0.1 m/s),
  // so the braking is gentle and ends short of the bound by joint_room_margin_rad.
  double joint_brake_acc_rad_s2 = 0.5;
  double joint_room_margin_rad = 0.2;
  // qd_ref passes a first-order low-pass of this time constant (s). Against a target it cannot
  // quite reach (a joint on its bound) the IK's reference alternated between two points from one
  // tick to the next, and the joint PD's damping term turned that into arm torques stepping by
  // 1 Nm every tick: 3697 chatter ticks in 120 s of random chicken-head input, 68 with the
  // filter. Its lag at 0.1 m/s of base speed is about 1 mm of hand position. The alternation
  // itself is not yet understood (issue 10 note).
  double qd_ref_filter_s = 0.01;
  double return_deadband_m = 0.15;
  double return_gain_1_s = 1.0;
  double return_speed_max_m_s = 0.1;
};

// The heading frame the Heading target rides in: on the ground under the base, turned by yaw.
struct HeadingFrame {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  // world
  double yaw_rad = 0.0;
  Eigen::Vector3d vel_m_s = Eigen::Vector3d::Zero();  // the origin's, world
  double yaw_rate_rad_s = 0.0;
};

class ArmTarget {
 public:
  ArmTarget(const model::RobotModel& model, const ArmTargetParams& params);

  // Holds the arm at q's arm angles (Joints) and anchors the target at the measured hand.
  void reset(const model::RobotDynamics& dyn, const model::VectorQ& q);

  // The operator's base velocity [vx, vy (heading frame, m/s), yaw rate (rad/s)] scaled down to
  // what the arm can follow with a world target; unchanged otherwise. Allocates nothing.
  Eigen::Vector3d governBaseVelocity(const model::RobotDynamics& dyn, double heading_yaw_rad,
                                     const Eigen::Vector3d& operator_velocity);

  // One tick: switches source when op.arm_target changed, moves the target by op.ee_twist, and
  // computes the arm's joint reference. Allocates nothing.
  void update(const model::RobotDynamics& dyn, const model::VectorQ& q, const model::VectorV& v,
              const control::OperatorCommand& op, const HeadingFrame& heading, bool frozen,
              double dt_s);

  control::ArmTarget source() const { return source_; }
  const plan::ArmVector& qRef_rad() const { return q_ref_; }
  const plan::ArmVector& qdRef_rad_s() const { return qd_ref_; }
  // The hand's target, world frame (Joints: the hand's measured pose).
  const Eigen::Vector3d& targetPos_m() const { return target_pos_m_; }
  const Eigen::Matrix3d& targetR() const { return target_R_; }
  const plan::ArmReference& ik() const { return ik_.reference(); }
  const plan::EeGovernor& governor() const { return governor_; }
  double baseVelocityScale() const { return base_scale_; }  // 1: nothing refused

 private:
  void anchor(const model::RobotDynamics& dyn, const model::VectorQ& q, const HeadingFrame& h);
  // The base velocity [vx, vy, 0] (base heading frame) that brings the target's offset from the
  // base back within return_deadband_m of the one at the switch; zero inside it.
  Eigen::Vector3d returnVelocity(const model::RobotDynamics& dyn) const;
  // The governor's input in the target's frame (world, or heading for Heading).
  void fillGovernorInput(const model::RobotDynamics& dyn, const control::OperatorCommand& op,
                         const Eigen::Matrix3d& R_frame, const Eigen::Vector3d& origin_m,
                         bool frozen);

  const model::RobotModel& model_;
  ArmTargetParams params_;
  int shoulder_body_ = -1;
  plan::ArmTrackingIk ik_;
  plan::EeGovernor governor_;  // in the target's frame
  plan::EeGovernorInput governor_in_;
  control::ArmTarget source_ = control::ArmTarget::Joints;
  plan::ArmVector q_ref_ = plan::ArmVector::Zero();
  plan::ArmVector qd_ref_ = plan::ArmVector::Zero();
  plan::ArmVector qd_max_rad_s_ = plan::ArmVector::Ones();
  Eigen::Vector3d target_pos_m_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d target_R_ = Eigen::Matrix3d::Identity();
  double base_scale_ = 1.0;
  Eigen::Vector3d anchor_offset_m_ = Eigen::Vector3d::Zero();  // target - base, heading frame
};

}  // namespace quadarm::wbc
