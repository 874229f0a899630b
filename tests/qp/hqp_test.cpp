// HqpSolver: strict priority, agreement with an independent sequential (Kanoun) solution,
// warm against cold starts, early stop, allocations, and input checks.
#include "quadarm/qp/hqp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "alloc_counter.h"
#include "eigen_checks.h"
#include "random_problems.h"
#include "sequential_oracle.h"

namespace quadarm::qp {
namespace {

using test::HierarchyOptions;
using test::Rng;

// These tests check the cascade's exactness on problems of every size, many of them cold and
// infeasible at several levels: they lift the iteration budget (hqp_budget_test.cpp tests it).
constexpr int kNoBudget = std::numeric_limits<int>::max();

struct Solved {
  HqpStatus status;
  Eigen::VectorXd y;
  std::vector<LevelDiagnostics> diagnostics;
  std::vector<Eigen::VectorXd> slacks;
};

Solved solveFresh(const std::vector<Task>& levels, int n) {
  HqpSolver s;
  s.setup(n, test::shapesOf(levels));
  s.settings().iteration_budget = kNoBudget;
  Solved out;
  out.status = s.solve(levels);
  out.y = s.solution();
  out.diagnostics = s.diagnostics();
  for (std::size_t p = 0; p < levels.size(); ++p) out.slacks.push_back(s.levelSlacks(p));
  return out;
}

HierarchyOptions randomOptions(Rng& rng) {
  HierarchyOptions o;
  o.n = rng.integer(4, 20);
  o.levels = rng.integer(2, 5);
  o.max_eq = std::max(1, o.n / 2);
  o.max_ineq = o.n;
  o.infeasible_task = rng.uniform(0.2, 0.8);
  return o;
}

// Size of the terms a level's residual is made of, for relative comparisons.
double levelScale(const Task& t, const Eigen::VectorXd& y) {
  double s = 1.0 + y.norm() * (t.A.norm() + t.D.norm());
  if (t.b.size() > 0) s += t.b.norm();
  if (t.f.size() > 0) s += t.f.norm();
  return s;
}

// Levels 0..count-1 of `a` and `b` (same tasks) reach the same optimal values, and b's solution
// keeps every such level's inequalities within its slacks.
void expectSameHigherLevels(const std::vector<Task>& levels, const Solved& a, const Solved& b,
                            int count) {
  for (int p = 0; p < count; ++p) {
    SCOPED_TRACE("level " + std::to_string(p));
    const Task& t = levels[p];
    const double scale = levelScale(t, a.y) + levelScale(t, b.y);
    EXPECT_NEAR(a.diagnostics[p].eq_residual_norm, b.diagnostics[p].eq_residual_norm, 1e-9 * scale);
    EXPECT_NEAR(a.diagnostics[p].slack_norm, b.diagnostics[p].slack_norm, 1e-9 * scale);
    EXPECT_LE((a.slacks[p] - b.slacks[p]).lpNorm<Eigen::Infinity>(), 1e-9 * scale);
    if (t.D.rows() > 0) {
      const Eigen::VectorXd excess = t.D * b.y - t.f - b.slacks[p];
      EXPECT_LE(excess.maxCoeff(), 1e-9 * scale);
    }
  }
}

TEST(Hqp, SingleLevelWithoutInequalitiesIsLeastSquares) {
  Rng rng(3);
  Task t;
  t.A = rng.gaussian(4, 7);
  t.b = rng.gaussianVector(4);
  t.D.setZero(0, 7);
  t.f.setZero(0);
  HqpSolver s;
  s.setup(7, {shapeOf(t)});
  s.settings().iteration_budget = kNoBudget;
  ASSERT_EQ(s.solve(std::vector<Task>{t}), QpStatus::Solved);
  // Minimum-norm solution of an underdetermined system.
  const Eigen::VectorXd y = t.A.transpose() * (t.A * t.A.transpose()).ldlt().solve(t.b);
  EXPECT_LE((s.solution() - y).norm(), 1e-12 * (1.0 + y.norm()));
  EXPECT_LE(s.diagnostics()[0].eq_residual_norm, 1e-12);
  EXPECT_EQ(s.diagnostics()[0].rank, 4);
}

TEST(Hqp, InfeasibleInequalitiesGetTheSmallestSlacks) {
  // One variable: y <= -1 and -y <= -1 (y >= 1) cannot both hold; equal slacks of 1 at y = 0.
  Task t;
  t.A.setZero(0, 1);
  t.b.setZero(0);
  t.D.resize(2, 1);
  t.D << 1, -1;
  t.f.resize(2);
  t.f << -1, -1;
  HqpSolver s;
  s.setup(1, {shapeOf(t)});
  s.settings().iteration_budget = kNoBudget;
  ASSERT_EQ(s.solve(std::vector<Task>{t}), QpStatus::Solved);
  EXPECT_NEAR(s.solution()(0), 0.0, 1e-12);
  EXPECT_NEAR(s.diagnostics()[0].slack_norm, std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(s.diagnostics()[0].used_slack_qp);
  EXPECT_NEAR(s.levelSlacks(0)(0), 1.0, 1e-12);
  EXPECT_NEAR(s.levelSlacks(0)(1), 1.0, 1e-12);
}

TEST(Hqp, HigherLevelsAreUnaffectedByLowerLevels) {
  int compared = 0;
  for (int k = 0; k < 300; ++k) {
    Rng rng(20000 + k);
    const HierarchyOptions opt = randomOptions(rng);
    const std::vector<Task> levels = test::randomHierarchy(rng, opt);
    SCOPED_TRACE("hierarchy " + std::to_string(k));
    const Solved full = solveFresh(levels, opt.n);
    ASSERT_EQ(full.status, QpStatus::Solved);
    for (int cut = 1; cut < opt.levels; ++cut) {
      SCOPED_TRACE("cut " + std::to_string(cut));
      // Removing the levels from `cut` on.
      const std::vector<Task> removed(levels.begin(), levels.begin() + cut);
      const Solved a = solveFresh(removed, opt.n);
      ASSERT_EQ(a.status, QpStatus::Solved);
      expectSameHigherLevels(levels, full, a, cut);
      // Changing them (other rows, targets and bounds).
      HierarchyOptions other = opt;
      other.levels = opt.levels - cut;
      std::vector<Task> changed = removed;
      for (const Task& t : test::randomHierarchy(rng, other)) changed.push_back(t);
      const Solved b = solveFresh(changed, opt.n);
      ASSERT_EQ(b.status, QpStatus::Solved);
      expectSameHigherLevels(levels, full, b, cut);
      ++compared;
    }
    // Adding a level below all others.
    std::vector<Task> added = levels;
    HierarchyOptions one = opt;
    one.levels = 1;
    added.push_back(test::randomHierarchy(rng, one).front());
    const Solved c = solveFresh(added, opt.n);
    ASSERT_EQ(c.status, QpStatus::Solved);
    expectSameHigherLevels(levels, full, c, opt.levels);
  }
  EXPECT_GT(compared, 400);
}

TEST(Hqp, AgreesWithTheSequentialSolutionOverTheFullVariable) {
  int slack_levels = 0;
  for (int k = 0; k < 300; ++k) {
    Rng rng(30000 + k);
    HierarchyOptions opt = randomOptions(rng);
    opt.n = rng.integer(3, 12);
    std::vector<Task> levels = test::randomHierarchy(rng, opt);
    // A last level on the whole of y makes both solutions unique.
    Task reg;
    reg.name = "regularisation";
    reg.A = Eigen::MatrixXd::Identity(opt.n, opt.n);
    reg.b = rng.gaussianVector(opt.n);
    reg.D.setZero(0, opt.n);
    reg.f.setZero(0);
    levels.push_back(reg);
    SCOPED_TRACE("hierarchy " + std::to_string(k));
    const Solved cascade = solveFresh(levels, opt.n);
    const test::SequentialSolution oracle = test::solveSequentially(levels, opt.n);
    ASSERT_EQ(cascade.status, QpStatus::Solved);
    ASSERT_EQ(oracle.status, QpStatus::Solved);
    for (std::size_t p = 0; p < levels.size(); ++p) {
      SCOPED_TRACE("level " + std::to_string(p));
      const double scale = levelScale(levels[p], oracle.y);
      EXPECT_NEAR(cascade.diagnostics[p].eq_residual_norm, oracle.eq_residual[p], 1e-7 * scale);
      EXPECT_NEAR(cascade.diagnostics[p].slack_norm, oracle.slack_norm[p], 1e-7 * scale);
      slack_levels += cascade.diagnostics[p].used_slack_qp;
    }
    EXPECT_LE((cascade.y - oracle.y).norm(), 1e-6 * (1.0 + oracle.y.norm()));
  }
  EXPECT_GT(slack_levels, 100);  // the comparison covered the slack QPs, not only the shortcuts
}

TEST(Hqp, AgreesWithTheSequentialSolutionOnRobotShapedStacks) {
  int level1_slack = 0, lower_slack = 0;
  for (int k = 0; k < 6; ++k) {
    Rng rng(35000 + k);
    std::vector<Task> levels = test::robotShapedHierarchy(rng, k % 2 == 1);
    // Tighten some limits so that level 1 itself needs slacks in some of the stacks.
    if (k % 3 == 2) levels[0].f.segment(56, 18) -= 3.0 * Eigen::VectorXd::Ones(18);
    Task reg;
    reg.name = "regularisation";
    reg.A = 0.1 * Eigen::MatrixXd::Identity(36, 36);
    reg.b.setZero(36);
    reg.D.setZero(0, 36);
    reg.f.setZero(0);
    levels.push_back(reg);
    SCOPED_TRACE("stack " + std::to_string(k));
    const Solved cascade = solveFresh(levels, 36);
    const test::SequentialSolution oracle = test::solveSequentially(levels, 36);
    ASSERT_EQ(cascade.status, QpStatus::Solved);
    ASSERT_EQ(oracle.status, QpStatus::Solved);
    for (std::size_t p = 0; p < levels.size(); ++p) {
      SCOPED_TRACE("level " + std::to_string(p));
      const double scale = levelScale(levels[p], oracle.y);
      EXPECT_NEAR(cascade.diagnostics[p].eq_residual_norm, oracle.eq_residual[p], 1e-7 * scale);
      EXPECT_NEAR(cascade.diagnostics[p].slack_norm, oracle.slack_norm[p], 1e-7 * scale);
      (p == 0 ? level1_slack : lower_slack) += cascade.diagnostics[p].used_slack_qp;
    }
    EXPECT_LE((cascade.y - oracle.y).norm(), 1e-6 * (1.0 + oracle.y.norm()));
  }
  EXPECT_GT(level1_slack, 0);
  EXPECT_GT(lower_slack, 0);
}

TEST(Hqp, WarmAndColdStartsGiveTheSameSolution) {
  for (int k = 0; k < 80; ++k) {
    Rng rng(40000 + k);
    const bool robot = k % 4 == 0;
    const HierarchyOptions opt = randomOptions(rng);
    const std::vector<Task> levels =
        robot ? test::robotShapedHierarchy(rng, k % 8 == 0) : test::randomHierarchy(rng, opt);
    const int n = robot ? 36 : opt.n;
    // Warm: first solve a perturbed problem of the same shape, then the problem.
    std::vector<Task> perturbed = levels;
    for (Task& t : perturbed) {
      t.b += 0.2 * rng.gaussianVector(static_cast<int>(t.b.size()));
      t.f += 0.2 * rng.gaussianVector(static_cast<int>(t.f.size())).cwiseAbs();
    }
    HqpSolver warm;
    warm.setup(n, test::shapesOf(levels));
    warm.settings().iteration_budget = kNoBudget;
    ASSERT_EQ(warm.solve(perturbed), QpStatus::Solved);
    ASSERT_EQ(warm.solve(levels), QpStatus::Solved);
    HqpSolver cold;
    cold.setup(n, test::shapesOf(levels));
    cold.settings().iteration_budget = kNoBudget;
    cold.settings().warm_start = false;
    ASSERT_EQ(cold.solve(levels), QpStatus::Solved);
    SCOPED_TRACE("hierarchy " + std::to_string(k));
    EXPECT_LE((warm.solution() - cold.solution()).norm(), 1e-9 * (1.0 + cold.solution().norm()));
    // Solving the same problem again from its own active sets.
    const Eigen::VectorXd first = warm.solution();
    ASSERT_EQ(warm.solve(levels), QpStatus::Solved);
    EXPECT_LE((warm.solution() - first).norm(), 1e-10 * (1.0 + first.norm()));
  }
}

TEST(Hqp, RobotShapedStackSolvesAndAllocatesNothing) {
  Rng rng(50);
  const std::vector<Task> reachable = test::robotShapedHierarchy(rng, true);
  const std::vector<Task> unreachable = test::robotShapedHierarchy(rng, false);
  HqpSolver s;
  s.setup(36, test::shapesOf(reachable));
  s.settings().iteration_budget = kNoBudget;
  ASSERT_EQ(s.solve(reachable), QpStatus::Solved);
  ASSERT_EQ(s.solve(unreachable), QpStatus::Solved);
  const std::size_t eigen_before = test::forbiddenEigenAllocations();
  std::size_t allocations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  {
    quadarm::test::AllocationScope scope;
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(s.solve(reachable), QpStatus::Solved);
      EXPECT_EQ(s.solve(unreachable), QpStatus::Solved);
    }
    allocations = scope.allocations();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(test::forbiddenEigenAllocations(), eigen_before);
  // All reachable: zero residuals and slacks everywhere, only the bottom level needed a QP.
  ASSERT_EQ(s.solve(reachable), QpStatus::Solved);
  for (const LevelDiagnostics& dg : s.diagnostics()) {
    EXPECT_LE(dg.eq_residual_norm, 1e-9);
    EXPECT_LE(dg.slack_norm, 1e-9);
    EXPECT_FALSE(dg.used_slack_qp);
  }
  EXPECT_GT(s.diagnostics()[0].active_inequalities, 5);
}

TEST(Hqp, RandomHierarchiesAllocateNothingAfterTheFirstSolve) {
  for (int k = 0; k < 20; ++k) {
    Rng rng(60000 + k);
    const HierarchyOptions opt = randomOptions(rng);
    const std::vector<Task> levels = test::randomHierarchy(rng, opt);
    std::vector<Task> other = levels;
    for (Task& t : other) t.b *= -1.0;
    HqpSolver s;
    s.setup(opt.n, test::shapesOf(levels));
    s.settings().iteration_budget = kNoBudget;
    const std::size_t eigen_before = test::forbiddenEigenAllocations();
    Eigen::internal::set_is_malloc_allowed(false);
    std::size_t allocations = 0;
    {
      quadarm::test::AllocationScope scope;
      s.solve(levels);
      s.solve(other);
      s.solve(levels);
      allocations = scope.allocations();
    }
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(allocations, 0u);
    EXPECT_EQ(test::forbiddenEigenAllocations(), eigen_before);
  }
}

TEST(Hqp, StopsWhenNoFreedomIsLeft) {
  Rng rng(8);
  Task full;
  full.name = "all";
  full.A = rng.gaussian(5, 5);
  full.b = rng.gaussianVector(5);
  full.D.setZero(0, 5);
  full.f.setZero(0);
  Task lower;
  lower.name = "lower";
  lower.A = rng.gaussian(2, 5);
  lower.b = rng.gaussianVector(2);
  lower.D = rng.gaussian(3, 5);
  lower.f = rng.gaussianVector(3);
  const std::vector<Task> levels = {full, lower};
  HqpSolver s;
  s.setup(5, test::shapesOf(levels));
  s.settings().iteration_budget = kNoBudget;
  ASSERT_EQ(s.solve(levels), QpStatus::Solved);
  const Eigen::VectorXd y = full.A.lu().solve(full.b);
  EXPECT_LE((s.solution() - y).norm(), 1e-12 * (1.0 + y.norm()));
  EXPECT_EQ(s.diagnostics()[1].free_dims_before, 0);
  EXPECT_EQ(s.diagnostics()[1].iterations, 0);
  // Its diagnostics are evaluated at the solution all the same.
  EXPECT_NEAR(s.diagnostics()[1].eq_residual_norm, (lower.A * y - lower.b).norm(), 1e-12);
  EXPECT_NEAR(s.diagnostics()[1].slack_norm, (lower.D * y - lower.f).cwiseMax(0.0).norm(), 1e-12);
}

TEST(Hqp, ZeroRowsSwitchTasksOffWithoutChangingTheShape) {
  Rng rng(9);
  std::vector<Task> levels = test::robotShapedHierarchy(rng, true);
  HqpSolver s;
  s.setup(36, test::shapesOf(levels));
  s.settings().iteration_budget = kNoBudget;
  ASSERT_EQ(s.solve(levels), QpStatus::Solved);
  EXPECT_EQ(s.diagnostics()[1].rank, 6);
  levels[1].A.setZero();
  levels[1].b.setZero();
  ASSERT_EQ(s.solve(levels), QpStatus::Solved);
  EXPECT_EQ(s.diagnostics()[1].rank, 0);
  EXPECT_EQ(s.diagnostics()[2].free_dims_before, 24);
}

TEST(Hqp, RejectsInputThatDoesNotMatchTheShapes) {
  Rng rng(10);
  HierarchyOptions opt;
  opt.n = 6;
  opt.levels = 2;
  std::vector<Task> levels = test::randomHierarchy(rng, opt);
  HqpSolver s;
  s.setup(6, test::shapesOf(levels));
  s.settings().iteration_budget = kNoBudget;
  ASSERT_EQ(s.solve(levels), QpStatus::Solved);
  std::vector<Task> fewer(levels.begin(), levels.begin() + 1);
  EXPECT_EQ(s.solve(fewer), QpStatus::InvalidInput);
  std::vector<Task> bad = levels;
  bad[0].b.conservativeResize(bad[0].b.size() + 1);
  EXPECT_EQ(s.solve(bad), QpStatus::InvalidInput);
  bad = levels;
  bad[0].A(0, 0) = std::nan("");
  EXPECT_EQ(s.solve(bad), QpStatus::InvalidInput);
  EXPECT_EQ(s.diagnostics()[0].status, QpStatus::InvalidInput);
  EXPECT_THROW(s.setup(0, test::shapesOf(levels)), std::invalid_argument);
  EXPECT_THROW(s.setup(6, {}), std::invalid_argument);
}

}  // namespace
}  // namespace quadarm::qp
