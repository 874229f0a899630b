// controller_fuzz: feeds the whole-body controller random ticks and counts what must never
// happen (issue 8 item 9): non-finite commands, torques beyond the motor limits at the state the
// controller saw (feed-forward plus the driver's PD), exceptions, and heap allocations in the
// tick. Every count must be 0; the exit code is 1 otherwise.
//
// The states: configurations within and up to 0.5 rad beyond the joint ranges, joint velocities
// up to three times their limits, random base poses (height, tilt up to 0.5 rad, any yaw) and
// twists, NaN or inf in 1 % of them; the operator: random EE twists up to the scenario format's
// limits (2 m/s, 5 rad/s), random base velocities (up to 0.5 m/s, 0.6 rad/s), and a random mode
// (every 200 ticks) and arm target (every 300), so that the mode supervisor passes through all of
// its states and both stacks, the trot's IK included, see the storm. The controller runs on, tick
// after tick, as it would under a storm of bad estimates, and is reset every 1000 ticks.
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <random>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include "alloc_counter.h"
#include "quadarm/app/metrics.h"
#include "quadarm/app/scenario.h"
#include "quadarm/wbc/mode_supervisor.h"

namespace {

using quadarm::control::kNumJoints;

struct Counts {
  long ticks = 0, nonfinite_commands = 0, torques_beyond_limits = 0, exceptions = 0,
       allocations = 0, nonfinite_states = 0;
};

quadarm::control::RobotState randomState(const quadarm::model::RobotModel& robot,
                                         std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> zero_one(0.0, 1.0);
  quadarm::control::RobotState s;
  s.t_s = 0.0;
  s.q = robot.standPose();
  s.q.head<3>() += Eigen::Vector3d(unit(rng), unit(rng), 0.2 * unit(rng));
  const Eigen::Quaterniond quat =
      Eigen::AngleAxisd(M_PI * unit(rng), Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(0.5 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), 0.0).normalized());
  s.q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  for (int j = 0; j < kNumJoints; ++j) {
    const quadarm::model::JointLimits& lim = robot.limits(j);
    const double lo = lim.position_limited ? lim.q_min_rad - 0.5 : -2.0 * M_PI;
    const double hi = lim.position_limited ? lim.q_max_rad + 0.5 : 2.0 * M_PI;
    s.q[7 + j] = lo + (hi - lo) * zero_one(rng);
    s.v[6 + j] = 3.0 * lim.qd_max_rad_s * unit(rng);
  }
  for (int i = 0; i < 6; ++i) s.v[i] = 2.0 * unit(rng);
  // Foot contact sensors on half the ticks: any reading, the switch disagreeing with it, and a
  // non-finite force now and then.
  s.contact_sensed = zero_one(rng) < 0.5;
  for (int f = 0; f < quadarm::control::kNumFeet; ++f) {
    s.foot_force_N[f] = zero_one(rng) < 0.01 ? std::numeric_limits<double>::quiet_NaN()
                                             : 225.0 * unit(rng) + 175.0;  // -50..400 N
    s.foot_contact[f] = zero_one(rng) < 0.5;
  }
  if (zero_one(rng) < 0.01) {
    const double bad = zero_one(rng) < 0.5 ? std::numeric_limits<double>::quiet_NaN()
                                           : std::numeric_limits<double>::infinity();
    std::uniform_int_distribution<int> where(0, quadarm::control::kNq + quadarm::control::kNv - 1);
    const int i = where(rng);
    if (i < quadarm::control::kNq)
      s.q[i] = bad;
    else
      s.v[i - quadarm::control::kNq] = bad;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Random-tick fuzz of the whole-body controller (all its modes)"};
  long ticks = 1000000;
  unsigned seed = 1;
  app.add_option("--ticks", ticks, "Number of random ticks")->check(CLI::Range(1L, 100000000L));
  app.add_option("--seed", seed, "Random seed");
  CLI11_PARSE(app, argc, argv);

  try {
    const quadarm::model::RobotModel robot(quadarm::app::modelsDir() + "/quadarm.xml");
    quadarm::wbc::ModeSupervisor controller(robot, quadarm::wbc::ManipulationConfig{},
                                            quadarm::wbc::TrotConfig{},
                                            quadarm::control::Mode::Manipulation);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Counts c;
    quadarm::control::JointCommand command;
    quadarm::control::OperatorCommand op;
    op.mode = quadarm::control::Mode::Manipulation;
    const auto progress_every = std::max(1L, ticks / 10);
    std::vector<double> tick_cpu_us;
    tick_cpu_us.reserve(ticks);
    for (long k = 0; k < ticks; ++k) {
      quadarm::control::RobotState state = randomState(robot, rng);
      state.t_s = 0.002 * k;
      for (int i = 0; i < 3; ++i) op.ee_twist[i] = 2.0 * unit(rng);
      for (int i = 3; i < 6; ++i) op.ee_twist[i] = 5.0 * unit(rng);
      op.base_velocity << 0.5 * unit(rng), 0.3 * unit(rng), 0.6 * unit(rng);
      if (k % 200 == 0) {
        op.mode =
            static_cast<quadarm::control::Mode>(std::uniform_int_distribution<int>(0, 2)(rng));
      }
      if (k % 300 == 0) {
        op.arm_target =
            static_cast<quadarm::control::ArmTarget>(std::uniform_int_distribution<int>(0, 2)(rng));
      }
      const bool finite_state = quadarm::control::isFinite(state);
      if (!finite_state) ++c.nonfinite_states;
      try {
        if (k % 1000 == 0) {
          quadarm::control::RobotState start = state;
          if (!finite_state) start.q = robot.standPose(), start.v.setZero();
          controller.reset(start);
        }
        const quadarm::test::AllocationScope scope;
        const double cpu0_us = quadarm::app::threadCpuTime_us();
        controller.compute(state, op, command);
        tick_cpu_us.push_back(quadarm::app::threadCpuTime_us() - cpu0_us);
        c.allocations += static_cast<long>(scope.allocations());
      } catch (const std::exception& e) {
        if (c.exceptions++ == 0)
          std::fprintf(stderr, "first exception (tick %ld): %s\n", k, e.what());
        continue;
      }
      ++c.ticks;
      const bool finite = command.tau_ff_Nm.allFinite() && command.q_ref_rad.allFinite() &&
                          command.qd_ref_rad_s.allFinite() && command.kp_Nm_rad.allFinite() &&
                          command.kd_Nm_s_rad.allFinite();
      if (!finite) ++c.nonfinite_commands;
      if (finite && finite_state) {
        const auto tau = command.torqueAt(state.q.tail<kNumJoints>(), state.v.tail<kNumJoints>());
        for (int j = 0; j < kNumJoints; ++j) {
          if (!(std::abs(tau[j]) <= robot.limits(j).tau_max_Nm * (1.0 + 1e-9))) {
            ++c.torques_beyond_limits;
            break;
          }
        }
      }
      if ((k + 1) % progress_every == 0) {
        std::fprintf(stderr, "[controller_fuzz] %ld / %ld ticks\n", k + 1, ticks);
      }
    }
    const auto& cc = controller.counters();
    const quadarm::app::Percentiles cpu = quadarm::app::percentiles(tick_cpu_us);
    std::printf("tick thread CPU time: median %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us\n",
                cpu.median, cpu.p99, cpu.p999, cpu.max);
    std::printf(
        "ticks %ld (non-finite states %ld), non-finite commands %ld, torques beyond limits %ld, "
        "exceptions %ld, allocations %ld; the controller's own counts: qp_fallback_ticks %ld, "
        "nonfinite_state_ticks %ld (since the last reset)\n",
        c.ticks, c.nonfinite_states, c.nonfinite_commands, c.torques_beyond_limits, c.exceptions,
        c.allocations, cc.qp_fallback_ticks, cc.nonfinite_state_ticks);
    const bool clean = c.nonfinite_commands == 0 && c.torques_beyond_limits == 0 &&
                       c.exceptions == 0 && c.allocations == 0;
    return clean ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "controller_fuzz: %s\n", e.what());
    return 2;
  }
}
