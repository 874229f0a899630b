// Whole-body control ticks (model update, tasks, HQP, torques), timed over states recorded from
// closed-loop runs, replayed in order with the operator commands of the recording:
//   BM_Wbc_ManipulationTick: the manipulation mode, the robot standing, then the end effector
//     moving along x, y and z and turning, as in scenarios/manip_teleop.yaml;
//   BM_Wbc_TrotTick: the trotting mode (wbc::TrotController), 2 s of trotting forward at 0.3 m/s
//     from a stand, as in tests/wbc/trot_controller_test.cpp: the gait's start, lift-offs,
//     touchdowns and the LIP MPC's replan at each touchdown are all in the sequence.
// Counters: median_us and p99_us over individually timed ticks (Google Benchmark's own time
// column is the mean, and includes the controller's reset between passes).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "quadarm/sim/simulation.h"
#include "quadarm/wbc/manipulation_controller.h"
#include "quadarm/wbc/trot_controller.h"

namespace {

using namespace quadarm;

struct Recorded {
  control::RobotState state;
  control::OperatorCommand op;
};

const model::RobotModel& robot() {
  static const model::RobotModel model(std::string(QUADARM_MODELS_DIR) + "/quadarm.xml");
  return model;
}

// Closed loop on flat ground from the stand pose until `duration_s`: the operator command of each
// tick comes from `command(t_s)`.
template <class Controller, class Config, class Command>
std::vector<Recorded> recordStates(const Config& config, double duration_s, Command command) {
  sim::Simulation sim(std::string(QUADARM_MODELS_DIR) + "/scenes/flat.xml", sim::SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  Controller controller(robot(), config);
  controller.reset(sim.state());
  std::vector<Recorded> out;
  control::JointCommand joint_command;
  while (sim.time_s() < duration_s - 1e-9) {
    Recorded r;
    r.state = sim.state();
    r.op = command(r.state.t_s);
    controller.compute(r.state, r.op, joint_command);
    if (!sim.stepControlPeriod(joint_command)) break;  // a fall ends the recording
    out.push_back(r);
  }
  return out;
}

// Per-tick wall times (us) and their order statistics as benchmark counters.
class TickSamples {
 public:
  TickSamples() { samples_us_.reserve(1 << 20); }
  void add(double us) { samples_us_.push_back(us); }
  std::size_t size() const { return samples_us_.size(); }
  void report(benchmark::State& bench, const std::string& prefix) {
    if (samples_us_.empty()) return;
    std::sort(samples_us_.begin(), samples_us_.end());
    const auto at = [&](double q) {
      return samples_us_[static_cast<std::size_t>(q * (samples_us_.size() - 1))];
    };
    bench.counters[prefix + "median_us"] = at(0.5);
    bench.counters[prefix + "p99_us"] = at(0.99);
    bench.counters[prefix + "max_us"] = samples_us_.back();
  }

 private:
  std::vector<double> samples_us_;
};

template <class Controller>
double timedCompute(Controller& controller, const Recorded& r, control::JointCommand& command) {
  const auto t0 = std::chrono::steady_clock::now();
  controller.compute(r.state, r.op, command);
  const auto t1 = std::chrono::steady_clock::now();
  benchmark::DoNotOptimize(command.tau_ff_Nm.data());
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
}

// 4 s of closed loop: 0.5 s still, then 0.5 s of each of six twists (x, y, z, roll, pitch, yaw).
std::vector<Recorded> recordManipulation() {
  constexpr double kPhase_s = 0.5;
  return recordStates<wbc::ManipulationController>(wbc::ManipulationConfig{}, 3.5, [](double t_s) {
    control::OperatorCommand op;
    op.mode = control::Mode::Manipulation;
    const int phase = static_cast<int>(t_s / kPhase_s) - 1;
    if (phase >= 0 && phase < 6) op.ee_twist[phase] = phase < 3 ? 0.05 : 0.15;
    return op;
  });
}

void BM_Wbc_ManipulationTick(benchmark::State& bench) {
  static const std::vector<Recorded> states = recordManipulation();
  wbc::ManipulationController controller(robot(), wbc::ManipulationConfig{});
  controller.reset(states.front().state);
  control::JointCommand command;
  TickSamples samples;
  std::size_t i = 0;
  for (auto _ : bench) {
    samples.add(timedCompute(controller, states[i], command));
    if (++i == states.size()) {
      i = 0;
      controller.reset(states.front().state);  // replay from the start so references match
    }
  }
  samples.report(bench, "");
  bench.counters["fallback_ticks"] = static_cast<double>(controller.counters().qp_fallback_ticks);
}
BENCHMARK(BM_Wbc_ManipulationTick)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

constexpr double kTrotDuration_s = 2.0;
constexpr double kTrotSpeed_m_s = 0.3;

std::vector<Recorded> recordTrot() {
  return recordStates<wbc::TrotController>(wbc::TrotConfig{}, kTrotDuration_s, [](double) {
    control::OperatorCommand op;
    op.mode = control::Mode::LocoManipulation;
    op.base_velocity = Eigen::Vector3d(kTrotSpeed_m_s, 0.0, 0.0);
    return op;
  });
}

// Every tick of the recording, and separately the ticks where the MPC replans (a scheduled
// touchdown, the gait leaving its stand, or a CoM velocity off its plan):
// replan_median_us, replan_p99_us, replan_max_us; replans_per_pass counts them in one pass of
// the recording.
void BM_Wbc_TrotTick(benchmark::State& bench) {
  static const std::vector<Recorded> states = recordTrot();
  const double recorded_s = states.empty() ? 0.0 : states.back().state.t_s;
  if (recorded_s < kTrotDuration_s - 0.01) {
    bench.SkipWithError("the recorded trot fell before its end");
    return;
  }
  wbc::TrotController controller(robot(), wbc::TrotConfig{});
  controller.reset(states.front().state);
  control::JointCommand command;
  TickSamples samples, replan_samples;
  std::size_t i = 0;
  long replans = 0, mid_step_replans = controller.stack().midStepReplans();
  bool was_standing = true;
  for (auto _ : bench) {
    const double us = timedCompute(controller, states[i], command);
    samples.add(us);
    const bool standing = controller.stack().gait().mode() == plan::GaitMode::Standing;
    const auto& touchdown = controller.tracking()->scheduled_touchdown;
    const bool replanned =
        (was_standing && !standing) ||
        std::any_of(touchdown.begin(), touchdown.end(), [](bool b) { return b; }) ||
        controller.stack().midStepReplans() != mid_step_replans;
    was_standing = standing;
    mid_step_replans = controller.stack().midStepReplans();
    if (replanned) {
      replan_samples.add(us);
      ++replans;
    }
    if (++i == states.size()) {
      i = 0;
      was_standing = true;
      controller.reset(states.front().state);  // replay from the start: the same gait events
      mid_step_replans = controller.stack().midStepReplans();
    }
  }
  samples.report(bench, "");
  replan_samples.report(bench, "replan_");
  bench.counters["replans_per_pass"] =
      static_cast<double>(replans) * states.size() / static_cast<double>(samples.size());
  bench.counters["fallback_ticks"] = static_cast<double>(controller.counters().qp_fallback_ticks);
}
BENCHMARK(BM_Wbc_TrotTick)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
