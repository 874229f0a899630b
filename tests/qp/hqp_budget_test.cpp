// HqpSolver's infeasible path under its iteration budget (HqpSettings::iteration_budget), on the
// robot's recorded ticks (tests/qp/data/) and on control loops around them (b and f moving
// smoothly, as from one 2 ms tick to the next): with enough budget the answer is the exact one
// (an unbudgeted cold solve, and the independent sequential oracle), warm starts change nothing,
// a budget that runs out is reported as BudgetExhausted with a finite point that is still optimal
// for the levels above the reported one, and no solve allocates.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "eigen_checks.h"
#include "quadarm/qp/hqp.h"
#include "quadarm/qp/hqp_problem_file.h"
#include "random_problems.h"
#include "sequential_oracle.h"

namespace quadarm::qp {
namespace {

const std::string kData = std::string(QUADARM_QP_TEST_DATA_DIR);
const char* const kRecorded[] = {"reach_ground_limits_maxiter.hqp",
                                 "reach_far_wrist_singularity.hqp"};
constexpr int kLoopTicks = 40;
constexpr double kTick_s = 0.002;  // controller period
constexpr double kWave_Hz = 2.0;   // motion of the data
constexpr double kWaveRel = 0.01;  // amplitude, relative to each entry
constexpr double kWaveAbs = 1e-3;  // amplitude floor, for entries near zero
constexpr int kUnlimited = std::numeric_limits<int>::max();

std::vector<LevelShape> shapesOf(const HqpProblem& p) {
  std::vector<LevelShape> shapes;
  for (const Task& t : p.levels) shapes.push_back(shapeOf(t));
  return shapes;
}

// Tick k of a control loop around a recorded problem: every b and f entry moves by a sine about
// its recorded value (phases drawn from a fixed seed, the same for every tick).
std::vector<Task> loopTick(const HqpProblem& recorded, int k) {
  test::Rng rng(7);
  std::vector<Task> levels = recorded.levels;
  const auto move = [&](Eigen::VectorXd& v) {
    for (int i = 0; i < v.size(); ++i) {
      const double phase = rng.uniform(0.0, 6.3);
      v(i) += (kWaveRel * std::abs(v(i)) + kWaveAbs) *
              std::sin(2.0 * std::numbers::pi * kWave_Hz * k * kTick_s + phase);
    }
  };
  for (Task& t : levels) {
    move(t.b);
    move(t.f);
  }
  return levels;
}

int totalIterations(const HqpSolver& s) {
  int sum = 0;
  for (const LevelDiagnostics& dg : s.diagnostics()) sum += dg.iterations;
  return sum;
}

double relativeGap(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / (1.0 + b.norm());
}

class RecordedTick : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { recorded_ = readHqpProblemFile(kData + "/" + GetParam()); }
  HqpProblem recorded_;
};

TEST_P(RecordedTick, BudgetedWarmLoopMatchesTheExactColdSolves) {
  HqpSolver warm;
  warm.setup(recorded_.num_vars, shapesOf(recorded_));
  HqpSolver exact;
  exact.setup(recorded_.num_vars, shapesOf(recorded_));
  exact.settings().warm_start = false;
  exact.settings().iteration_budget = kUnlimited;
  int slack_solves = 0;
  // The first tick is cold; the budget is sized for the loop's warm ticks.
  warm.settings().iteration_budget = kUnlimited;
  for (int k = 0; k < kLoopTicks; ++k) {
    SCOPED_TRACE("tick " + std::to_string(k));
    const std::vector<Task> levels = loopTick(recorded_, k);
    ASSERT_EQ(warm.solve(levels), QpStatus::Solved);
    warm.settings().iteration_budget = HqpSettings{}.iteration_budget;
    ASSERT_EQ(exact.solve(levels), QpStatus::Solved);
    // The slack QPs' 1e-10 Tikhonov term decides the solution along the directions the levels
    // leave flat: there the answer is only as well-conditioned as 1e-10 allows.
    EXPECT_LE(relativeGap(warm.solution(), exact.solution()), 1e-7);
    for (std::size_t p = 0; p < levels.size(); ++p) {
      slack_solves += warm.diagnostics()[p].used_slack_qp;
      EXPECT_EQ(warm.diagnostics()[p].status, QpStatus::Solved);
    }
  }
  EXPECT_GT(slack_solves, kLoopTicks);  // the loop ran the infeasible path, not a shortcut
}

// The independent oracle on the wrist tick. On the reach-ground tick its proximal rounds crawl
// (the reason for HqpSettings::slack_regularisation): there robot_regression_test.cpp compares
// with the smallest possible slack instead.
TEST(HqpBudget, WristTickAgreesWithTheSequentialOracle) {
  const HqpProblem recorded = readHqpProblemFile(kData + "/" + kRecorded[1]);
  HqpSolver s;
  s.setup(recorded.num_vars, shapesOf(recorded));
  ASSERT_EQ(s.solve(recorded.levels), QpStatus::Solved);  // within the default budget, cold
  const test::SequentialSolution oracle =
      test::solveSequentially(recorded.levels, recorded.num_vars);
  ASSERT_EQ(oracle.status, QpStatus::Solved);
  for (std::size_t p = 0; p < recorded.levels.size(); ++p) {
    SCOPED_TRACE("level " + std::to_string(p));
    const double scale = 1.0 + oracle.eq_residual[p] + oracle.slack_norm[p];
    EXPECT_NEAR(s.diagnostics()[p].eq_residual_norm, oracle.eq_residual[p], 1e-6 * scale);
    EXPECT_NEAR(s.diagnostics()[p].slack_norm, oracle.slack_norm[p], 1e-6 * scale);
  }
}

// Cold, the reach-ground tick needs more than the default budget: the first solve reports it,
// and the next tick, warm-started from where the budget stopped, solves exactly.
TEST(HqpBudget, ReachGroundTickColdResumesOnTheNextTick) {
  const HqpProblem recorded = readHqpProblemFile(kData + "/" + kRecorded[0]);
  HqpSolver exact;
  exact.setup(recorded.num_vars, shapesOf(recorded));
  exact.settings().iteration_budget = kUnlimited;
  HqpSolver s;
  s.setup(recorded.num_vars, shapesOf(recorded));
  ASSERT_EQ(s.solve(loopTick(recorded, 0)), QpStatus::BudgetExhausted);
  EXPECT_TRUE(s.solution().allFinite());
  int ticks = 1;
  while (ticks < 5 && s.solve(loopTick(recorded, ticks)) != QpStatus::Solved) ++ticks;
  EXPECT_LE(ticks, 2);
  ASSERT_EQ(exact.solve(loopTick(recorded, ticks)), QpStatus::Solved);
  EXPECT_LE(relativeGap(s.solution(), exact.solution()), 1e-7);
}

TEST_P(RecordedTick, ExhaustedBudgetIsReportedWithAPointOptimalForTheLevelsAbove) {
  HqpSolver exact;
  exact.setup(recorded_.num_vars, shapesOf(recorded_));
  exact.settings().warm_start = false;
  exact.settings().iteration_budget = kUnlimited;
  ASSERT_EQ(exact.solve(recorded_.levels), QpStatus::Solved);
  const int needed = totalIterations(exact);
  ASSERT_GT(needed, 4);
  HqpSolver s;
  s.setup(recorded_.num_vars, shapesOf(recorded_));
  s.settings().warm_start = false;
  for (const int budget : {0, needed / 4, needed / 2, needed - 1}) {
    SCOPED_TRACE("budget " + std::to_string(budget));
    s.settings().iteration_budget = budget;
    ASSERT_EQ(s.solve(recorded_.levels), QpStatus::BudgetExhausted);
    EXPECT_EQ(s.status(), QpStatus::BudgetExhausted);
    EXPECT_TRUE(s.solution().allFinite());
    EXPECT_LE(totalIterations(s), budget + recorded_.num_vars);  // the drop steps of a warm start
    int first = 0;  // the first level not solved; every level from it on reports the budget
    while (s.diagnostics()[first].status == QpStatus::Solved) ++first;
    for (std::size_t p = first; p < recorded_.levels.size(); ++p) {
      EXPECT_EQ(s.diagnostics()[p].status, QpStatus::BudgetExhausted) << "level " << p;
    }
    // The levels above it are optimal at the returned point: their optimal values are the exact
    // solve's.
    for (int p = 0; p < first; ++p) {
      SCOPED_TRACE("level " + std::to_string(p));
      const double scale = 1.0 + exact.diagnostics()[p].eq_residual_norm;
      EXPECT_NEAR(s.diagnostics()[p].eq_residual_norm, exact.diagnostics()[p].eq_residual_norm,
                  1e-9 * scale);
      EXPECT_NEAR(s.diagnostics()[p].slack_norm, exact.diagnostics()[p].slack_norm, 1e-9 * scale);
    }
  }
  // Exactly the budget the exact solve needed is enough, and gives its answer.
  s.settings().iteration_budget = needed;
  ASSERT_EQ(s.solve(recorded_.levels), QpStatus::Solved);
  EXPECT_LE(relativeGap(s.solution(), exact.solution()), 1e-12);
}

TEST_P(RecordedTick, LoopWithExhaustedBudgetsAllocatesNothing) {
  HqpSolver s;
  s.setup(recorded_.num_vars, shapesOf(recorded_));
  s.settings().iteration_budget = kUnlimited;
  std::vector<std::vector<Task>> ticks;
  for (int k = 0; k < 8; ++k) ticks.push_back(loopTick(recorded_, k));
  ASSERT_EQ(s.solve(ticks[0]), QpStatus::Solved);
  const std::size_t eigen_before = test::forbiddenEigenAllocations();
  std::size_t allocations = 0;
  int exhausted = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  {
    quadarm::test::AllocationScope scope;
    for (int k = 1; k < 8; ++k) {
      // Alternately a budget that runs out and one that suffices.
      s.settings().iteration_budget = k % 2 == 0 ? 3 : kUnlimited;
      exhausted += s.solve(ticks[k]) == QpStatus::BudgetExhausted;
    }
    s.resetWarmStart();
    s.solve(ticks[0]);
    allocations = scope.allocations();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(test::forbiddenEigenAllocations(), eigen_before);
  EXPECT_EQ(s.status(), QpStatus::Solved);
  EXPECT_GT(exhausted, 0);  // the loop did run out of budget
}

INSTANTIATE_TEST_SUITE_P(Hqp, RecordedTick, ::testing::ValuesIn(kRecorded));

}  // namespace
}  // namespace quadarm::qp
