// Benchmarks of the HQP solver on hierarchies of the robot's shape (shared/METHOD.md), built from
// random matrices of the real dimensions and ranks until the robot model provides the real ones.
//
// y = [vdot (24: base 6, joints 18); lambda (12: 4 feet x 3)]. Level 1 in both modes:
//   dynamics [M_b, -J_cb^T] y = -h_b (6, full row rank), stance feet [J_c,i, 0] y = -Jdot v (3
//   each), friction pyramids (5 rows per foot, on its force only: -n.f <= -f_min, (+-t - mu n).f <=
//   0; a swing foot's normal row is reversed, n.f <= 0, which with its 4 tangential rows bounds its
//   force to 0 in the same 5 rows), torque limits +-[M_j, -J_cj^T] y <= tau_max -+ h_j (36), joint
//   limits +-[0 I 0] y <= qdd bounds (36): 92 rows.
// Loco-manipulation (trot, FL and HR in stance): level 2 swing feet (6), 3 base orientation (3),
//   4 centroidal momentum [A_G, 0] (6).
// Manipulation (4 feet in stance, 18 equality rows at level 1): 2 end effector [J_ee, 0] (6),
//   3 base [I_6 0] (6).
//
// Feasible by construction: a point y*(t) meets every row (stance forces inside their cones, one on
// a cone edge; swing forces 0), every task's target is its value at y*(t), and a few torque and
// joint-acceleration limits sit within a small, time-varying margin of y*(t) (zero half the time).
// The solver's point differs from y* (the last level leaves freedom), and 5-15 rows end up active
// (counter active_rows, level 1 rows at their bound at the solution).
//
// BM_Hqp_LocoManipulation, BM_Hqp_Manipulation: a control loop. The data (mass matrix, Jacobians,
// y*, margins) move smoothly with time, one problem per 2 ms tick over a 2 s periodic trajectory,
// and every solve is warm-started from the previous tick, as in the controller.
// *_Independent: 64 unrelated random problems in turn, warm-started from the previous one, which
// is no help: the worst case for the active-set method. *_Cold: the control loop without warm
// start.
//
// BM_Hqp_RecordedInfeasible/<tick>: the robot's recorded ticks (tests/qp/data/*.hqp; 0 = reach
// ground, where the limits level needs slacks; 1 = wrist singularity, where the lower levels
// conflict with the limits), replayed as a control loop: kRecordedTicks consecutive ticks whose b
// and f move smoothly about the recorded values (each entry by a sine of 1% of its size plus 1e-3,
// 0.5-2 Hz, random phase; the ticks stay infeasible), warm-started. *_Cold: the same ticks, cold.
//
// Counters: median_us and p99_us per full solve (each solve timed individually), max_us;
// cpu_median_us, cpu_p99_us, cpu_max_us the same in the thread's CPU time (on a loaded machine the
// wall-clock tail is mostly time spent descheduled, which CPU time leaves out); worst_tick_us the
// slowest problem's fastest solve over the passes through the problem list (every pass does the
// same work, warm starts included: the minimum over passes filters out the other processes, the
// maximum over problems is the worst case of the solver; needs several passes, see passes); lN_us
// the median time of level N, lN_iter its mean active-set iterations, active_rows, slack_qp the
// fraction of level solves that needed the slack QP, failures (solves not Solved).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "quadarm/qp/hqp.h"
#include "quadarm/qp/hqp_problem_file.h"
#include "random_problems.h"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using quadarm::qp::HqpSolver;
using quadarm::qp::LevelShape;
using quadarm::qp::QpStatus;
using quadarm::qp::Task;

constexpr int kBase = 6;
constexpr int kJoints = 18;
constexpr int kDofs = kBase + kJoints;  // 24
constexpr int kFeet = 4;
constexpr int kForces = 3 * kFeet;      // 12
constexpr int kVars = kDofs + kForces;  // 36
constexpr double kMu = 0.5;             // friction coefficient of the pyramid
constexpr double kFmin_N = 5.0;         // minimum normal force of a stance foot
constexpr double kWeight_N = 250.0;     // robot weight m g
constexpr double kTick_s = 0.002;       // controller period (500 Hz)
constexpr int kTicks = 1000;            // 2 s trajectory, periodic
constexpr double kBaseFreq_Hz = 0.5;    // every frequency is a multiple: the trajectory is periodic
constexpr int kIndependent = 64;
constexpr int kTightTorques = 3;         // torque limits near y*
constexpr int kTightJoints = 6;          // joint-acceleration limits near y*
constexpr int kRecordedTicks = 500;      // 1 s of control ticks around a recorded one
constexpr double kRecordedWave = 0.01;   // relative amplitude of the data's motion
constexpr double kRecordedFloor = 1e-3;  // absolute part of the amplitude (entries near 0)
const char* const kRecordedFiles[] = {"reach_ground_limits_maxiter.hqp",
                                      "reach_far_wrist_singularity.hqp"};

// The qp tests' random source: the same generator and fill order, so the same problems.
using quadarm::qp::test::Rng;

// A random signal a sin(2 pi f t + phase), f a multiple of the base frequency.
struct Wave {
  double amplitude = 0.0, freq_Hz = 0.0, phase = 0.0;
  double at(double t) const {
    return amplitude * std::sin(2.0 * std::numbers::pi * freq_Hz * t + phase);
  }
  static Wave random(Rng& rng, double amplitude) {
    return {amplitude, kBaseFreq_Hz * std::floor(rng.uniform(1.0, 5.0)), rng.uniform(0.0, 6.3)};
  }
};

// One robot in one stance, its data as functions of time.
struct Scenario {
  bool loco = true;
  std::vector<bool> stance;
  MatrixXd M0, M1, Jc0, Jc1;  // mass matrix (24 x 24), contact Jacobians (12 x 24), and drifts
  MatrixXd J2, J3;            // manipulation: end effector, base; loco: J3 centroidal momentum
  VectorXd h, y0;
  std::vector<Wave> y_wave, margin_wave;
  Wave matrix_wave;
  VectorXd loose;   // margins of the limits far from y*: torques (18), then joint hi/lo (2 x 18)
  VectorXd offset;  // added to the last level's target (zero: reachable)
};

Scenario makeScenario(unsigned seed, bool loco, double unreachable = 0.0) {
  Rng rng(seed);
  Scenario s;
  s.offset = unreachable * rng.gaussian(6, 1);
  s.loco = loco;
  s.stance = loco ? std::vector<bool>{true, false, false, true} : std::vector<bool>(kFeet, true);
  const MatrixXd B = rng.gaussian(kDofs, kDofs);
  s.M0 = 0.1 * B * B.transpose() + 2.0 * MatrixXd::Identity(kDofs, kDofs);
  const MatrixXd B1 = rng.gaussian(kDofs, kDofs);
  s.M1 = 0.05 * (B1 + B1.transpose());  // keeps M symmetric positive definite
  s.Jc0 = rng.gaussian(kForces, kDofs);
  s.Jc1 = 0.05 * rng.gaussian(kForces, kDofs);
  s.h = 20.0 * rng.gaussian(kDofs, 1);
  if (loco) {
    s.J3 = rng.gaussian(6, kDofs);  // centroidal momentum (swing feet: rows of Jc)
  } else {
    s.J2 = rng.gaussian(6, kDofs);  // end effector
    s.J3.setZero(6, kDofs);
    s.J3.leftCols(kBase).setIdentity();  // base
  }
  const int num_stance = static_cast<int>(std::count(s.stance.begin(), s.stance.end(), true));
  s.y0 = VectorXd::Zero(kVars);
  s.y0.head(kDofs) = 0.5 * rng.gaussian(kDofs, 1);
  bool edge = true;
  for (int f = 0; f < kFeet; ++f) {
    if (!s.stance[f]) continue;
    const double fz = kWeight_N / num_stance * rng.uniform(0.8, 1.2);
    const double fx = edge ? kMu * fz : 0.3 * kMu * fz * rng.uniform(-1.0, 1.0);
    const double fy = 0.3 * kMu * fz * rng.uniform(-1.0, 1.0);
    s.y0.segment(kDofs + 3 * f, 3) << fx, fy, fz;
    edge = false;
  }
  for (int i = 0; i < kDofs; ++i) s.y_wave.push_back(Wave::random(rng, 0.2));
  for (int i = 0; i < kTightTorques + kTightJoints; ++i)
    s.margin_wave.push_back(Wave::random(rng, 1.0));
  s.matrix_wave = Wave::random(rng, 1.0);
  s.loose.resize(3 * kJoints);
  for (int i = 0; i < kJoints; ++i) s.loose(i) = rng.uniform(2.0, 20.0);
  for (int i = kJoints; i < 3 * kJoints; ++i) s.loose(i) = rng.uniform(0.3, 2.0);
  return s;
}

// Friction rows of one foot (5 x 3) with normal n = z, tangents x, y.
MatrixXd pyramid(bool stance) {
  MatrixXd P(5, 3);
  P << 0, 0, stance ? -1.0 : 1.0, 1, 0, -kMu, -1, 0, -kMu, 0, 1, -kMu, 0, -1, -kMu;
  return P;
}

Task motionTask(const std::string& name, const MatrixXd& J, const VectorXd& y) {
  Task t;
  t.name = name;
  t.A.setZero(J.rows(), kVars);
  t.A.leftCols(kDofs) = J;
  t.b = t.A * y;
  return t;
}

std::vector<Task> problemAt(const Scenario& s, double t) {
  const double w = s.matrix_wave.at(t);
  const MatrixXd M = s.M0 + w * s.M1;
  const MatrixXd Jc = s.Jc0 + w * s.Jc1;
  VectorXd y = s.y0;
  for (int i = 0; i < kDofs; ++i) y(i) += s.y_wave[i].at(t);
  const int num_stance = static_cast<int>(std::count(s.stance.begin(), s.stance.end(), true));

  Task t1;
  t1.name = "dynamics, contacts, limits";
  t1.A.setZero(kBase + 3 * num_stance, kVars);
  t1.A.block(0, 0, kBase, kDofs) = M.topRows(kBase);
  t1.A.block(0, kDofs, kBase, kForces) = -Jc.leftCols(kBase).transpose();
  int row = kBase;
  for (int f = 0; f < kFeet; ++f) {
    if (!s.stance[f]) continue;
    t1.A.block(row, 0, 3, kDofs) = Jc.middleRows(3 * f, 3);
    row += 3;
  }
  t1.b = t1.A * y;  // h_b = -b_dynamics and Jdot v = -b_contacts follow from y*

  t1.D.setZero(5 * kFeet + 4 * kJoints, kVars);
  t1.f.setZero(t1.D.rows());
  row = 0;
  for (int f = 0; f < kFeet; ++f) {
    t1.D.block(row, kDofs + 3 * f, 5, 3) = pyramid(s.stance[f]);
    t1.f(row) = s.stance[f] ? -kFmin_N : 0.0;
    row += 5;
  }
  // Torques tau = M_j vdot + h_j - J_cj^T lambda, |tau| <= tau_max.
  MatrixXd T(kJoints, kVars);
  T << M.bottomRows(kJoints), -Jc.rightCols(kJoints).transpose();
  const VectorXd tau = T * y + s.h.tail(kJoints);
  VectorXd tau_max(kJoints), hi(kJoints), lo(kJoints);
  for (int j = 0; j < kJoints; ++j) {
    // N m; the tight ones sit exactly at y* half of the time
    const double margin = j < kTightTorques ? std::max(0.0, s.margin_wave[j].at(t)) : s.loose(j);
    tau_max(j) = std::abs(tau(j)) + margin;
  }
  t1.D.middleRows(row, kJoints) = T;
  t1.f.segment(row, kJoints) = tau_max - s.h.tail(kJoints);
  row += kJoints;
  t1.D.middleRows(row, kJoints) = -T;
  t1.f.segment(row, kJoints) = tau_max + s.h.tail(kJoints);
  row += kJoints;
  for (int j = 0; j < kJoints; ++j) {
    const int tight = j - (kJoints - kTightJoints);  // the last joints, alternating sides
    const double near =
        tight >= 0 ? 0.1 * std::max(0.0, s.margin_wave[kTightTorques + tight].at(t)) : 0.0;
    hi(j) = y(kBase + j) + (tight >= 0 && j % 2 == 0 ? near : s.loose(kJoints + j));  // rad/s^2
    lo(j) = y(kBase + j) - (tight >= 0 && j % 2 == 1 ? near : s.loose(2 * kJoints + j));
  }
  t1.D.block(row, kBase, kJoints, kJoints).setIdentity();
  t1.f.segment(row, kJoints) = hi;
  row += kJoints;
  t1.D.block(row, kBase, kJoints, kJoints) = -MatrixXd::Identity(kJoints, kJoints);
  t1.f.segment(row, kJoints) = -lo;

  std::vector<Task> levels{t1};
  if (s.loco) {
    MatrixXd swing(6, kDofs);
    swing << Jc.middleRows(3, 3), Jc.middleRows(6, 3);
    MatrixXd orientation = MatrixXd::Zero(3, kDofs);
    orientation.block(0, 3, 3, 3).setIdentity();
    levels.push_back(motionTask("swing feet", swing, y));
    levels.push_back(motionTask("base orientation", orientation, y));
    levels.push_back(motionTask("centroidal momentum", s.J3, y));
  } else {
    levels.push_back(motionTask("end effector", s.J2, y));
    levels.push_back(motionTask("base", s.J3, y));
  }
  levels.back().b += s.offset;
  return levels;
}

std::vector<std::vector<Task>> controlLoop(bool loco, double unreachable = 0.0) {
  const Scenario s = makeScenario(1000u, loco, unreachable);
  std::vector<std::vector<Task>> ticks;
  for (int k = 0; k < kTicks; ++k) ticks.push_back(problemAt(s, k * kTick_s));
  return ticks;
}

std::vector<std::vector<Task>> independent(bool loco) {
  std::vector<std::vector<Task>> problems;
  for (int i = 0; i < kIndependent; ++i) {
    problems.push_back(problemAt(makeScenario(2000u + static_cast<unsigned>(i), loco), 0.0));
  }
  return problems;
}

// Moves every entry of v by a smooth wave about its recorded value.
void perturb(Rng& rng, double t, const VectorXd& recorded, VectorXd& v) {
  for (int i = 0; i < v.size(); ++i) {
    const double amplitude = kRecordedWave * std::abs(recorded(i)) + kRecordedFloor;
    const Wave wave{amplitude, kBaseFreq_Hz * std::floor(rng.uniform(1.0, 5.0)),
                    rng.uniform(0.0, 6.3)};
    v(i) = recorded(i) + wave.at(t);
  }
}

// kRecordedTicks ticks around a recorded one; the waves' frequencies and phases are drawn once
// (the same seed for every tick), so consecutive ticks differ smoothly.
std::vector<std::vector<Task>> recordedLoop(int which) {
  const quadarm::qp::HqpProblem recorded = quadarm::qp::readHqpProblemFile(
      std::string(QUADARM_QP_TEST_DATA_DIR) + "/" + kRecordedFiles[which]);
  std::vector<std::vector<Task>> ticks;
  for (int k = 0; k < kRecordedTicks; ++k) {
    Rng rng(3000u + static_cast<unsigned>(which));
    std::vector<Task> levels = recorded.levels;
    for (std::size_t p = 0; p < levels.size(); ++p) {
      perturb(rng, k * kTick_s, recorded.levels[p].b, levels[p].b);
      perturb(rng, k * kTick_s, recorded.levels[p].f, levels[p].f);
    }
    ticks.push_back(std::move(levels));
  }
  return ticks;
}

// CPU time of the calling thread, in microseconds.
double threadCpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

void runHqp(benchmark::State& state, const std::vector<std::vector<Task>>& problems, bool warm) {
  std::vector<LevelShape> shapes;
  for (const Task& t : problems[0]) shapes.push_back(quadarm::qp::shapeOf(t));
  const int num_levels = static_cast<int>(shapes.size());
  HqpSolver solver;
  solver.setup(kVars, shapes);
  solver.settings().warm_start = warm;
  for (const auto& p : problems) solver.solve(p);  // caches and warm-start state

  std::vector<double> times, cpu_times;
  std::vector<std::vector<double>> level_times(num_levels);
  std::vector<double> level_iters(num_levels, 0.0);
  times.reserve(1 << 20);
  cpu_times.reserve(1 << 20);
  for (auto& lt : level_times) lt.reserve(1 << 20);
  double active_rows = 0.0, slack_qp = 0.0;
  int failures = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& p = problems[i % problems.size()];
    const double cpu_start_us = threadCpu_us();
    const auto start = std::chrono::steady_clock::now();
    const QpStatus st = solver.solve(p);
    const auto stop = std::chrono::steady_clock::now();
    const double cpu_stop_us = threadCpu_us();
    benchmark::DoNotOptimize(solver.solution().data());
    state.PauseTiming();
    times.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    cpu_times.push_back(cpu_stop_us - cpu_start_us);
    failures += st != QpStatus::Solved;
    for (int l = 0; l < num_levels; ++l) {
      const auto& dg = solver.diagnostics()[l];
      level_times[l].push_back(dg.solve_time_us);
      level_iters[l] += dg.iterations;
      slack_qp += dg.used_slack_qp ? 1.0 : 0.0;
    }
    active_rows += solver.diagnostics()[0].active_inequalities;
    state.ResumeTiming();
    ++i;
  }
  const double n = static_cast<double>(times.size());
  state.counters["median_us"] = quantile(times, 0.5);
  state.counters["p99_us"] = quantile(times, 0.99);
  state.counters["max_us"] = *std::max_element(times.begin(), times.end());
  state.counters["cpu_median_us"] = quantile(cpu_times, 0.5);
  state.counters["cpu_p99_us"] = quantile(cpu_times, 0.99);
  state.counters["cpu_max_us"] = *std::max_element(cpu_times.begin(), cpu_times.end());
  std::vector<double> fastest(std::min(times.size(), problems.size()), 1e300);
  for (std::size_t k = 0; k < times.size(); ++k) {
    double& t = fastest[k % problems.size()];
    t = std::min(t, times[k]);
  }
  state.counters["worst_tick_us"] = *std::max_element(fastest.begin(), fastest.end());
  state.counters["passes"] = n / static_cast<double>(problems.size());
  for (int l = 0; l < num_levels; ++l) {
    const std::string level = std::to_string(l + 1);
    state.counters[std::string("l").append(level).append("_us")] = quantile(level_times[l], 0.5);
    state.counters[std::string("l").append(level).append("_iter")] = level_iters[l] / n;
  }
  state.counters["active_rows"] = active_rows / n;
  state.counters["slack_qp"] = slack_qp / (n * num_levels);
  state.counters["failures"] = failures;
}

void BM_Hqp_LocoManipulation(benchmark::State& state) {
  static const auto problems = controlLoop(true);
  runHqp(state, problems, true);
}
void BM_Hqp_Manipulation(benchmark::State& state) {
  static const auto problems = controlLoop(false);
  runHqp(state, problems, true);
}
void BM_Hqp_LocoManipulation_Cold(benchmark::State& state) {
  static const auto problems = controlLoop(true);
  runHqp(state, problems, false);
}
void BM_Hqp_LocoManipulation_Unreachable(benchmark::State& state) {
  static const auto problems = controlLoop(true, 50.0);
  runHqp(state, problems, true);
}
void BM_Hqp_LocoManipulation_Independent(benchmark::State& state) {
  static const auto problems = independent(true);
  runHqp(state, problems, true);
}
void BM_Hqp_Manipulation_Independent(benchmark::State& state) {
  static const auto problems = independent(false);
  runHqp(state, problems, true);
}

void BM_Hqp_RecordedInfeasible(benchmark::State& state) {
  static const std::vector<std::vector<Task>> problems[] = {recordedLoop(0), recordedLoop(1)};
  runHqp(state, problems[state.range(0)], true);
}
void BM_Hqp_RecordedInfeasible_Cold(benchmark::State& state) {
  static const std::vector<std::vector<Task>> problems[] = {recordedLoop(0), recordedLoop(1)};
  runHqp(state, problems[state.range(0)], false);
}

}  // namespace

BENCHMARK(BM_Hqp_LocoManipulation)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hqp_Manipulation)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hqp_LocoManipulation_Cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hqp_LocoManipulation_Unreachable)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hqp_LocoManipulation_Independent)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hqp_Manipulation_Independent)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_Hqp_RecordedInfeasible)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hqp_RecordedInfeasible_Cold)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
