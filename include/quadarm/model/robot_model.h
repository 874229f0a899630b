#pragma once
// The robot's description: dimensions, names, limits and frame ids, loaded once from the MJCF and
// never changed (the model half of the model/data split; per-tick buffers live in RobotDynamics).
// The controller owns its own RobotModel, built from the robot's MJCF alone (no terrain), so it
// never shares the simulator's mjModel.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "quadarm/control/robot_state.h"
#include "quadarm/model/mujoco_handles.h"

namespace quadarm::model {

using control::kNq;
using control::kNumFeet;
using control::kNumJoints;
using control::kNv;

inline constexpr int kNu = 18;
inline constexpr const char* kFootNames[kNumFeet] = {"FL", "FR", "HL", "HR"};

struct JointLimits {
  bool position_limited = false;
  double q_min_rad = 0.0;
  double q_max_rad = 0.0;
  double tau_max_Nm = 0.0;    // symmetric: |tau| <= tau_max (the motor's ctrlrange)
  double qd_max_rad_s = 0.0;  // symmetric speed limit
};

class RobotModel {
 public:
  // Loads the robot MJCF (or a scene that includes it) and checks it has the layout the controller
  // expects: a free joint first, then 18 hinge joints in the order FL, FR, HL, HR (hip, thigh,
  // calf), arm j1..j6, one motor per joint in the same order, foot sites FL..HR, an `ee` site,
  // a `stand` keyframe and the numeric `joint_velocity_limit_rad_s`. Throws ModelError naming the
  // file, the item, the expected and the actual value.
  explicit RobotModel(const std::string& mjcf_path);

  const mjModel& mj() const { return *model_; }
  const std::string& path() const { return path_; }

  const std::string& jointName(int joint) const { return joint_names_[joint]; }
  const JointLimits& limits(int joint) const { return limits_[joint]; }
  double totalMass_kg() const { return total_mass_kg_; }
  double footRadius_m() const { return foot_radius_m_; }

  int trunkBody() const { return trunk_body_; }
  int footSite(int foot) const { return foot_sites_[foot]; }
  int footGeom(int foot) const { return foot_geoms_[foot]; }
  int eeSite() const { return ee_site_; }

  // Foot sites and geoms are named FL_foot .. HR_foot. The `stand` keyframe's configuration (25).
  const Eigen::Matrix<double, kNq, 1>& standPose() const { return stand_q_; }
  // Height of the trunk's highest point above z = 0 in the stand keyframe (m).
  double standTrunkTopHeight_m() const { return stand_height_m_; }

 private:
  std::string path_;
  MjModelPtr model_;
  std::array<std::string, kNumJoints> joint_names_;
  std::array<JointLimits, kNumJoints> limits_;
  double total_mass_kg_ = 0.0;
  double foot_radius_m_ = 0.0;
  int trunk_body_ = -1;
  std::array<int, kNumFeet> foot_sites_{};
  std::array<int, kNumFeet> foot_geoms_{};
  int ee_site_ = -1;
  Eigen::Matrix<double, kNq, 1> stand_q_;
  double stand_height_m_ = 0.0;
};

}  // namespace quadarm::model
