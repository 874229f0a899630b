#include "quadarm/sim/simulation.h"

#include "quadarm/model/robot_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

namespace quadarm::sim {
namespace {

// Terrain geoms are the static geoms of the world body, in geom group 0; the robot's geoms are in
// other groups, so ray casts that look for the ground only see group 0.
constexpr mjtByte kTerrainGroups[mjNGROUP] = {1, 0, 0, 0, 0, 0};

bool startsWith(const char* s, const char* prefix) {
  return s != nullptr && std::string(s).rfind(prefix, 0) == 0;
}

}  // namespace

Simulation::Simulation(const std::string& scene_path, const SimConfig& config)
    : model_(model::loadMjcf(scene_path)), config_(config) {
  if (!(config.physics_rate_hz > 0.0) || !(config.control_rate_hz > 0.0)) {
    throw std::invalid_argument("rates must be positive");
  }
  const double ratio = config.physics_rate_hz / config.control_rate_hz;
  steps_per_control_ = static_cast<int>(std::lround(ratio));
  if (steps_per_control_ < 1 || std::abs(ratio - steps_per_control_) > 1e-9) {
    throw std::invalid_argument("physics_rate_hz (" + std::to_string(config.physics_rate_hz) +
                                ") must be a whole multiple of control_rate_hz (" +
                                std::to_string(config.control_rate_hz) + ")");
  }
  model_->opt.timestep = 1.0 / config.physics_rate_hz;
  control_dt_s_ = steps_per_control_ * model_->opt.timestep;
  if (model_->nu != control::kNumJoints || model_->nq != control::kNq) {
    throw model::ModelError(scene_path + ": expected nq 25 and nu 18, found nq " +
                            std::to_string(model_->nq) + " and nu " + std::to_string(model_->nu));
  }
  data_ = model::makeData(model_.get());
  trunk_body_ = mj_name2id(model_.get(), mjOBJ_BODY, "trunk");
  if (trunk_body_ < 0) throw model::ModelError(scene_path + ": body 'trunk' not found");
  guarded_body_.assign(model_->nbody, 0);
  arm_body_.assign(model_->nbody, 0);
  for (int b = 0; b < model_->nbody; ++b) {
    const char* name = mj_id2name(model_.get(), mjOBJ_BODY, b);
    arm_body_[b] = startsWith(name, "arm_") ? 1 : 0;
    guarded_body_[b] = (b == trunk_body_ || arm_body_[b]) ? 1 : 0;
  }
  for (int f = 0; f < control::kNumFeet; ++f) {
    const std::string name = std::string(model::kFootNames[f]) + "_foot";
    foot_geoms_[f] = mj_name2id(model_.get(), mjOBJ_GEOM, name.c_str());
    if (foot_geoms_[f] < 0) throw model::ModelError(scene_path + ": geom '" + name + "' not found");
  }
  contact_sensor_ = std::make_unique<FootContactSensor>(config.contact_sensor, foot_geoms_);
  enableArmSelfCollision();
  if (!config.payload_body.empty()) {
    const int body = mj_name2id(model_.get(), mjOBJ_BODY, config.payload_body.c_str());
    if (body < 0) {
      throw std::invalid_argument("payload: unknown body '" + config.payload_body + "'");
    }
    if (!(config.payload_mass_kg >= 0.0) || !std::isfinite(config.payload_mass_kg)) {
      throw std::invalid_argument("payload: mass must be finite and >= 0");
    }
    // A point mass at the body's centre of mass adds to its mass and nothing to its inertia
    // about that point; mj_setConst recomputes the derived constants (subtree masses, ...).
    model_->body_mass[body] += config.payload_mass_kg;
    model::MjDataPtr scratch = model::makeData(model_.get());
    mj_setConst(model_.get(), scratch.get());
  }
  for (int j = 0; j < control::kNumJoints; ++j) {
    tau_max_[j] =
        std::min(-model_->actuator_ctrlrange[2 * j], model_->actuator_ctrlrange[2 * j + 1]);
  }
}

void Simulation::enableArmSelfCollision() {
  // The robot's geoms collide only with the terrain (robot contype 1, conaffinity 0). Here the
  // arm's geoms also get contype bit 2 and the trunk's and legs' geoms conaffinity bit 2, so the
  // arm collides with the rest of the robot but not with itself, and legs not with each other.
  // MuJoCo still skips a body and its parent (the arm's base on the trunk).
  for (int g = 0; g < model_->ngeom; ++g) {
    if (isTerrainGeom(g)) continue;
    const int body = model_->geom_bodyid[g];
    if (arm_body_[body]) {
      model_->geom_contype[g] |= 2;
    } else {
      model_->geom_conaffinity[g] |= 2;
    }
  }
}

bool Simulation::selfCollisionNow() {
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if (isTerrainGeom(c.geom1) || isTerrainGeom(c.geom2)) continue;
    if (arm_body_[model_->geom_bodyid[c.geom1]] == arm_body_[model_->geom_bodyid[c.geom2]])
      continue;
    if (counters_.self_collision_first.empty()) {
      const char* n1 = mj_id2name(model_.get(), mjOBJ_GEOM, c.geom1);
      const char* n2 = mj_id2name(model_.get(), mjOBJ_GEOM, c.geom2);
      counters_.self_collision_first = std::string("geom '") + (n1 ? n1 : "?") + "' touched '" +
                                       (n2 ? n2 : "?") + "' at t = " + std::to_string(data_->time) +
                                       " s";
    }
    return true;
  }
  return false;
}

bool Simulation::isTerrainGeom(int geom) const {
  return model_->body_rootid[model_->geom_bodyid[geom]] == 0;
}

int Simulation::robotGeomOnTerrain(const mjContact& contact) const {
  const bool terrain1 = isTerrainGeom(contact.geom1);
  if (terrain1 == isTerrainGeom(contact.geom2)) return -1;  // robot-robot or terrain-terrain
  return terrain1 ? contact.geom2 : contact.geom1;
}

bool Simulation::legTerrainContactNow() {
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    const int geom = robotGeomOnTerrain(c);
    // The trunk's and the arm's contacts are falls (checkFall); the feet's are footholds.
    if (geom < 0 || guarded_body_[model_->geom_bodyid[geom]]) continue;
    if (std::find(foot_geoms_.begin(), foot_geoms_.end(), geom) != foot_geoms_.end()) continue;
    if (counters_.leg_terrain_contact_first.empty()) {
      const char* name = mj_id2name(model_.get(), mjOBJ_GEOM, geom);
      char where[96];
      std::snprintf(where, sizeof where, " at t = %.3f s, at (%.3f, %.3f, %.3f) m", data_->time,
                    c.pos[0], c.pos[1], c.pos[2]);
      counters_.leg_terrain_contact_first =
          std::string("geom '") + (name ? name : "?") + "' touched the terrain" + where;
    }
    return true;
  }
  return false;
}

bool Simulation::footInContact(int foot) const {
  const int geom = foot_geoms_[foot];
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if (c.geom1 == geom || c.geom2 == geom) return true;
  }
  return false;
}

Eigen::Vector3d Simulation::footGroundNormal(int foot) const {
  const int geom = foot_geoms_[foot];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if (c.geom1 != geom && c.geom2 != geom) continue;
    // frame[0:3] points from geom1 to geom2; the ground's normal points into the foot.
    Eigen::Vector3d n(c.frame[0], c.frame[1], c.frame[2]);
    if (c.geom1 == geom) n = -n;
    sum += n;
  }
  return sum.norm() > 0.0 ? Eigen::Vector3d(sum.normalized()) : Eigen::Vector3d::Zero();
}

Eigen::Vector2d Simulation::footSlideVelocity(int foot) const {
  const int geom = foot_geoms_[foot];
  mjtNum vel[6];  // [angular; linear] at the sphere's centre, world axes
  mj_objectVelocity(model_.get(), data_.get(), mjOBJ_GEOM, geom, vel, 0);
  const Eigen::Vector3d w(vel), v(vel + 3);
  const Eigen::Vector3d down(0.0, 0.0, -model_->geom_size[3 * geom]);
  return (v + w.cross(down)).head<2>();
}

double Simulation::terrainFrictionMin() const {
  double mu = std::numeric_limits<double>::infinity();
  for (int g = 0; g < model_->ngeom; ++g) {
    if (!isTerrainGeom(g)) continue;
    if (model_->geom_contype[g] == 0 && model_->geom_conaffinity[g] == 0) continue;  // visual
    mu = std::min(mu, model_->geom_friction[3 * g]);
  }
  return mu;
}

void Simulation::reset(const Eigen::Matrix<double, control::kNq, 1>& q0,
                       const Eigen::Matrix<double, control::kNv, 1>& v0) {
  mj_resetData(model_.get(), data_.get());
  mju_copy(data_->qpos, q0.data(), control::kNq);
  mju_copy(data_->qvel, v0.data(), control::kNv);
  mj_forward(model_.get(), data_.get());
  contact_sensor_->reset(*model_, *data_);
  counters_ = SimCounters{};
}

void Simulation::addPush(const Push& push) {
  const int body = mj_name2id(model_.get(), mjOBJ_BODY, push.body.c_str());
  if (body < 0) throw std::invalid_argument("push: unknown body '" + push.body + "'");
  pushes_.push_back(push);
  push_bodies_.push_back(body);
}

control::RobotState Simulation::state() const {
  control::RobotState s;
  s.t_s = data_->time;
  for (int i = 0; i < control::kNq; ++i) s.q[i] = data_->qpos[i];
  for (int i = 0; i < control::kNv; ++i) s.v[i] = data_->qvel[i];
  contact_sensor_->fill(s);
  return s;
}

void Simulation::applyPushes() {
  mju_zero(data_->xfrc_applied, 6 * model_->nbody);
  for (std::size_t i = 0; i < pushes_.size(); ++i) {
    const Push& p = pushes_[i];
    if (data_->time >= p.start_s && data_->time < p.start_s + p.duration_s) {
      for (int k = 0; k < 3; ++k) data_->xfrc_applied[6 * push_bodies_[i] + k] += p.force_N[k];
    }
  }
}

double Simulation::terrainHeightBelow(const Eigen::Vector3d& point) const {
  const mjtNum start[3] = {point.x(), point.y(), point.z() + 10.0};
  const mjtNum down[3] = {0.0, 0.0, -1.0};
  int geom = -1;
  const mjtNum dist = mj_ray(model_.get(), data_.get(), start, down, kTerrainGroups, 1, -1, &geom);
  return geom < 0 ? 0.0 : start[2] - dist;
}

void Simulation::checkFall() {
  for (int i = 0; i < data_->ncon && !counters_.fell; ++i) {
    const mjContact& c = data_->contact[i];
    const int robot_geom = robotGeomOnTerrain(c);
    if (robot_geom >= 0 && guarded_body_[model_->geom_bodyid[robot_geom]]) {
      counters_.fell = true;
      const char* name = mj_id2name(model_.get(), mjOBJ_GEOM, robot_geom);
      counters_.fall_reason = std::string("geom '") + (name ? name : "?") + "' touched the terrain";
    }
  }
  const Eigen::Vector3d trunk(data_->xpos + 3 * trunk_body_);
  const double height = trunk.z() - terrainHeightBelow(trunk);
  counters_.base_z_min_m = std::min(counters_.base_z_min_m, height);
  if (!counters_.fell && height < config_.fall_trunk_height_m) {
    counters_.fell = true;
    counters_.fall_reason = "trunk height " + std::to_string(height) + " m below " +
                            std::to_string(config_.fall_trunk_height_m) + " m";
  }
}

bool Simulation::stepControlPeriod(const control::JointCommand& command) {
  bool clipped = false;
  bool self_collision = false;
  bool leg_contact = false;
  control::JointCommand::JointVector q, qd;
  for (int step = 0; step < steps_per_control_; ++step) {
    for (int j = 0; j < control::kNumJoints; ++j) {
      q[j] = data_->qpos[7 + j];
      qd[j] = data_->qvel[6 + j];
    }
    applied_tau_ = command.torqueAt(q, qd);
    for (int j = 0; j < control::kNumJoints; ++j) {
      double& tau = applied_tau_[j];
      if (!std::isfinite(tau)) tau = 0.0;  // never hand NaN to the motors
      if (std::abs(tau) > tau_max_[j]) {
        tau = std::copysign(tau_max_[j], tau);
        clipped = true;
      }
      data_->ctrl[j] = tau;
    }
    applyPushes();
    mj_step(model_.get(), data_.get());
    checkFall();
    self_collision = self_collision || selfCollisionNow();
    leg_contact = leg_contact || legTerrainContactNow();
  }
  contact_sensor_->sample(*model_, *data_);
  ++counters_.control_ticks;
  if (self_collision) ++counters_.self_collision_ticks;
  if (leg_contact) ++counters_.leg_terrain_contact_ticks;
  if (clipped) ++counters_.torque_clipped_ticks;
  return !counters_.fell;
}

}  // namespace quadarm::sim
