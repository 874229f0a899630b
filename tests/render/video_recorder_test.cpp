// The video recorder as a RunObserver: one frame per 1/30 s of simulated time, a file only for a
// completed run, and bad paths refused before any work. (tests/tools/video_test.py checks the
// MP4 itself with ffprobe.)
#include "quadarm/render/video_recorder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "quadarm/app/controller_factory.h"
#include "quadarm/app/input_error.h"
#include "quadarm/app/run.h"
#include "quadarm/app/scenario.h"
#include "quadarm/model/robot_model.h"

namespace {

namespace fs = std::filesystem;
using quadarm::render::VideoRecorder;

const std::string kStand = std::string(QUADARM_SOURCE_DIR) + "/scenarios/stand.yaml";

// A fresh directory per test, so "no other file was left" can be checked.
fs::path freshDir(const std::string& name) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("video_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

long filesIn(const fs::path& dir) {
  return std::distance(fs::directory_iterator(dir), fs::directory_iterator());
}

TEST(VideoRecorderTest, RefusesBadPathsBeforeAnyWork) {
  const fs::path dir = freshDir("bad");
  EXPECT_THROW(VideoRecorder("/nonexistent/dir/out.mp4"), quadarm::app::InputError);
  EXPECT_THROW(VideoRecorder((dir / "out.avi").string()), quadarm::app::InputError);
  fs::create_directory(dir / "taken.mp4");
  EXPECT_THROW(VideoRecorder((dir / "taken.mp4").string()), quadarm::app::InputError);
  try {
    VideoRecorder recorder("/nonexistent/dir/out.mp4");
  } catch (const quadarm::app::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--video '/nonexistent/dir/out.mp4': expected an existing directory "
              "'/nonexistent/dir', found none");
  }
}

TEST(VideoRecorderTest, RecordsOneFramePerThirtiethOfASimulatedSecond) {
  const fs::path dir = freshDir("run");
  const fs::path path = dir / "stand.mp4";
  VideoRecorder recorder(path.string());
  quadarm::app::RunOptions options;
  options.duration_s = 0.5;
  options.observers.push_back(&recorder);
  const quadarm::app::RunResult result =
      quadarm::app::runScenario(quadarm::app::loadScenario(kStand), options);
  EXPECT_DOUBLE_EQ(result.metrics["sim_time_s"].get<double>(), 0.5);
  EXPECT_EQ(recorder.framesWritten(), 15);
  EXPECT_TRUE(fs::is_regular_file(path));
  EXPECT_GT(fs::file_size(path), 1000u);
  EXPECT_EQ(filesIn(dir), 1);  // no partial file beside it
}

TEST(VideoRecorderTest, ARunThatDoesNotEndLeavesNoFile) {
  const fs::path dir = freshDir("abandoned");
  const quadarm::app::Scenario scenario = quadarm::app::loadScenario(kStand);
  const quadarm::model::RobotModel robot(scenario.robot_path);
  quadarm::sim::Simulation sim(scenario.scene_path, scenario.sim);
  sim.reset(robot.standPose(), quadarm::model::VectorV::Zero());
  auto controller = quadarm::app::makeController(scenario.controller, robot);
  controller->reset(sim.state());
  {
    VideoRecorder recorder((dir / "abandoned.mp4").string());
    recorder.onStart(sim, *controller);
    quadarm::control::JointCommand command;
    for (int k = 0; k < 50; ++k) {
      controller->compute(sim.state(), quadarm::control::OperatorCommand{}, command);
      sim.stepControlPeriod(command);
      recorder.onControlPeriod(sim, *controller);
    }
    EXPECT_EQ(recorder.framesWritten(), 3);  // 0.1 s of simulated time: t = 0, 1/30, 2/30
  }
  EXPECT_EQ(filesIn(dir), 0);
}

}  // namespace
