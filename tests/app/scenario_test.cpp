// The scenario reader: a good file loads as written; each kind of bad input gives one line that
// names the file, the field, the expected and the found value.
#include <gtest/gtest.h>

#include <fstream>

#include "quadarm/app/input_error.h"
#include "quadarm/app/scenario.h"

namespace quadarm::app {
namespace {

std::string writeScenario(const std::string& name, const std::string& text) {
  // Named after the running test: CTest runs the tests of this file as parallel processes, and
  // a shared name let one test read another's half-written file.
  const std::string test = testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string path = testing::TempDir() + "/" + test + "_" + name;
  std::ofstream(path) << text;
  return path;
}

const char* const kValid = R"(format_version: 1
name: test
scene: flat
duration_s: 2.5
control_rate_hz: 250
initial: {mode: manipulation, base_offset_m: [0.1, 0, 0]}
timeline:
  - {at_s: 1.0, for_s: 0.5, ee_twist: {linear_m_s: [0.1, 0, 0]}}
  - {at_s: 0.5, mode: stand}
  - {at_s: 2.0, for_s: 0.1, push: {body: trunk, force_N: [0, 50, 0]}}
expect:
  fell: false
  tick_us_median: {max: 100}
)";

// The error message of loading `text`, which must fail.
std::string errorOf(const std::string& text) {
  const std::string path = writeScenario("bad.yaml", text);
  try {
    loadScenario(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioTest, LoadsAValidFile) {
  const Scenario s = loadScenario(writeScenario("ok.yaml", kValid));
  EXPECT_EQ(s.name, "test");
  EXPECT_DOUBLE_EQ(s.duration_s, 2.5);
  EXPECT_DOUBLE_EQ(s.sim.control_rate_hz, 250.0);
  EXPECT_EQ(s.initial_mode, control::Mode::Manipulation);
  EXPECT_DOUBLE_EQ(s.initial_base_offset_m.x(), 0.1);
  ASSERT_EQ(s.timeline.size(), 3u);
  EXPECT_EQ(s.timeline[0].kind, TimelineEvent::Kind::Mode);  // sorted by time
  EXPECT_EQ(s.timeline[1].kind, TimelineEvent::Kind::EeTwist);
  EXPECT_DOUBLE_EQ(s.timeline[1].ee_twist[0], 0.1);
  EXPECT_EQ(s.timeline[2].push.body, "trunk");
  ASSERT_EQ(s.expect.size(), 2u);
  EXPECT_TRUE(s.expect[0].is_bool);
  EXPECT_EQ(s.expect[1].kind, Expectation::Kind::Max);
  EXPECT_NE(s.scene_path.find("scenes/flat.xml"), std::string::npos);
}

TEST(ScenarioTest, MissingFile) {
  try {
    loadScenario("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/scenario.yaml: file not found (expected a YAML scenario file)");
  }
}

TEST(ScenarioTest, MalformedYamlNamesTheLine) {
  const std::string msg = errorOf("format_version: 1\nscene: [flat\n");
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
}

TEST(ScenarioTest, UnknownKey) {
  const std::string msg = errorOf("format_version: 1\nscene: flat\nduration_s: 1\nduraton: 3\n");
  EXPECT_NE(msg.find("bad.yaml:4: field 'duraton': expected one of the keys {"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("found unknown key 'duraton'"), std::string::npos) << msg;
}

TEST(ScenarioTest, WrongType) {
  const std::string msg = errorOf("format_version: 1\nscene: flat\nduration_s: long\n");
  EXPECT_NE(
      msg.find("bad.yaml:3: field 'duration_s': expected a number in [0.002, 3600], found 'long'"),
      std::string::npos)
      << msg;
}

TEST(ScenarioTest, TrotKeysReachTheTrotConfig) {
  const Scenario s = loadScenario(writeScenario(
      "trot.yaml",
      "format_version: 1\nscene: flat\nduration_s: 1\ninitial: {mode: locomanipulation}\n"
      "controller: {type: wbc, trot: {capture_point_bound: false, swing_height_m: 0.12}}\n"));
  EXPECT_FALSE(s.controller.trot.capture_point_bound);
  EXPECT_DOUBLE_EQ(s.controller.trot.swing.swing_height_m, 0.12);
  EXPECT_TRUE(wbc::TrotConfig{}.capture_point_bound);  // on unless a scenario says otherwise
  const std::string msg = errorOf(
      "format_version: 1\nscene: flat\nduration_s: 1\n"
      "controller: {trot: {capture_point_bound: 3}}\n");
  EXPECT_NE(msg.find("field 'controller.trot.capture_point_bound'"), std::string::npos) << msg;
}

TEST(ScenarioTest, ValueOutOfRange) {
  const std::string msg = errorOf(
      "format_version: 1\nscene: flat\nduration_s: 1\ntimeline:\n"
      "  - {at_s: 0.5, ee_twist: {linear_m_s: [0, 9, 0]}}\n");
  EXPECT_NE(
      msg.find(
          "field 'timeline[0].ee_twist.linear_m_s[1]': expected a number in [-2, 2], found '9'"),
      std::string::npos)
      << msg;
}

TEST(ScenarioTest, UnknownSceneAndMetric) {
  EXPECT_NE(errorOf("format_version: 1\nscene: moon\nduration_s: 1\n").find("field 'scene'"),
            std::string::npos);
  const std::string msg =
      errorOf("format_version: 1\nscene: flat\nduration_s: 1\nexpect: {speed: {max: 1}}\n");
  EXPECT_NE(msg.find("field 'expect.speed': expected a metric name"), std::string::npos) << msg;
}

TEST(ScenarioTest, EventNeedsExactlyOneKind) {
  const std::string msg = errorOf(
      "format_version: 1\nscene: flat\nduration_s: 1\ntimeline:\n  - {at_s: 0.5, mode: stand, "
      "base_velocity: {vx_m_s: 0.1}}\n");
  EXPECT_NE(msg.find("expected exactly one of ee_twist, base_velocity, mode, arm_target, push, "
                     "random_teleop, found 2 of them"),
            std::string::npos)
      << msg;
}

TEST(ScenarioTest, ArmTargetEvent) {
  const Scenario s = loadScenario(
      writeScenario("arm.yaml",
                    "format_version: 1\nscene: flat\nduration_s: 1\ntimeline:\n"
                    "  - {at_s: 0.5, arm_target: heading}\n  - {at_s: 0.2, arm_target: world}\n"));
  ASSERT_EQ(s.timeline.size(), 2u);
  EXPECT_EQ(s.timeline[0].kind, TimelineEvent::Kind::ArmTarget);
  EXPECT_EQ(s.timeline[0].arm_target, control::ArmTarget::World);
  EXPECT_EQ(s.timeline[1].arm_target, control::ArmTarget::Heading);
  const std::string msg = errorOf(
      "format_version: 1\nscene: flat\nduration_s: 1\ntimeline:\n  - {at_s: 0.5, arm_target: "
      "wrold}\n");
  EXPECT_NE(msg.find("timeline[0].arm_target"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wrold"), std::string::npos) << msg;
}

TEST(ScenarioTest, WrongFormatVersion) {
  const std::string msg = errorOf("format_version: 2\nscene: flat\nduration_s: 1\n");
  EXPECT_NE(msg.find("field 'format_version': expected a whole number in [1, 1], found '2'"),
            std::string::npos)
      << msg;
}

}  // namespace
}  // namespace quadarm::app
