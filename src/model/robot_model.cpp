#include "quadarm/model/robot_model.h"

#include <cmath>
#include <sstream>

namespace quadarm::model {
namespace {

const char* const kExpectedJoints[kNumJoints] = {
    "FL_hip_joint",   "FL_thigh_joint", "FL_calf_joint",  "FR_hip_joint",  "FR_thigh_joint",
    "FR_calf_joint",  "HL_hip_joint",   "HL_thigh_joint", "HL_calf_joint", "HR_hip_joint",
    "HR_thigh_joint", "HR_calf_joint",  "arm_j1",         "arm_j2",        "arm_j3",
    "arm_j4",         "arm_j5",         "arm_j6"};

[[noreturn]] void fail(const std::string& path, const std::string& item,
                       const std::string& expected, const std::string& actual) {
  throw ModelError(path + ": " + item + ": expected " + expected + ", found " + actual);
}

int requireId(const mjModel& m, const std::string& path, mjtObj type, const std::string& name,
              const char* kind) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) fail(path, std::string(kind) + " '" + name + "'", "to exist", "none");
  return id;
}

}  // namespace

RobotModel::RobotModel(const std::string& mjcf_path)
    : path_(mjcf_path), model_(loadMjcf(mjcf_path)) {
  const mjModel& m = *model_;
  if (m.nq != kNq) fail(path_, "nq", std::to_string(kNq), std::to_string(m.nq));
  if (m.nv != kNv) fail(path_, "nv", std::to_string(kNv), std::to_string(m.nv));
  if (m.nu != kNu) fail(path_, "nu", std::to_string(kNu), std::to_string(m.nu));
  if (m.njnt < 1 + kNumJoints || m.jnt_type[0] != mjJNT_FREE) {
    fail(path_, "first joint", "a free joint", "another joint type");
  }

  const int velocity_limits =
      requireId(m, path_, mjOBJ_NUMERIC, "joint_velocity_limit_rad_s", "numeric");
  if (m.numeric_size[velocity_limits] != kNumJoints) {
    fail(path_, "numeric 'joint_velocity_limit_rad_s' size", std::to_string(kNumJoints),
         std::to_string(m.numeric_size[velocity_limits]));
  }
  const mjtNum* qd_max = m.numeric_data + m.numeric_adr[velocity_limits];

  for (int j = 0; j < kNumJoints; ++j) {
    const int jnt = 1 + j;
    const char* name = mj_id2name(&m, mjOBJ_JOINT, jnt);
    const std::string actual = name ? name : "(unnamed)";
    if (actual != kExpectedJoints[j]) {
      fail(path_, "joint " + std::to_string(jnt), std::string("'") + kExpectedJoints[j] + "'",
           "'" + actual + "'");
    }
    if (m.jnt_type[jnt] != mjJNT_HINGE)
      fail(path_, "joint '" + actual + "' type", "hinge", "other");
    // The actuator of joint j must be the j-th motor, so that ctrl[j] is joint j's torque.
    if (m.actuator_trnid[2 * j] != jnt || m.actuator_trntype[j] != mjTRN_JOINT) {
      fail(path_, "actuator " + std::to_string(j), "a motor on '" + actual + "'", "another target");
    }
    if (!m.actuator_ctrllimited[j]) {
      fail(path_, "actuator " + std::to_string(j) + " ctrllimited", "true", "false");
    }
    JointLimits& lim = limits_[j];
    joint_names_[j] = actual;
    lim.position_limited = m.jnt_limited[jnt] != 0;
    lim.q_min_rad = m.jnt_range[2 * jnt];
    lim.q_max_rad = m.jnt_range[2 * jnt + 1];
    lim.tau_max_Nm = std::min(-m.actuator_ctrlrange[2 * j], m.actuator_ctrlrange[2 * j + 1]) *
                     std::abs(m.actuator_gear[6 * j]);
    lim.qd_max_rad_s = qd_max[j];
    if (!(lim.tau_max_Nm > 0.0)) {
      fail(path_, "actuator " + std::to_string(j) + " ctrlrange", "symmetric about 0", "not");
    }
  }

  trunk_body_ = requireId(m, path_, mjOBJ_BODY, "trunk", "body");
  for (int f = 0; f < kNumFeet; ++f) {
    const std::string foot = std::string(kFootNames[f]) + "_foot";
    foot_sites_[f] = requireId(m, path_, mjOBJ_SITE, foot, "site");
    foot_geoms_[f] = requireId(m, path_, mjOBJ_GEOM, foot, "geom");
  }
  foot_radius_m_ = m.geom_size[3 * foot_geoms_[0]];
  ee_site_ = requireId(m, path_, mjOBJ_SITE, "ee", "site");

  for (int b = 0; b < m.nbody; ++b) total_mass_kg_ += m.body_mass[b];

  const int stand = requireId(m, path_, mjOBJ_KEY, "stand", "keyframe");
  for (int i = 0; i < kNq; ++i) stand_q_[i] = m.key_qpos[stand * m.nq + i];

  // Trunk top: the highest corner of the trunk's geoms in the stand keyframe.
  MjDataPtr d = makeData(&m);
  mju_copy(d->qpos, stand_q_.data(), kNq);
  mj_kinematics(&m, d.get());
  const int trunk_geom = requireId(m, path_, mjOBJ_GEOM, "trunk", "geom");
  const mjtNum* R = d->geom_xmat + 9 * trunk_geom;
  const mjtNum* size = m.geom_size + 3 * trunk_geom;
  // For a box, the top is the centre height plus the half extents projected on world z.
  stand_height_m_ = d->geom_xpos[3 * trunk_geom + 2] + std::abs(R[6]) * size[0] +
                    std::abs(R[7]) * size[1] + std::abs(R[8]) * size[2];
}

}  // namespace quadarm::model
