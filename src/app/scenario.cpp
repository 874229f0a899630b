#include "quadarm/app/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "quadarm/app/metrics.h"
#include "quadarm/app/yaml_reader.h"
#include "quadarm/model/input_file.h"

namespace quadarm::app {
namespace fs = std::filesystem;

namespace {

constexpr double kMaxLinearSpeed_m_s = 2.0;
constexpr double kMaxAngularSpeed_rad_s = 5.0;
constexpr double kMaxPushForce_N = 2000.0;
constexpr double kMaxGain = 1e5;

std::string resolveScene(const YamlReader& in, const YAML::Node& node) {
  const std::string scene = in.string(node, "scene");
  const bool is_path = scene.find('/') != std::string::npos || scene.ends_with(".xml");
  const fs::path candidate = is_path ? fs::path(in.file()).parent_path() / scene
                                     : fs::path(modelsDir()) / "scenes" / (scene + ".xml");
  if (const auto problem = model::notARegularFile(candidate.string())) {
    in.fail(node, "scene", "a scene name (flat, slope20, stairs10, ledge15) or an MJCF file",
            "'" + scene + "' (" + *problem + " at " + candidate.string() + ")");
  }
  return candidate.lexically_normal().string();
}

control::Mode readMode(const YamlReader& in, const YAML::Node& node, const std::string& field) {
  const int i = in.choice(node, field, {"stand", "manipulation", "locomanipulation"});
  return static_cast<control::Mode>(i);
}

void readPoseGains(const YamlReader& in, const YAML::Node& node, const std::string& field,
                   wbc::PoseGains& out) {
  in.requireMap(node, field, {"kp_lin", "kd_lin", "kp_ang", "kd_ang"});
  const auto gain = [&](const char* key, double& value) {
    if (node[key]) value = in.number(node[key], field + "." + key, 0, kMaxGain);
  };
  gain("kp_lin", out.kp_lin);
  gain("kd_lin", out.kd_lin);
  gain("kp_ang", out.kp_ang);
  gain("kd_ang", out.kd_ang);
}

// controller.wbc: the manipulation stack's keys into `out`; the core's keys (friction, force
// bounds, look-ahead, iterations), which hold for every mode, into `out` and `trot` alike.
void readWbc(const YamlReader& in, const YAML::Node& node, wbc::ManipulationConfig& out,
             wbc::TrotConfig& trot) {
  const std::string f = "controller.wbc";
  in.requireMap(
      node, f,
      {"ee_gains", "base_gains", "friction_mu", "f_min_N", "f_max_N", "joint_limit_lookahead_k",
       "ee_bound_half_extent_m", "ee_min_height_m", "qp_max_iterations"});
  if (node["ee_gains"]) readPoseGains(in, node["ee_gains"], f + ".ee_gains", out.ee_gains);
  if (node["base_gains"]) readPoseGains(in, node["base_gains"], f + ".base_gains", out.base_gains);
  for (wbc::CoreConfig* core :
       {static_cast<wbc::CoreConfig*>(&out), static_cast<wbc::CoreConfig*>(&trot)}) {
    if (node["friction_mu"])
      core->friction.mu = in.number(node["friction_mu"], f + ".friction_mu", 0.05, 2.0);
    if (node["f_min_N"])
      core->friction.f_min_N = in.number(node["f_min_N"], f + ".f_min_N", 0.0, 200.0);
    if (node["f_max_N"])
      core->friction.f_max_N = in.number(node["f_max_N"], f + ".f_max_N", 10.0, 5000.0);
    if (node["joint_limit_lookahead_k"]) {
      core->joint_limits.lookahead_k =
          in.number(node["joint_limit_lookahead_k"], f + ".joint_limit_lookahead_k", 1.0, 100.0);
    }
    if (node["qp_max_iterations"]) {
      core->qp_max_iterations = static_cast<int>(
          in.integer(node["qp_max_iterations"], f + ".qp_max_iterations", 0, 100000));
    }
  }
  if (node["ee_bound_half_extent_m"]) {
    out.ee_limits.box_half_extent_m =
        in.vector<3>(node["ee_bound_half_extent_m"], f + ".ee_bound_half_extent_m", 0.0, 2.0);
  }
  if (node["ee_min_height_m"]) {
    out.ee_limits.min_height_m =
        in.number(node["ee_min_height_m"], f + ".ee_min_height_m", 0.0, 2.0);
  }
}

void readTrot(const YamlReader& in, const YAML::Node& node, wbc::TrotConfig& out) {
  const std::string f = "controller.trot";
  in.requireMap(node, f,
                {"period_s", "duty_factor", "swing_height_m", "contact_ramp_ticks", "max_step_m",
                 "foot_reach_radius_m", "velocity_weight", "step_weight", "velocity_feedback_gain",
                 "replan_velocity_error_m_s", "capture_point_bound"});
  if (node["capture_point_bound"]) {
    out.capture_point_bound = in.boolean(node["capture_point_bound"], f + ".capture_point_bound");
  }
  if (node["replan_velocity_error_m_s"]) {
    out.replan_velocity_error_m_s =
        in.number(node["replan_velocity_error_m_s"], f + ".replan_velocity_error_m_s", 0.01, 100.0);
  }
  if (node["velocity_feedback_gain"]) {
    out.velocity_feedback_gain =
        in.number(node["velocity_feedback_gain"], f + ".velocity_feedback_gain", 0.0, 1.0);
  }
  if (node["max_step_m"]) {
    out.mpc.max_step_m = in.vector<2>(node["max_step_m"], f + ".max_step_m", 0.01, 0.5);
  }
  if (node["foot_reach_radius_m"]) {
    out.mpc.foot_reach_radius_m =
        in.number(node["foot_reach_radius_m"], f + ".foot_reach_radius_m", 0.01, 0.5);
  }
  if (node["velocity_weight"]) {
    out.mpc.velocity_weight = in.number(node["velocity_weight"], f + ".velocity_weight", 1e-6, 1e6);
  }
  if (node["step_weight"]) {
    out.mpc.step_weight = in.number(node["step_weight"], f + ".step_weight", 0.0, 1e6);
  }
  if (node["period_s"]) out.gait.period_s = in.number(node["period_s"], f + ".period_s", 0.2, 2.0);
  if (node["duty_factor"]) {
    out.gait.duty_factor = in.number(node["duty_factor"], f + ".duty_factor", 0.5, 0.9);
  }
  if (node["swing_height_m"]) {
    out.swing.swing_height_m = in.number(node["swing_height_m"], f + ".swing_height_m", 0.0, 0.3);
  }
  if (node["contact_ramp_ticks"]) {
    out.gait.contact_ramp_ticks =
        static_cast<int>(in.integer(node["contact_ramp_ticks"], f + ".contact_ramp_ticks", 0, 100));
  }
}

void readController(const YamlReader& in, const YAML::Node& node, ControllerConfig& out) {
  in.requireMap(node, "controller", {"type", "stand_pd", "wbc", "trot"});
  if (node["type"]) {
    const int type = in.choice(node["type"], "controller.type", {"stand_pd", "wbc"});
    out.type = type == 0 ? "stand_pd" : "wbc";
  }
  if (node["wbc"]) readWbc(in, node["wbc"], out.wbc, out.trot);
  if (node["trot"]) readTrot(in, node["trot"], out.trot);
  if (const YAML::Node g = node["stand_pd"]) {
    in.requireMap(g, "controller.stand_pd",
                  {"kp_leg_Nm_rad", "kd_leg_Nm_s_rad", "kp_arm_Nm_rad", "kd_arm_Nm_s_rad"});
    const auto gain = [&](const char* key, double& value) {
      if (g[key]) value = in.number(g[key], std::string("controller.stand_pd.") + key, 0, kMaxGain);
    };
    gain("kp_leg_Nm_rad", out.stand.kp_leg_Nm_rad);
    gain("kd_leg_Nm_s_rad", out.stand.kd_leg_Nm_s_rad);
    gain("kp_arm_Nm_rad", out.stand.kp_arm_Nm_rad);
    gain("kd_arm_Nm_s_rad", out.stand.kd_arm_Nm_s_rad);
  }
}

TimelineEvent readEvent(const YamlReader& in, const YAML::Node& node, const std::string& field,
                        double duration_s) {
  in.requireMap(node, field,
                {"at_s", "for_s", "ee_twist", "base_velocity", "mode", "arm_target", "push",
                 "random_teleop"});
  TimelineEvent e;
  if (!node["at_s"]) in.fail(node, field + ".at_s", "a start time in s", "nothing");
  e.at_s = in.number(node["at_s"], field + ".at_s", 0.0, duration_s);
  if (node["for_s"]) e.for_s = in.number(node["for_s"], field + ".for_s", 0.0, kMaxDuration_s);

  int kinds = 0;
  if (const YAML::Node t = node["ee_twist"]) {
    ++kinds;
    e.kind = TimelineEvent::Kind::EeTwist;
    in.requireMap(t, field + ".ee_twist", {"linear_m_s", "angular_rad_s"});
    if (t["linear_m_s"]) {
      e.ee_twist.head<3>() = in.vector<3>(t["linear_m_s"], field + ".ee_twist.linear_m_s",
                                          -kMaxLinearSpeed_m_s, kMaxLinearSpeed_m_s);
    }
    if (t["angular_rad_s"]) {
      e.ee_twist.tail<3>() = in.vector<3>(t["angular_rad_s"], field + ".ee_twist.angular_rad_s",
                                          -kMaxAngularSpeed_rad_s, kMaxAngularSpeed_rad_s);
    }
  }
  if (const YAML::Node b = node["base_velocity"]) {
    ++kinds;
    e.kind = TimelineEvent::Kind::BaseVelocity;
    in.requireMap(b, field + ".base_velocity", {"vx_m_s", "vy_m_s", "yaw_rate_rad_s"});
    const char* keys[3] = {"vx_m_s", "vy_m_s", "yaw_rate_rad_s"};
    const double limits[3] = {kMaxLinearSpeed_m_s, kMaxLinearSpeed_m_s, kMaxAngularSpeed_rad_s};
    for (int i = 0; i < 3; ++i) {
      if (b[keys[i]]) {
        e.base_velocity[i] =
            in.number(b[keys[i]], field + ".base_velocity." + keys[i], -limits[i], limits[i]);
      }
    }
  }
  if (const YAML::Node m = node["mode"]) {
    ++kinds;
    e.kind = TimelineEvent::Kind::Mode;
    e.mode = readMode(in, m, field + ".mode");
  }
  if (const YAML::Node a = node["arm_target"]) {
    ++kinds;
    e.kind = TimelineEvent::Kind::ArmTarget;
    e.arm_target = static_cast<control::ArmTarget>(
        in.choice(a, field + ".arm_target", {"joints", "world", "heading"}));
  }
  if (const YAML::Node p = node["push"]) {
    ++kinds;
    e.kind = TimelineEvent::Kind::Push;
    in.requireMap(p, field + ".push", {"body", "force_N"});
    if (!p["body"] || !p["force_N"]) {
      in.fail(p, field + ".push", "both 'body' and 'force_N'", YamlReader::describe(p));
    }
    e.push.body = in.string(p["body"], field + ".push.body");
    e.push.force_N =
        in.vector<3>(p["force_N"], field + ".push.force_N", -kMaxPushForce_N, kMaxPushForce_N);
    if (!node["for_s"]) in.fail(node, field + ".for_s", "a push duration in s", "nothing");
    e.push.start_s = e.at_s;
    e.push.duration_s = e.for_s;
  }
  if (const YAML::Node r = node["random_teleop"]) {
    ++kinds;
    e.kind = TimelineEvent::Kind::RandomTeleop;
    const std::string f = field + ".random_teleop";
    in.requireMap(r, f,
                  {"seed", "max_linear_m_s", "max_angular_rad_s", "hold_s", "push_force_N",
                   "push_trunk_force_N", "push_s", "push_every_s", "base_vx_m_s", "base_vy_max_m_s",
                   "base_yaw_rate_max_rad_s", "mode_every_s"});
    if (!node["for_s"]) in.fail(node, field + ".for_s", "the interval's length in s", "nothing");
    RandomTeleop& out = e.random;
    if (r["seed"]) out.seed = static_cast<unsigned>(in.number(r["seed"], f + ".seed", 0, 1e9));
    if (r["max_linear_m_s"]) {
      out.max_linear_m_s =
          in.number(r["max_linear_m_s"], f + ".max_linear_m_s", 0.0, kMaxLinearSpeed_m_s);
    }
    if (r["max_angular_rad_s"]) {
      out.max_angular_rad_s =
          in.number(r["max_angular_rad_s"], f + ".max_angular_rad_s", 0.0, kMaxAngularSpeed_rad_s);
    }
    // An interval [min, max] (s) with min <= max, each within [lo, kMaxDuration_s].
    const auto range = [&](const char* key, double lo, double& min_s, double& max_s) {
      if (!r[key]) return;
      const Eigen::Vector2d v = in.vector<2>(r[key], f + "." + key, lo, kMaxDuration_s);
      if (v[0] > v[1]) {
        in.fail(r[key], f + "." + key, "[min, max] with min <= max", YamlReader::describe(r[key]));
      }
      min_s = v[0];
      max_s = v[1];
    };
    range("hold_s", 0.01, out.hold_min_s, out.hold_max_s);
    if (r["push_force_N"]) {
      out.push_force_N = in.number(r["push_force_N"], f + ".push_force_N", 0.0, kMaxPushForce_N);
    }
    if (r["push_trunk_force_N"]) {
      out.push_trunk_force_N =
          in.number(r["push_trunk_force_N"], f + ".push_trunk_force_N", 0.0, kMaxPushForce_N);
    }
    if (r["push_s"]) out.push_s = in.number(r["push_s"], f + ".push_s", 0.001, 10.0);
    if (r["base_vx_m_s"]) {
      const Eigen::Vector2d v = in.vector<2>(r["base_vx_m_s"], f + ".base_vx_m_s",
                                             -kMaxLinearSpeed_m_s, kMaxLinearSpeed_m_s);
      if (v[0] > v[1]) {
        in.fail(r["base_vx_m_s"], f + ".base_vx_m_s", "[min, max] with min <= max",
                YamlReader::describe(r["base_vx_m_s"]));
      }
      out.base_vx_min_m_s = v[0];
      out.base_vx_max_m_s = v[1];
    }
    if (r["base_vy_max_m_s"]) {
      out.base_vy_max_m_s =
          in.number(r["base_vy_max_m_s"], f + ".base_vy_max_m_s", 0.0, kMaxLinearSpeed_m_s);
    }
    if (r["base_yaw_rate_max_rad_s"]) {
      out.base_yaw_rate_max_rad_s =
          in.number(r["base_yaw_rate_max_rad_s"], f + ".base_yaw_rate_max_rad_s", 0.0,
                    kMaxAngularSpeed_rad_s);
    }
    range("push_every_s", 0.05, out.push_every_min_s, out.push_every_max_s);
    range("mode_every_s", 0.5, out.mode_every_min_s, out.mode_every_max_s);
  }
  if (kinds != 1) {
    in.fail(node, field,
            "exactly one of ee_twist, base_velocity, mode, arm_target, push, random_teleop",
            std::to_string(kinds) + " of them");
  }
  return e;
}

Expectation readExpectation(const YamlReader& in, const std::string& key, const YAML::Node& node) {
  const std::string field = "expect." + key;
  const MetricInfo* info = findMetric(key);
  if (info == nullptr) in.fail(node, field, "a metric name from docs/metrics.md", "'" + key + "'");
  Expectation x;
  x.metric = key;
  if (info->type == MetricType::Text) {
    in.fail(node, field, "a number or true/false metric (texts are not expectable)",
            "the text metric '" + key + "'");
  }
  if (info->type == MetricType::Boolean) {
    x.kind = Expectation::Kind::Equals;
    x.is_bool = true;
    x.bool_value = in.boolean(node, field);
    return x;
  }
  in.requireMap(node, field, {"max", "min", "equals"});
  if (node.size() != 1) in.fail(node, field, "exactly one of max, min, equals", "several");
  const auto kv = *node.begin();
  const std::string op = kv.first.Scalar();
  x.kind = op == "max" ? Expectation::Kind::Max
                       : (op == "min" ? Expectation::Kind::Min : Expectation::Kind::Equals);
  x.value = in.number(kv.second, field + "." + op, -1e12, 1e12);
  return x;
}

}  // namespace

double minDuration_s(const sim::SimConfig& sim) {
  return 1.0 / sim.control_rate_hz;
}

std::string durationError(const std::string& source, double value_s, const std::string& found,
                          const sim::SimConfig& sim) {
  if (std::isfinite(value_s) && value_s >= minDuration_s(sim) && value_s <= kMaxDuration_s) {
    return {};
  }
  std::ostringstream msg;
  msg << source << ": expected a number of seconds in [" << minDuration_s(sim) << ", "
      << kMaxDuration_s << "] (at least one control period at " << sim.control_rate_hz
      << " Hz), found '" << model::oneLine(found) << "'";
  return msg.str();
}

std::string modelsDir() {
  if (const char* env = std::getenv("QUADARM_MODELS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return QUADARM_DEFAULT_MODELS_DIR;
}

Scenario loadScenario(const std::string& path) {
  const YamlReader in(path);
  const YAML::Node root = in.parseFile();
  in.requireMap(
      root, "",
      {"format_version", "name", "description", "scene", "robot", "duration_s", "physics_rate_hz",
       "control_rate_hz", "initial", "controller", "timeline", "expect", "payload"});
  Scenario s;
  s.path = path;
  if (!root["format_version"]) in.fail(root, "format_version", "1", "nothing");
  in.integer(root["format_version"], "format_version", kScenarioFormatVersion,
             kScenarioFormatVersion);
  s.name = root["name"] ? in.string(root["name"], "name") : fs::path(path).stem().string();
  // The name goes into the metrics JSON, which must be UTF-8; the file's own text was checked
  // when it was parsed, a default taken from the file name was not.
  if (!model::isValidUtf8(s.name)) {
    in.fail(root, "name", "UTF-8 text (the default is the file name)", "bytes that are not UTF-8");
  }
  if (root["description"]) s.description = in.string(root["description"], "description");
  if (!root["scene"]) in.fail(root, "scene", "a scene name or MJCF path", "nothing");
  s.scene_path = resolveScene(in, root["scene"]);
  s.robot_path = (fs::path(modelsDir()) / "quadarm.xml").string();
  if (root["robot"]) {
    const fs::path robot = fs::path(path).parent_path() / in.string(root["robot"], "robot");
    if (const auto problem = model::notARegularFile(robot.string())) {
      in.fail(root["robot"], "robot", "an MJCF file", *problem + " at " + robot.string());
    }
    s.robot_path = robot.string();
  }
  // Rates are whole numbers of Hz, so that "a whole divisor" below is exact.
  long physics_hz = std::lround(s.sim.physics_rate_hz);
  long control_hz = std::lround(s.sim.control_rate_hz);
  if (root["physics_rate_hz"]) {
    physics_hz = in.integer(root["physics_rate_hz"], "physics_rate_hz", 100, 20000);
  }
  if (root["control_rate_hz"]) {
    control_hz = in.integer(root["control_rate_hz"], "control_rate_hz", 10, 20000);
  }
  if (control_hz > physics_hz || physics_hz % control_hz != 0) {
    in.fail(root["control_rate_hz"] ? root["control_rate_hz"] : root, "control_rate_hz",
            "a whole divisor of physics_rate_hz (" + std::to_string(physics_hz) + ")",
            std::to_string(control_hz));
  }
  s.sim.physics_rate_hz = static_cast<double>(physics_hz);
  s.sim.control_rate_hz = static_cast<double>(control_hz);
  if (!root["duration_s"]) in.fail(root, "duration_s", "a duration in s", "nothing");
  s.duration_s = in.number(root["duration_s"], "duration_s", minDuration_s(s.sim), kMaxDuration_s);

  if (const YAML::Node p = root["payload"]) {
    in.requireMap(p, "payload", {"body", "mass_kg"});
    if (!p["body"] || !p["mass_kg"]) {
      in.fail(p, "payload", "both 'body' and 'mass_kg'", YamlReader::describe(p));
    }
    s.sim.payload_body = in.string(p["body"], "payload.body");
    s.sim.payload_mass_kg = in.number(p["mass_kg"], "payload.mass_kg", 0.0, 20.0);
  }
  if (const YAML::Node init = root["initial"]) {
    in.requireMap(init, "initial", {"mode", "base_offset_m", "yaw_rad"});
    if (init["mode"]) s.initial_mode = readMode(in, init["mode"], "initial.mode");
    if (init["base_offset_m"]) {
      s.initial_base_offset_m =
          in.vector<3>(init["base_offset_m"], "initial.base_offset_m", -100, 100);
    }
    if (init["yaw_rad"])
      s.initial_yaw_rad = in.number(init["yaw_rad"], "initial.yaw_rad", -M_PI, M_PI);
  }
  if (root["controller"]) readController(in, root["controller"], s.controller);
  s.controller.wbc.control_dt_s = 1.0 / s.sim.control_rate_hz;
  s.controller.trot.control_dt_s = s.controller.wbc.control_dt_s;
  s.controller.trot.gait.control_period_s = s.controller.wbc.control_dt_s;
  s.controller.mode = s.initial_mode;
  if (s.controller.type == "wbc" && s.initial_mode == control::Mode::Stand) {
    in.fail(root["initial"] ? root["initial"] : root, "initial.mode",
            "manipulation or locomanipulation (the whole-body controller's modes)",
            std::string("'") + control::toString(s.initial_mode) + "'");
  }
  if (s.controller.type == "wbc" && s.initial_mode == control::Mode::LocoManipulation) {
    try {
      const plan::GaitSchedule check(s.controller.trot.gait);
    } catch (const std::invalid_argument& e) {
      in.fail(root["controller"] ? root["controller"] : root, "controller.trot",
              "a valid trot schedule", e.what());
    }
  }

  if (const YAML::Node timeline = root["timeline"]) {
    if (!timeline.IsSequence())
      in.fail(timeline, "timeline", "a list of events", YamlReader::describe(timeline));
    for (std::size_t i = 0; i < timeline.size(); ++i) {
      s.timeline.push_back(
          readEvent(in, timeline[i], "timeline[" + std::to_string(i) + "]", s.duration_s));
    }
    std::stable_sort(
        s.timeline.begin(), s.timeline.end(),
        [](const TimelineEvent& a, const TimelineEvent& b) { return a.at_s < b.at_s; });
  }
  if (const YAML::Node expect = root["expect"]) {
    if (!expect.IsMap())
      in.fail(expect, "expect", "a map of metric: threshold", YamlReader::describe(expect));
    for (const auto& kv : expect)
      s.expect.push_back(readExpectation(in, kv.first.Scalar(), kv.second));
  }
  return s;
}

}  // namespace quadarm::app
