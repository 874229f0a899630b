// quadarm: the command-line tool. `info` describes the robot model; `check` validates a scenario
// and everything it names without running it; `run` runs a scenario headless and writes its
// metrics and log. Exit codes: 0 ok, 1 an expectation failed, 2 bad input (one line naming the
// file or flag, the field, the expected and the found value), 3 an internal error (a defect: every
// bad input is meant to be caught by a check and exit 2).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "quadarm/app/hqp_dump.h"
#include "quadarm/app/input_error.h"
#include "quadarm/app/output_file.h"
#include "quadarm/app/run.h"
#include "quadarm/app/scenario.h"
#include "quadarm/model/input_file.h"
#include "quadarm/model/robot_model.h"
#include "quadarm/render/render_error.h"    // --video (issue 5)
#include "quadarm/render/video_recorder.h"  // --video (issue 5)

namespace {

constexpr int kExitOk = 0;
constexpr int kExitExpectationFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternalError = 3;

// Limits of the integer flags: a seed is 32 bits; a dump period longer than any run is pointless.
constexpr long long kMaxSeed = 4294967295LL;
constexpr long long kMaxDumpEvery = 1000000000LL;

// The whole text as one number (strtod's grammar: "1e-3", "nan", "inf" are numbers, which the
// range checks then refuse); nullopt for anything else ("", "1s", "0x", "1 2").
std::optional<double> parseNumber(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return v;  // an overflow gives +-HUGE_VAL (inf), refused by the finiteness check
}

// A flag's whole number in [min, max]; throws InputError naming the flag otherwise.
long long parseWhole(const std::string& flag, const std::string& text, long long min,
                     long long max) {
  const std::string expected =
      "expected a whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  char* end = nullptr;
  errno = 0;
  const long long v = text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) ||
                                        text[0] == '-' || text[0] == '+')
                          ? 0
                          : std::strtoll(text.c_str(), &end, 10);
  if (end == nullptr || end != text.c_str() + text.size() || errno == ERANGE || v < min ||
      v > max) {
    throw quadarm::app::InputError(flag + ": " + expected + ", found '" +
                                   quadarm::model::oneLine(text) + "'");
  }
  return v;
}

// The flags of `run` as given (text), checked once the scenario (its control rate) is known.
struct RunFlags {
  std::string scenario_path;
  std::optional<std::string> duration;
  std::optional<std::string> metrics_path, log_path, video_path, dump_dir;
  std::string seed = "0";
  std::string dump_every = "1";
};

int check(const std::string& scenario_path) {
  const quadarm::app::Scenario scenario = quadarm::app::loadScenario(scenario_path);
  quadarm::app::checkScenario(scenario);
  std::cout << quadarm::model::oneLine(scenario_path) << ": ok (scene " << scenario.scene_path
            << ", robot " << scenario.robot_path << ", " << scenario.timeline.size() << " events, "
            << scenario.expect.size() << " expectations)\n";
  return kExitOk;
}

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

int run(const RunFlags& flags) {
  using quadarm::app::InputError;
  const quadarm::app::Scenario scenario = quadarm::app::loadScenario(flags.scenario_path);
  quadarm::app::RunOptions options;
  if (flags.duration) {
    const std::optional<double> value = parseNumber(*flags.duration);
    const std::string error = quadarm::app::durationError(
        "--duration", value.value_or(std::nan("")), *flags.duration, scenario.sim);
    if (!error.empty()) throw InputError(error);
    options.duration_s = value;
  }
  const unsigned seed = static_cast<unsigned>(parseWhole("--seed", flags.seed, 0, kMaxSeed));
  const long dump_every =
      static_cast<long>(parseWhole("--dump-every", flags.dump_every, 1, kMaxDumpEvery));
  // Every output must be a file of its own: never an input (the scenario would be overwritten
  // by the metrics) and never another output (two writers of one file).
  std::vector<quadarm::app::NamedPath> outputs;
  const auto output = [&](const char* flag, const std::optional<std::string>& path) {
    if (!path) return std::string();
    if (path->empty()) throw InputError(std::string(flag) + ": expected a path, found ''");
    outputs.push_back({flag, *path});
    return *path;
  };
  const std::string metrics_path = output("--metrics", flags.metrics_path);
  const std::string log_path = output("--log", flags.log_path);
  const std::string video_path = output("--video", flags.video_path);
  const std::string dump_dir = output("--dump-hqp", flags.dump_dir);
  const std::string clash = quadarm::app::outputPathError({{"scenario file", scenario.path},
                                                           {"scene file", scenario.scene_path},
                                                           {"robot file", scenario.robot_path}},
                                                          outputs);
  if (!clash.empty()) throw InputError(clash);

  // --video (issue 5): set up before the run, so a bad path or a missing ffmpeg fails first.
  std::unique_ptr<quadarm::render::VideoRecorder> video;
  if (!video_path.empty()) {
    video = std::make_unique<quadarm::render::VideoRecorder>(video_path);
    options.observers.push_back(video.get());
  }
  // After the video, whose set-up may still fail: the dump creates its directory.
  std::unique_ptr<quadarm::app::HqpDump> dump;
  if (!dump_dir.empty()) {
    dump = std::make_unique<quadarm::app::HqpDump>(dump_dir, dump_every);
    options.observers.push_back(dump.get());
  }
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

  std::string check_path;
  CLI::App* check_cmd = app.add_subcommand(
      "check", "Validate a scenario and load the scene and robot it names, without running it");
  check_cmd->add_option("scenario", check_path, "Scenario YAML file")->required();

  // Values are taken as text and checked by the tool itself (parseNumber, parseWhole,
  // durationError), so that each message names the flag and the range the file's field has.
  RunFlags flags;
  bool headless = false;
  CLI::App* run_cmd = app.add_subcommand("run", "Run a scenario file and check its expectations");
  run_cmd->add_option("scenario", flags.scenario_path, "Scenario YAML file")->required();
  run_cmd->add_flag("--headless", headless,
                    "No window (the CLI never opens one; kept for scripts)");
  run_cmd->add_option("--duration", flags.duration,
                      "Override the scenario duration (s; at least one control period, <= 3600)");
  run_cmd->add_option("--metrics", flags.metrics_path, "Write the metrics JSON here");
  run_cmd->add_option("--log", flags.log_path, "Write the CSV log here");
  run_cmd->add_option("--seed", flags.seed, "Random seed, recorded in the metrics (0 to 2^32-1)");
  run_cmd->add_option("--video", flags.video_path, "Render an MP4 video (30 fps, headless) here");
  run_cmd->add_option("--dump-hqp", flags.dump_dir,
                      "Write the solved HQPs as problem files into DIR");
  run_cmd->add_option("--dump-every", flags.dump_every,
                      "With --dump-hqp: every Nth tick (failed ticks always)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "quadarm: " << quadarm::model::oneLine(e.what()) << " (see quadarm --help)\n";
    return kExitBadInput;
  }
  // Every error leaves here as one line on stderr. Bad input exits 2; anything else that reaches
  // the last handlers is a defect of ours, still reported in one line, with its own exit code 3.
  const auto report = [](const std::string& message, int code) {
    std::cerr << "quadarm: " << quadarm::model::oneLine(message) << "\n";
    return code;
  };
  try {
    if (*info_cmd) return info(model_path, as_json);
    if (*check_cmd) return check(check_path);
    return run(flags);
  } catch (const quadarm::app::InputError& e) {
    return report(e.what(), kExitBadInput);
  } catch (const quadarm::model::ModelError& e) {
    return report(e.what(), kExitBadInput);
  } catch (const quadarm::render::RenderError& e) {  // --video (issue 5): no GL or no ffmpeg
    return report(e.what(), kExitBadInput);
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the system refuses (too long, a symlink loop, no permission) is bad input too.
    return report(e.path1().string() + ": expected a usable path, found " + e.code().message(),
                  kExitBadInput);
  } catch (const std::exception& e) {
    return report(std::string("internal error: ") + e.what(), kExitInternalError);
  } catch (...) {
    return report("internal error: an unknown exception", kExitInternalError);
  }
}
