#pragma once
// The physics loop: MuJoCo at the physics rate, a controller at the control rate, zero-order hold
// of the JointCommand in between, and the joint PD of the command applied at the physics rate as a
// motor driver would. Torques beyond the motor limits are clipped and counted.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "quadarm/control/joint_command.h"
#include "quadarm/control/robot_state.h"
#include "quadarm/model/mujoco_handles.h"
#include "quadarm/sim/foot_contact_sensor.h"

namespace quadarm::sim {

struct SimConfig {
  double physics_rate_hz = 1000.0;
  double control_rate_hz = 500.0;  // must divide the physics rate
  // The run counts as a fall when the trunk origin is less than this above the terrain below it
  // (the stand pose has it about 0.42 m up).
  double fall_trunk_height_m = 0.20;
  // An unmodelled load: mass added to one body of the simulated robot only, as a point mass at
  // that body's centre of mass (the controller's model is untouched). Empty body: none.
  std::string payload_body;
  double payload_mass_kg = 0.0;
  FootContactSensorParams contact_sensor;  // what state() reports of the feet's contacts
};

// A force on a body's centre of mass, in the world frame, over [start_s, start_s + duration_s).
struct Push {
  std::string body;
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct SimCounters {
  long control_ticks = 0;
  long torque_clipped_ticks = 0;  // control periods in which any joint's torque was clipped
  bool fell = false;
  std::string fall_reason;    // which geom touched the terrain, or the trunk height
  double base_z_min_m = 1e9;  // lowest trunk height above the terrain seen
  // Control periods in which an arm geom touched the trunk or a leg (robot-robot contacts are
  // simulated between the arm and the rest of the robot, docs/metrics.md).
  long self_collision_ticks = 0;
  std::string self_collision_first;  // the first such contact: which geoms, when
  // Control periods in which a leg touched the terrain other than by its foot sphere: a shin on a
  // tread's nose going down stairs, a thigh on a ramp's edge. Blind, the controller cannot see it.
  long leg_terrain_contact_ticks = 0;
  std::string leg_terrain_contact_first;  // the first such contact: which geom, when, where
};

class Simulation {
 public:
  // Loads the scene (an MJCF that includes the robot). Throws model::ModelError or
  // std::invalid_argument (rates) with a message naming the problem.
  Simulation(const std::string& scene_path, const SimConfig& config);

  // Puts the robot at q0 (25) with velocity v0 (24) and time 0.
  void reset(const Eigen::Matrix<double, control::kNq, 1>& q0,
             const Eigen::Matrix<double, control::kNv, 1>& v0);

  void addPush(const Push& push);  // throws std::invalid_argument for an unknown body

  // The measured state, with the foot contact sensors' reading (one control period old).
  control::RobotState state() const;
  // Advances one control period holding `command`. Returns false once the robot has fallen.
  bool stepControlPeriod(const control::JointCommand& command);

  // Torques applied in the last physics step (after clipping), Nm.
  const control::JointCommand::JointVector& appliedTorque() const { return applied_tau_; }
  const SimCounters& counters() const { return counters_; }
  double time_s() const { return data_->time; }
  int physicsStepsPerControl() const { return steps_per_control_; }
  double controlPeriod_s() const { return control_dt_s_; }
  // Height of the terrain below a world (x, y), from a ray cast against terrain geoms (m).
  double terrainHeightBelow(const Eigen::Vector3d& point) const;
  // True when the foot's geom (FL, FR, HL, HR) touches the terrain now.
  bool footInContact(int foot) const;
  // Horizontal sliding velocity of the foot's material point at the bottom of its sphere (world,
  // m/s): centre velocity + w x (-r z). A foot that rolls as the shank turns does not slide.
  Eigen::Vector2d footSlideVelocity(int foot) const;
  // The terrain's unit normal under the foot (world, pointing up: MuJoCo's contact frame of its
  // contacts with the terrain, averaged), or zero when it touches nothing.
  Eigen::Vector3d footGroundNormal(int foot) const;
  // The smallest friction coefficient of any terrain geom (what the controller's mu may not
  // exceed: terrain geoms have priority, so contacts take their friction).
  double terrainFrictionMin() const;

  const mjModel& mjmodel() const { return *model_; }
  const mjData& mjdata() const { return *data_; }

 private:
  void applyPushes();
  void checkFall();
  bool selfCollisionNow();
  bool legTerrainContactNow();
  // The terrain is every geom on the world body (the scenes' static geoms).
  bool isTerrainGeom(int geom) const;
  // The robot's geom in a contact between the robot and the terrain; -1 for any other contact.
  int robotGeomOnTerrain(const mjContact& contact) const;
  void enableArmSelfCollision();

  model::MjModelPtr model_;
  model::MjDataPtr data_;
  SimConfig config_;
  int steps_per_control_ = 2;
  double control_dt_s_ = 0.002;
  int trunk_body_ = -1;
  std::vector<char> guarded_body_;  // bodies whose touching the terrain is a fall (trunk, arm)
  std::vector<char> arm_body_;      // bodies of the arm (names arm_*)
  std::array<int, control::kNumFeet> foot_geoms_{};
  std::unique_ptr<FootContactSensor> contact_sensor_;  // made once the feet's geoms are known
  std::vector<Push> pushes_;
  std::vector<int> push_bodies_;
  control::JointCommand::JointVector applied_tau_ = control::JointCommand::JointVector::Zero();
  control::JointCommand::JointVector tau_max_ = control::JointCommand::JointVector::Zero();
  SimCounters counters_;
};

}  // namespace quadarm::sim
