#include "quadarm/app/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <ostream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "quadarm/app/controller_factory.h"
#include "quadarm/app/csv_log.h"
#include "quadarm/app/input_error.h"
#include "quadarm/app/limit_metrics.h"
#include "quadarm/app/loco_metrics.h"
#include "quadarm/app/output_file.h"
#include "quadarm/app/random_teleop.h"
#include "quadarm/app/scenario_setup.h"
#include "quadarm/app/timeline.h"
#include "quadarm/app/tracking_metrics.h"
#include "quadarm/sim/simulation.h"

namespace quadarm::app {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kProgressEvery_s = 2.0;  // wall-clock seconds between progress lines

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// Tilt of the trunk from upright: the angle between its z axis and world z (rad).
double tilt_rad(const control::RobotState& s) {
  const Eigen::Quaterniond quat(s.q[3], s.q[4], s.q[5], s.q[6]);
  const double cos_tilt = (quat.normalized().toRotationMatrix().col(2)).z();
  return std::acos(std::clamp(cos_tilt, -1.0, 1.0));
}

}  // namespace

std::vector<std::string> checkExpectations(const std::vector<Expectation>& expect,
                                           const Metrics& metrics) {
  std::vector<std::string> failed;
  for (const Expectation& x : expect) {
    if (!metrics.contains(x.metric)) {
      failed.push_back(x.metric + ": expected a value, the run did not produce this metric");
      continue;
    }
    const auto& value = metrics.at(x.metric);
    // The scenario reader matched each expectation to its metric's type; a value of another type
    // here is a defect of the run, reported as a failure rather than thrown.
    if (x.is_bool != value.is_boolean() || (!x.is_bool && !value.is_number())) {
      failed.push_back(x.metric + ": expected a " + (x.is_bool ? "true/false" : "number") +
                       " metric, the run produced " + value.type_name());
      continue;
    }
    if (x.is_bool) {
      if (value.get<bool>() != x.bool_value) {
        failed.push_back(x.metric + ": expected " + (x.bool_value ? "true" : "false") + ", got " +
                         (value.get<bool>() ? "true" : "false"));
      }
      continue;
    }
    const double v = value.get<double>();
    const bool ok = x.kind == Expectation::Kind::Max   ? v <= x.value
                    : x.kind == Expectation::Kind::Min ? v >= x.value
                                                       : v == x.value;
    if (!ok) {
      const char* op = x.kind == Expectation::Kind::Max
                           ? "<="
                           : (x.kind == Expectation::Kind::Min ? ">=" : "==");
      failed.push_back(x.metric + ": expected " + op + " " + std::to_string(x.value) + ", got " +
                       std::to_string(v));
    }
  }
  return failed;
}

namespace {

// What can only be checked with the scene loaded: the controller's friction coefficient may not
// exceed the terrain's (the controller would plan forces the ground cannot give).
void checkAgainstScene(const Scenario& scenario, const sim::Simulation& sim) {
  if (scenario.controller.type != "wbc") return;
  // friction_mu sets both modes' coefficient; without it each mode has its own default.
  const double mu =
      std::max(scenario.controller.wbc.friction.mu, scenario.controller.trot.friction.mu);
  if (mu > sim.terrainFrictionMin()) {
    throw InputError(scenario.path + ": field 'controller.wbc.friction_mu': expected at most the " +
                     "terrain's friction coefficient " + std::to_string(sim.terrainFrictionMin()) +
                     ", found " + std::to_string(mu));
  }
}

// The scenario's simulation. Its settings were validated when the file was read, except the
// payload's body, which only the scene's model can tell.
std::unique_ptr<sim::Simulation> makeSimulation(const Scenario& scenario) {
  try {
    return std::make_unique<sim::Simulation>(scenario.scene_path, scenario.sim);
  } catch (const std::invalid_argument&) {
    throw InputError(scenario.path + ": field 'payload.body': expected a body of the robot, " +
                     "found '" + scenario.sim.payload_body + "'");
  }
}

// The controller model's weight: its mass under its own MJCF gravity (the planned-fall metric).
double robotWeight_N(const model::RobotModel& robot) {
  const mjtNum* g = robot.mj().opt.gravity;
  return robot.totalMass_kg() * std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
}

}  // namespace

void checkScenario(const Scenario& scenario) {
  const model::RobotModel robot(scenario.robot_path);
  const std::unique_ptr<sim::Simulation> simulation = makeSimulation(scenario);
  sim::Simulation& sim = *simulation;
  checkAgainstScene(scenario, sim);
  addPushes(scenario, expandTimeline(scenario.timeline, 0), sim);
  std::unique_ptr<control::Controller> controller = makeController(scenario.controller, robot);
  sim.reset(initialPose(scenario, robot), model::VectorV::Zero());
  controller->reset(sim.state());
}

RunResult runScenario(const Scenario& scenario, const RunOptions& options) {
  const double duration_s = options.duration_s.value_or(scenario.duration_s);
  // The CLI checks --duration with the text as given; this guards every other caller, since the
  // tick count and its buffers follow from the duration.
  if (const std::string error =
          durationError("--duration", duration_s, std::to_string(duration_s), scenario.sim);
      !error.empty()) {
    throw InputError(error);
  }
  const model::RobotModel robot(scenario.robot_path);
  const std::unique_ptr<sim::Simulation> simulation = makeSimulation(scenario);
  sim::Simulation& sim = *simulation;
  checkAgainstScene(scenario, sim);
  const std::vector<TimelineEvent> events = expandTimeline(scenario.timeline, options.seed);
  addPushes(scenario, events, sim);
  std::unique_ptr<control::Controller> controller = makeController(scenario.controller, robot);
  // Opened before the run so a bad path fails before any work; committed only at the end.
  std::unique_ptr<OutputFile> metrics_file;
  if (!options.metrics_path.empty())
    metrics_file = std::make_unique<OutputFile>(options.metrics_path, "--metrics");
  std::unique_ptr<CsvLog> log;
  if (!options.log_path.empty()) {
    log = std::make_unique<CsvLog>(options.log_path, robot, controller->tracking());
  }

  const model::VectorQ q0 = initialPose(scenario, robot);
  sim.reset(q0, model::VectorV::Zero());
  TimelinePlayer timeline(events, scenario.initial_mode);
  controller->reset(sim.state());
  for (RunObserver* o : options.observers) o->onStart(sim, *controller);

  const long ticks = static_cast<long>(std::ceil(duration_s / sim.controlPeriod_s() - 1e-9));
  std::vector<double> tick_us, tick_cpu_us;
  std::vector<int> tick_qp_iterations;  // the HQP's work, per tick (0 without an HQP)
  tick_us.reserve(ticks);
  tick_cpu_us.reserve(ticks);
  tick_qp_iterations.reserve(ticks);
  control::JointCommand command;
  double drift_xy_m = 0.0;
  double tilt_max_rad = 0.0;

  std::vector<double> push_starts_s;
  for (const TimelineEvent& e : events) {
    if (e.kind == TimelineEvent::Kind::Push) push_starts_s.push_back(e.push.start_s);
  }
  LimitMetrics limit_metrics(robot, push_starts_s);
  LocoMetrics loco_metrics(sim.controlPeriod_s(), locoMetricsSettings(scenario.controller.trot.gait,
                                                                      robotWeight_N(robot)));
  SimHand hand(sim);  // the chicken-head metrics' hand: the simulation's, not the controller's
  std::unique_ptr<TrackingMetrics> tracking_metrics;
  const Clock::time_point start = Clock::now();
  Clock::time_point last_progress = start;
  for (long k = 0; k < ticks; ++k) {
    const control::RobotState state = sim.state();
    const control::OperatorCommand& op = timeline.at(state.t_s);
    const double cpu0_us = threadCpuTime_us();
    const Clock::time_point t0 = Clock::now();
    controller->compute(state, op, command);
    tick_us.push_back(seconds(Clock::now() - t0) * 1e6);
    tick_cpu_us.push_back(threadCpuTime_us() - cpu0_us);
    tick_qp_iterations.push_back(controller->tracking() ? controller->tracking()->qp_iterations
                                                        : 0);
    const LimitTick& limit_tick = limit_metrics.update(sim, state, command, controller->tracking());
    const LocoTick& loco_tick =
        loco_metrics.update(locoTickInput(sim, state, op, controller->tracking(), hand));
    // The manipulation metrics are over manipulation ticks only: a trotting stack's ee_ref_* is
    // the arm's world target (or its measured hand), judged by the loco metrics' ee_pos_dev_*.
    const control::TrackingDiagnostics* tracking = controller->tracking();
    if (tracking != nullptr && !tracking->loco) {
      if (!tracking_metrics) {
        tracking_metrics = std::make_unique<TrackingMetrics>(robot);
        tracking_metrics->start(sim, *tracking);
      }
      tracking_metrics->update(sim, *tracking);
    }

    drift_xy_m = std::max(drift_xy_m, (state.q.head<2>() - q0.head<2>()).norm());
    tilt_max_rad = std::max(tilt_max_rad, tilt_rad(state));
    const bool upright = sim.stepControlPeriod(command);
    if (log)
      log->write(state, command, sim.appliedTorque(), tick_us.back(), controller->tracking(),
                 limit_tick, loco_tick);
    for (RunObserver* o : options.observers) o->onControlPeriod(sim, *controller);
    if (options.progress != nullptr && seconds(Clock::now() - last_progress) > kProgressEvery_s) {
      last_progress = Clock::now();
      *options.progress << "[quadarm] " << scenario.name << ": t = " << sim.time_s() << " / "
                        << duration_s << " s, realtime factor "
                        << sim.time_s() / seconds(last_progress - start) << std::endl;
    }
    if (!upright) break;
  }
  const double wall_s = seconds(Clock::now() - start);
  for (RunObserver* o : options.observers) o->onEnd(sim);

  const sim::SimCounters& sc = sim.counters();
  const control::ControllerCounters& cc = controller->counters();
  const Percentiles tick = percentiles(tick_us);
  RunResult result;
  Metrics& m = result.metrics;
  m["scenario"] = scenario.name;
  m["controller"] = controller->name();
  m["seed"] = options.seed;
  m["fell"] = sc.fell;
  m["fall_reason"] = sc.fall_reason;
  m["sim_time_s"] = sim.time_s();
  m["wall_time_s"] = wall_s;
  m["realtime_factor"] = wall_s > 0.0 ? sim.time_s() / wall_s : 0.0;
  m["control_ticks"] = sc.control_ticks;
  m["tick_us_median"] = tick.median;
  m["tick_us_p99"] = tick.p99;
  m["tick_us_max"] = tick.max;
  const Percentiles cpu = percentiles(tick_cpu_us);
  m["tick_cpu_us_median"] = cpu.median;
  m["tick_cpu_us_p99"] = cpu.p99;
  m["tick_cpu_us_p999"] = cpu.p999;
  m["tick_cpu_us_max"] = cpu.max;
  const auto slowest = std::max_element(tick_cpu_us.begin(), tick_cpu_us.end());
  m["tick_cpu_us_max_at_s"] =
      slowest == tick_cpu_us.end() ? 0.0 : (slowest - tick_cpu_us.begin()) * sim.controlPeriod_s();
  // The solver's share of the slowest tick: a slow tick with few iterations was not the HQP's.
  m["hqp_iterations_at_slowest_tick"] =
      slowest == tick_cpu_us.end() ? 0 : tick_qp_iterations[slowest - tick_cpu_us.begin()];
  const auto busiest = std::max_element(tick_qp_iterations.begin(), tick_qp_iterations.end());
  m["hqp_iterations_max"] = busiest == tick_qp_iterations.end() ? 0 : *busiest;
  m["hqp_iterations_max_at_s"] =
      busiest == tick_qp_iterations.end()
          ? 0.0
          : (busiest - tick_qp_iterations.begin()) * sim.controlPeriod_s();
  m["torque_clipped_ticks"] = sc.torque_clipped_ticks;
  m["nonfinite_state_ticks"] = cc.nonfinite_state_ticks;
  m["qp_fallback_ticks"] = cc.qp_fallback_ticks;
  m["qp_partial_ticks"] = cc.qp_partial_ticks;
  m["mode_switches"] = cc.mode_switches;
  m["mode_events_refused"] = cc.mode_events_refused;
  m["torque_saturated_ticks"] = cc.torque_saturated_ticks;
  m["friction_violation_ticks"] = cc.friction_violation_ticks;
  m["torque_step_bound_ticks"] = cc.torque_step_bound_ticks;
  m["self_collision_ticks"] = sc.self_collision_ticks;
  m["self_collision_first"] = sc.self_collision_first;
  m["leg_terrain_contact_ticks"] = sc.leg_terrain_contact_ticks;
  m["leg_terrain_contact_first"] = sc.leg_terrain_contact_first;
  m["base_z_min_m"] = sc.base_z_min_m;
  m["base_drift_xy_m"] = drift_xy_m;
  m["base_tilt_max_rad"] = tilt_max_rad;
  limit_metrics.write(m);
  if (tracking_metrics) tracking_metrics->write(m);
  loco_metrics.write(m);  // only when the controller ran a trotting stack
  result.failed_expectations = checkExpectations(scenario.expect, m);

  if (log) log->commit();
  if (metrics_file) {
    // Text from the model (a geom name in fall_reason) is not checked as UTF-8 the way the
    // scenario is: replace what is not UTF-8 rather than throw after the whole run.
    metrics_file->stream() << m.dump(2, ' ', false, Metrics::error_handler_t::replace) << '\n';
    metrics_file->commit();
  }
  return result;
}

}  // namespace quadarm::app
