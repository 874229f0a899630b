// The whole manipulation-mode control tick (model update, tasks, HQP, torques), timed over states
// recorded from a closed-loop run: the robot standing, then the end effector moving along x, y and
// z and turning, as in scenarios/manip_teleop.yaml. Counters: median_us and p99_us over
// individually timed ticks (Google Benchmark's own time column is the mean).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "quadarm/sim/simulation.h"
#include "quadarm/wbc/manipulation_controller.h"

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

// 4 s of closed loop: 0.5 s still, then 0.5 s of each of six twists (x, y, z, roll, pitch, yaw).
std::vector<Recorded> recordStates() {
  sim::Simulation sim(std::string(QUADARM_MODELS_DIR) + "/scenes/flat.xml", sim::SimConfig{});
  sim.reset(robot().standPose(), model::VectorV::Zero());
  wbc::ManipulationController controller(robot(), wbc::ManipulationConfig{});
  controller.reset(sim.state());
  std::vector<Recorded> out;
  control::JointCommand command;
  constexpr double kPhase_s = 0.5;
  while (sim.time_s() < 3.5) {
    Recorded r;
    r.state = sim.state();
    r.op.mode = control::Mode::Manipulation;
    const int phase = static_cast<int>(r.state.t_s / kPhase_s) - 1;
    if (phase >= 0 && phase < 6) r.op.ee_twist[phase] = phase < 3 ? 0.05 : 0.15;
    controller.compute(r.state, r.op, command);
    sim.stepControlPeriod(command);
    out.push_back(r);
  }
  return out;
}

void BM_Wbc_ManipulationTick(benchmark::State& bench) {
  static const std::vector<Recorded> states = recordStates();
  wbc::ManipulationController controller(robot(), wbc::ManipulationConfig{});
  controller.reset(states.front().state);
  control::JointCommand command;
  std::vector<double> samples_us;
  samples_us.reserve(1 << 20);
  std::size_t i = 0;
  for (auto _ : bench) {
    const Recorded& r = states[i];
    const auto t0 = std::chrono::steady_clock::now();
    controller.compute(r.state, r.op, command);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(command.tau_ff_Nm.data());
    samples_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (++i == states.size()) {
      i = 0;
      controller.reset(states.front().state);  // replay from the start so references match
    }
  }
  std::sort(samples_us.begin(), samples_us.end());
  const auto at = [&](double q) {
    return samples_us[static_cast<std::size_t>(q * (samples_us.size() - 1))];
  };
  bench.counters["median_us"] = at(0.5);
  bench.counters["p99_us"] = at(0.99);
  bench.counters["max_us"] = samples_us.back();
  bench.counters["fallback_ticks"] = static_cast<double>(controller.counters().qp_fallback_ticks);
}
BENCHMARK(BM_Wbc_ManipulationTick)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
