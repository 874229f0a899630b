// quadarm: the command-line tool. `info` describes the robot model; `run` runs a scenario
// headless and writes its metrics and log. Exit codes: 0 ok, 1 an expectation failed,
// 2 bad input (the message names the file, the field, the expected and the found value).
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "quadarm/app/hqp_dump.h"
#include "quadarm/app/input_error.h"
#include "quadarm/app/run.h"
#include "quadarm/app/scenario.h"
#include "quadarm/model/robot_model.h"
#include "quadarm/render/render_error.h"    // --video (issue 5)
#include "quadarm/render/video_recorder.h"  // --video (issue 5)

namespace {

constexpr int kExitOk = 0;
constexpr int kExitExpectationFailed = 1;
constexpr int kExitBadInput = 2;

int info(const std::string& model_path, bool as_json) {
  const quadarm::model::RobotModel robot(model_path);
  const mjModel& m = robot.mj();
  nlohmann::ordered_json j;
  j["model"] = model_path;
  j["nq"] = m.nq;
  j["nv"] = m.nv;
  j["nu"] = m.nu;
  j["mass_kg"] = robot.totalMass_kg();
  j["stand_height_m"] = robot.standTrunkTopHeight_m();
  j["joints"] = nlohmann::ordered_json::array();
  for (int i = 0; i < quadarm::control::kNumJoints; ++i) {
    const auto& lim = robot.limits(i);
    nlohmann::ordered_json joint;
    joint["name"] = robot.jointName(i);
    joint["position_limited"] = lim.position_limited;
    if (lim.position_limited) {
      joint["q_min_rad"] = lim.q_min_rad;
      joint["q_max_rad"] = lim.q_max_rad;
    }
    joint["tau_max_Nm"] = lim.tau_max_Nm;
    joint["qd_max_rad_s"] = lim.qd_max_rad_s;
    j["joints"].push_back(joint);
  }
  if (as_json) {
    std::cout << j.dump(2) << '\n';
    return kExitOk;
  }
  std::cout << "model           " << model_path << "\n"
            << "nq / nv / nu    " << m.nq << " / " << m.nv << " / " << m.nu << "\n"
            << "mass            " << robot.totalMass_kg() << " kg\n"
            << "stand height    " << robot.standTrunkTopHeight_m() << " m (trunk top)\n"
            << "joints          name: range (rad), torque limit (Nm), speed limit (rad/s)\n";
  for (int i = 0; i < quadarm::control::kNumJoints; ++i) {
    const auto& lim = robot.limits(i);
    std::cout << "  " << robot.jointName(i) << ": ";
    if (lim.position_limited) {
      std::cout << "[" << lim.q_min_rad << ", " << lim.q_max_rad << "]";
    } else {
      std::cout << "continuous";
    }
    std::cout << ", " << lim.tau_max_Nm << ", " << lim.qd_max_rad_s << "\n";
  }
  return kExitOk;
}

int run(const std::string& scenario_path, std::optional<double> duration_s,
        const std::string& metrics_path, const std::string& log_path, unsigned seed,
        const std::string& video_path, const std::string& dump_dir, long dump_every) {
  const quadarm::app::Scenario scenario = quadarm::app::loadScenario(scenario_path);
  quadarm::app::RunOptions options;
  std::unique_ptr<quadarm::app::HqpDump> dump;
  if (!dump_dir.empty()) {
    dump = std::make_unique<quadarm::app::HqpDump>(dump_dir, dump_every);
    options.observers.push_back(dump.get());
  }
  // --video (issue 5): set up before the run, so a bad path or a missing ffmpeg fails first.
  std::unique_ptr<quadarm::render::VideoRecorder> video;
  if (!video_path.empty()) {
    video = std::make_unique<quadarm::render::VideoRecorder>(video_path);
    options.observers.push_back(video.get());
  }
  options.duration_s = duration_s;
  options.metrics_path = metrics_path;
  options.log_path = log_path;
  options.seed = seed;
  options.progress = &std::cerr;
  const quadarm::app::RunResult result = quadarm::app::runScenario(scenario, options);
  const auto& m = result.metrics;
  std::cout << scenario.name << ": sim " << m["sim_time_s"].get<double>() << " s in "
            << m["wall_time_s"].get<double>() << " s (realtime factor "
            << m["realtime_factor"].get<double>() << "), fell "
            << (m["fell"].get<bool>() ? "yes" : "no") << ", tick median "
            << m["tick_us_median"].get<double>() << " us, p99 " << m["tick_us_p99"].get<double>()
            << " us\n";
  if (!metrics_path.empty()) std::cout << "metrics: " << metrics_path << "\n";
  if (!log_path.empty()) std::cout << "log: " << log_path << "\n";
  if (dump) std::cout << "hqp dumps: " << dump->filesWritten() << " files in " << dump_dir << "\n";
  if (video) std::cout << "video: " << video_path << " (" << video->framesWritten() << " frames)\n";
  for (const std::string& f : result.failed_expectations) std::cout << "FAILED " << f << "\n";
  if (!result.passed()) return kExitExpectationFailed;
  std::cout << "all " << scenario.expect.size() << " expectations met\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quadarm: whole-body control of an arm-mounted quadruped, simulated in MuJoCo"};
  app.require_subcommand(1);

  std::string model_path = quadarm::app::modelsDir() + "/quadarm.xml";
  bool as_json = false;
  CLI::App* info_cmd =
      app.add_subcommand("info", "Print the robot model's dimensions, mass, joints and limits");
  info_cmd->add_option("--model", model_path, "Robot MJCF file")->capture_default_str();
  info_cmd->add_flag("--json", as_json, "Print JSON");

  std::string scenario_path, metrics_path, log_path, video_path;
  std::optional<double> duration_s;
  unsigned seed = 0;
  bool headless = false;
  CLI::App* run_cmd = app.add_subcommand("run", "Run a scenario file and check its expectations");
  run_cmd->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  run_cmd->add_flag("--headless", headless,
                    "No window (the CLI never opens one; kept for scripts)");
  run_cmd->add_option("--duration", duration_s, "Override the scenario duration (s)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--metrics", metrics_path, "Write the metrics JSON here");
  run_cmd->add_option("--log", log_path, "Write the CSV log here");
  run_cmd->add_option("--seed", seed, "Random seed, recorded in the metrics");
  run_cmd->add_option("--video", video_path, "Render an MP4 video (30 fps, headless) here");
  std::string dump_dir;
  long dump_every = 1;
  run_cmd->add_option("--dump-hqp", dump_dir, "Write the solved HQPs as problem files into DIR");
  run_cmd
      ->add_option("--dump-every", dump_every,
                   "With --dump-hqp: every Nth tick (failed ticks always)")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "quadarm: " << e.what() << " (see quadarm --help)\n";
    return kExitBadInput;
  }
  try {
    if (*info_cmd) return info(model_path, as_json);
    return run(scenario_path, duration_s, metrics_path, log_path, seed, video_path, dump_dir,
               dump_every);
  } catch (const quadarm::app::InputError& e) {
    std::cerr << "quadarm: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const quadarm::model::ModelError& e) {
    std::cerr << "quadarm: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const quadarm::render::RenderError& e) {  // --video (issue 5): no GL or no ffmpeg
    std::cerr << "quadarm: " << e.what() << "\n";
    return kExitBadInput;
  }
}
