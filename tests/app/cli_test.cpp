// The CLI end to end: exit codes, the one-line error messages, and that a failed run leaves no
// output files behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "quadarm/qp/hqp_problem_file.h"

namespace {
namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

Result runCli(const std::string& args) {
  const std::string cmd = std::string(QUADARM_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

std::string tempPath(const std::string& name) {
  return testing::TempDir() + "/cli_" + name;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream(path) << text;
  return path;
}

TEST(CliTest, InfoJsonReportsTheRobot) {
  const Result r = runCli("info --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["nv"], 24);
  EXPECT_EQ(j["nu"], 18);
  EXPECT_NEAR(j["mass_kg"].get<double>(), 30.0, 0.3);
  EXPECT_GE(j["stand_height_m"].get<double>(), 0.48);
  EXPECT_LE(j["stand_height_m"].get<double>(), 0.52);
  EXPECT_EQ(j["joints"].size(), 18u);
}

TEST(CliTest, MissingModelFileExitsTwo) {
  const Result r = runCli("info --model /nonexistent/robot.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output, "quadarm: /nonexistent/robot.xml: model file not found\n");
}

TEST(CliTest, MalformedModelFileExitsTwo) {
  const std::string path = write("broken.xml", "<mujoco><worldbody><body></mujoco>");
  const Result r = runCli("info --model " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(path + ": MuJoCo could not load the model"), std::string::npos)
      << r.output;
}

// Each bad scenario: exit 2, one line naming the file and the field, and no output files.
void expectBadScenario(const std::string& text, const std::string& expected_fragment) {
  // A directory of its own, so files of tests running in parallel do not show up here.
  const fs::path dir = fs::path(testing::TempDir()) / "cli_bad_scenario_outputs";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scenario = write("bad.yaml", text);
  const std::string metrics = (dir / "metrics.json").string(), log = (dir / "log.csv").string();
  const Result r = runCli("run " + scenario + " --headless --metrics " + metrics + " --log " + log);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(scenario), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(expected_fragment), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(metrics));
  EXPECT_FALSE(fs::exists(log));
  EXPECT_TRUE(fs::is_empty(dir)) << "a failed run left files in " << dir;
}

TEST(CliTest, BadScenariosExitTwoWithoutOutput) {
  expectBadScenario("format_version: 1\nscene: [flat\n", "malformed YAML");
  expectBadScenario("format_version: 1\nscene: flat\nduration_s: 1\ncolour: red\n",
                    "field 'colour': expected one of the keys");
  expectBadScenario("format_version: 1\nscene: flat\nduration_s: [1]\n",
                    "field 'duration_s': expected a number in [0.002, 3600], found a list of 1");
  expectBadScenario("format_version: 1\nscene: flat\nduration_s: -4\n",
                    "field 'duration_s': expected a number in [0.002, 3600], found '-4'");
  expectBadScenario(
      "format_version: 1\nscene: flat\nduration_s: 1\ntimeline:\n"
      "  - {at_s: 0.1, for_s: 0.1, push: {body: tail, force_N: [1, 0, 0]}}\n",
      "field 'timeline[0].push.body': expected a body of the model, found 'tail'");
}

TEST(CliTest, MissingScenarioFileExitsTwo) {
  const Result r = runCli("run /nonexistent/s.yaml --headless");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "quadarm: /nonexistent/s.yaml: file not found (expected a YAML scenario file)\n");
}

TEST(CliTest, BadCommandLineExitsTwo) {
  EXPECT_EQ(runCli("run").exit_code, 2);
  EXPECT_EQ(runCli("run x.yaml --duration -1").exit_code, 2);
  EXPECT_EQ(runCli("fly").exit_code, 2);
}

TEST(CliTest, MissingOutputDirectoryExitsTwoBeforeRunning) {
  const std::string scenario =
      write("ok.yaml", "format_version: 1\nscene: flat\nduration_s: 0.1\n");
  const Result r = runCli("run " + scenario + " --metrics /nonexistent/dir/m.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--metrics '/nonexistent/dir/m.json': expected an existing directory"),
            std::string::npos)
      << r.output;
}

TEST(CliTest, ShortRunWritesMetricsAndLogAndChecksExpectations) {
  const std::string scenario =
      write("short.yaml",
            "format_version: 1\nname: short\nscene: flat\nduration_s: 0.2\nexpect:\n  fell: false\n"
            "  sim_time_s: {min: 0.199}\n");
  const std::string metrics = tempPath("m.json"), log = tempPath("log.csv");
  const Result r = runCli("run " + scenario + " --headless --metrics " + metrics + " --log " + log);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(metrics);
  const auto m = nlohmann::json::parse(in);
  EXPECT_FALSE(m["fell"].get<bool>());
  EXPECT_EQ(m["control_ticks"], 100);
  EXPECT_GT(m["tick_us_median"].get<double>(), 0.0);
  std::ifstream csv(log);
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,base_x_m,", 0), 0u);
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 100);

  const std::string failing = write(
      "failing.yaml", "format_version: 1\nscene: flat\nduration_s: 0.1\nexpect:\n  fell: true\n");
  const Result f = runCli("run " + failing + " --headless");
  EXPECT_EQ(f.exit_code, 1);
  EXPECT_NE(f.output.find("FAILED fell: expected true, got false"), std::string::npos) << f.output;
}

}  // namespace

TEST(CliTest, TheHqpsWorkPerTickIsLoggedAndItsLargestReported) {
  // A trunk push makes the HQP work, where the quiet stand before it took no iteration; the
  // budget (CoreConfig::qp_iteration_budget, 400) bounds it. The metric is the log column's
  // maximum, at the time the log says.
  const std::string scenario =
      write("wbc.yaml",
            "format_version: 1\nname: wbc\nscene: flat\nduration_s: 0.3\n"
            "initial: {mode: manipulation}\ncontroller: {type: wbc}\ntimeline:\n"
            "  - {at_s: 0.05, for_s: 0.1, push: {body: trunk, force_N: [-100, 0, 0]}}\n");
  const std::string metrics = tempPath("wbc.json"), log = tempPath("wbc.csv");
  const Result r = runCli("run " + scenario + " --headless --metrics " + metrics + " --log " + log);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(metrics);
  const auto m = nlohmann::json::parse(in);
  std::ifstream csv(log);
  std::string header;
  std::getline(csv, header);
  int column = 0;
  {
    std::stringstream names(header);
    std::string name;
    while (std::getline(names, name, ',') && name != "hqp_iterations") ++column;
    ASSERT_EQ(name, "hqp_iterations");
  }
  int most = -1, quiet_most = -1;
  double most_at_s = -1.0;
  for (std::string line; std::getline(csv, line);) {
    std::stringstream cells(line);
    std::string cell, t;
    std::getline(cells, t, ',');
    for (int c = 1; c <= column; ++c) std::getline(cells, cell, ',');
    if (std::stoi(cell) > most) most = std::stoi(cell), most_at_s = std::stod(t);
    if (std::stod(t) < 0.05) quiet_most = std::max(quiet_most, std::stoi(cell));
  }
  EXPECT_EQ(quiet_most, 0);
  EXPECT_GE(most_at_s, 0.05);
  EXPECT_GT(most, 0);
  EXPECT_LE(most, 400);
  EXPECT_EQ(m["hqp_iterations_max"].get<int>(), most);
  EXPECT_NEAR(m["hqp_iterations_max_at_s"].get<double>(), most_at_s, 1e-9);
  EXPECT_GE(m["hqp_iterations_at_slowest_tick"].get<int>(), 0);
  EXPECT_LE(m["hqp_iterations_at_slowest_tick"].get<int>(), most);
}

TEST(CliTest, DumpHqpWritesReplayableProblemFiles) {
  const std::string scenario =
      write("wbc.yaml",
            "format_version: 1\nscene: flat\nduration_s: 0.1\ninitial: {mode: manipulation}\n"
            "controller: {type: wbc}\n");
  const fs::path dir = fs::path(testing::TempDir()) / "cli_dumps";
  fs::remove_all(dir);
  const Result r = runCli("run " + scenario + " --dump-hqp " + dir.string() + " --dump-every 10");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 5u);  // ticks 0, 10, 20, 30, 40 of 50
  EXPECT_EQ(files.front(), "tick_0000000.hqp");
  const quadarm::qp::HqpProblem problem =
      quadarm::qp::readHqpProblemFile((dir / files[1]).string());
  EXPECT_EQ(problem.num_vars, 36);
  // physics, contacts, joint_limits, safe_set, end_effector, base_pose, regularisation
  ASSERT_EQ(problem.levels.size(), 7u);
  EXPECT_EQ(problem.levels[0].A.rows(), 6 + 12);   // dynamics, swing-force pins
  EXPECT_EQ(problem.levels[0].D.rows(), 40 + 36);  // friction (10 a foot), torque limits
  EXPECT_EQ(problem.levels[1].A.rows(), 12);       // no contact motion
  EXPECT_EQ(problem.levels[2].D.rows(), 36 + 6);   // joint limits, self-collision (6 guards)
  EXPECT_EQ(problem.levels[3].D.rows(), 24);  // safe set: bands 12, rate bands 8, capture point 4
}

TEST(CliTest, DumpHqpNeedsAnHqpController) {
  const std::string scenario =
      write("stand_dump.yaml", "format_version: 1\nscene: flat\nduration_s: 0.1\n");
  const Result r =
      runCli("run " + scenario + " --dump-hqp " + testing::TempDir() + "/cli_no_dumps");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--dump-hqp: expected a controller that solves an HQP"),
            std::string::npos)
      << r.output;
}
