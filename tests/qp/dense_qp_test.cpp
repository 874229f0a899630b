// DenseQpSolver against the KKT conditions (an oracle independent of the method), on random
// feasible problems with every degeneracy the HQP produces, on infeasible ones, and for warm
// starts, allocations and input checks.
#include "quadarm/qp/dense_qp.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "eigen_checks.h"
#include "kkt.h"
#include "random_problems.h"

namespace quadarm::qp {
namespace {

using test::Hessian;
using test::QpOptions;
using test::QpProblem;
using test::Rng;

constexpr double kKktTol = 1e-8;

QpOptions randomOptions(Rng& rng, int index) {
  QpOptions o;
  o.n = rng.integer(5, 60);
  const Hessian kinds[] = {Hessian::Definite, Hessian::Definite, Hessian::Singular,
                           Hessian::Singular, Hessian::Zero,     Hessian::IllConditioned};
  o.hessian = kinds[index % 6];
  o.rank_deficient_eq = rng.chance(0.25);
  o.me = rng.integer(0, o.rank_deficient_eq ? o.n : o.n / 2);
  o.mi = rng.integer(0, 2 * o.n);
  o.duplicate_rows = rng.chance(0.3);
  o.dependent_rows = rng.chance(0.3);
  o.active_fraction = rng.uniform(0.0, 0.6);
  o.weak_fraction = rng.uniform(0.0, 0.5);
  return o;
}

QpStatus solve(DenseQpSolver& s, const QpProblem& q) {
  return s.solve(q.H, q.g, q.A, q.b, q.C, q.d);
}

TEST(DenseQp, SolvesASmallProblemExactly) {
  // min 1/2 |x|^2 - x0 - x1  s.t.  x0 = x1,  x0 + x1 <= 1  ->  x = (0.5, 0.5), lambda = 0.5.
  DenseQpSolver s;
  s.setup(2, 1, 1);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd A(1, 2), C(1, 2);
  Eigen::VectorXd g(2), b(1), d(1);
  g << -1, -1;
  A << 1, -1;
  b << 0;
  C << 1, 1;
  d << 1;
  ASSERT_EQ(s.solve(H, g, A, b, C, d), QpStatus::Solved);
  EXPECT_NEAR(s.x()(0), 0.5, 1e-15);
  EXPECT_NEAR(s.x()(1), 0.5, 1e-15);
  EXPECT_NEAR(s.ineqMultipliers()(0), 0.5, 1e-15);
  EXPECT_NEAR(s.eqMultipliers()(0), 0.0, 1e-15);
  ASSERT_EQ(s.activeSet().size(), 1u);
  EXPECT_EQ(s.activeSet()[0], 0);
}

TEST(DenseQp, KktHoldOnRandomFeasibleProblemsWithDegeneracies) {
  DenseQpSolver s;
  s.setup(60, 60, 120);
  int proximal = 0;
  for (int k = 0; k < 1200; ++k) {
    Rng rng(1000 + k);
    const QpOptions opt = randomOptions(rng, k);
    const QpProblem q = test::randomFeasibleQp(rng, opt);
    SCOPED_TRACE("problem " + std::to_string(k) + ": n " + std::to_string(opt.n) + " me " +
                 std::to_string(opt.me) + " mi " + std::to_string(opt.mi) + " hessian " +
                 std::to_string(static_cast<int>(opt.hessian)));
    ASSERT_EQ(solve(s, q), QpStatus::Solved);
    const Eigen::VectorXd x = s.x();
    const test::KktResiduals r = test::kktResiduals(q, x, s.eqMultipliers(), s.ineqMultipliers());
    EXPECT_LE(r.stationarity, kKktTol);
    EXPECT_LE(r.primal_eq, kKktTol);
    EXPECT_LE(r.primal_ineq, kKktTol);
    EXPECT_LE(r.dual, kKktTol);
    EXPECT_LE(r.complementarity, kKktTol);
    // The known optimum has the same objective value.
    const double f_ref = test::objective(q, q.x_ref);
    const double scale = 1.0 + std::abs(f_ref) + std::abs(q.g.dot(q.x_ref));
    EXPECT_NEAR(test::objective(q, x), f_ref, 1e-8 * scale);
    proximal += s.proximalRounds() > 0;
  }
  // The singular, zero and ill-conditioned Hessians went through the proximal rounds.
  EXPECT_GT(proximal, 300);
}

TEST(DenseQp, InfeasibleProblemsAreReportedAsInfeasible) {
  DenseQpSolver s;
  s.setup(40, 20, 100);
  const Hessian kinds[] = {Hessian::Definite, Hessian::Singular, Hessian::Zero};
  for (int k = 0; k < 300; ++k) {
    Rng rng(5000 + k);
    const QpProblem q = test::randomInfeasibleQp(rng, rng.integer(3, 30), k % 4, kinds[k % 3]);
    SCOPED_TRACE("problem " + std::to_string(k));
    EXPECT_EQ(solve(s, q), QpStatus::Infeasible);
  }
}

TEST(DenseQp, WarmAndColdStartsGiveTheSameSolution) {
  DenseQpSolver cold, warm;
  cold.setup(40, 20, 80);
  warm.setup(40, 20, 80);
  for (int k = 0; k < 300; ++k) {
    Rng rng(9000 + k);
    QpOptions opt = randomOptions(rng, k);
    opt.n = std::min(opt.n, 40);
    opt.me = std::min(opt.me, 20);
    opt.mi = std::min(opt.mi, 80);
    const QpProblem q = test::randomFeasibleQp(rng, opt);
    SCOPED_TRACE("problem " + std::to_string(k));
    ASSERT_EQ(solve(cold, q), QpStatus::Solved);
    // Warm start from the active set of a perturbed problem, and from a list with junk in it.
    // (g moves within range(H) and the bounds loosen: still bounded and feasible.)
    QpProblem perturbed = q;
    perturbed.g += q.H * (0.3 * rng.gaussianVector(opt.n));
    perturbed.d += 0.3 * rng.gaussianVector(opt.mi).cwiseAbs();
    ASSERT_EQ(solve(warm, perturbed), QpStatus::Solved);
    std::vector<int> guess(warm.activeSet().begin(), warm.activeSet().end());
    guess.push_back(-3);
    guess.push_back(opt.mi + 7);
    if (!guess.empty()) guess.push_back(guess.front());
    ASSERT_EQ(warm.solve(q.H, q.g, q.A, q.b, q.C, q.d, guess), QpStatus::Solved);
    const double scale = 1.0 + cold.x().norm();
    if (opt.hessian == Hessian::Definite) {
      // Unique optimum.
      EXPECT_LE((warm.x() - cold.x()).norm(), 1e-9 * scale);
    } else {
      // The proximal rounds start from x = 0 either way; the optimal value is unique.
      EXPECT_LE((warm.x() - cold.x()).norm(), 1e-6 * scale);
      const double f = test::objective(q, cold.x());
      EXPECT_NEAR(test::objective(q, warm.x()), f, 1e-9 * (1.0 + std::abs(f)));
    }
    // Warm from its own active set: the solution is found at once (a weakly active row whose
    // multiplier came out as -0 may be dropped and re-added: at most two steps).
    if (opt.hessian == Hessian::Definite) {
      std::vector<int> own(cold.activeSet().begin(), cold.activeSet().end());
      ASSERT_EQ(warm.solve(q.H, q.g, q.A, q.b, q.C, q.d, own), QpStatus::Solved);
      EXPECT_LE(warm.iterations(), 2);
      EXPECT_LE((warm.x() - cold.x()).norm(), 1e-9 * scale);
    }
  }
}

TEST(DenseQp, SolvesAllocateNothingAfterSetup) {
  DenseQpSolver s;
  s.setup(40, 20, 80);
  std::vector<QpProblem> problems;
  for (int k = 0; k < 40; ++k) {
    Rng rng(12000 + k);
    QpOptions opt = randomOptions(rng, k);
    opt.n = std::min(opt.n, 40);
    opt.me = std::min(opt.me, 20);
    opt.mi = std::min(opt.mi, 80);
    problems.push_back(test::randomFeasibleQp(rng, opt));
  }
  Rng infeasible_rng(7);
  problems.push_back(test::randomInfeasibleQp(infeasible_rng, 10, 3, Hessian::Singular));
  std::vector<int> warm;
  warm.reserve(80);
  const std::size_t eigen_before = test::forbiddenEigenAllocations();
  std::size_t allocations = 0;
  for (const QpProblem& q : problems) {
    Eigen::internal::set_is_malloc_allowed(false);
    {
      quadarm::test::AllocationScope scope;
      solve(s, q);
      s.solve(q.H, q.g, q.A, q.b, q.C, q.d, s.activeSet());
      allocations += scope.allocations();
    }
    Eigen::internal::set_is_malloc_allowed(true);
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(test::forbiddenEigenAllocations(), eigen_before);
}

TEST(DenseQp, RejectsInvalidInput) {
  DenseQpSolver s;
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd g = Eigen::VectorXd::Ones(3);
  const Eigen::MatrixXd A(0, 3), C = Eigen::MatrixXd::Ones(1, 3);
  const Eigen::VectorXd b(0), d = Eigen::VectorXd::Ones(1);
  EXPECT_EQ(s.solve(H, g, A, b, C, d), QpStatus::InvalidInput);  // no setup
  s.setup(3, 1, 1);
  EXPECT_EQ(s.solve(H, g, A, b, C, d), QpStatus::Solved);
  EXPECT_EQ(s.solve(H, Eigen::VectorXd::Ones(2), A, b, C, d), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(H, g, A, b, Eigen::MatrixXd::Ones(2, 3), Eigen::VectorXd::Ones(2)),
            QpStatus::InvalidInput);  // more rows than reserved
  Eigen::VectorXd bad = g;
  bad(1) = std::nan("");
  EXPECT_EQ(s.solve(H, bad, A, b, C, d), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(-H, g, A, b, C, d), QpStatus::InvalidInput);  // indefinite
  EXPECT_EQ(s.status(), QpStatus::InvalidInput);
  EXPECT_STREQ(toString(QpStatus::InvalidInput), "InvalidInput");
  EXPECT_STREQ(toString(QpStatus::Solved), "Solved");
  EXPECT_STREQ(toString(QpStatus::Infeasible), "Infeasible");
  EXPECT_STREQ(toString(QpStatus::MaxIterations), "MaxIterations");
  EXPECT_STREQ(toString(QpStatus::BudgetExhausted), "BudgetExhausted");
}

TEST(DenseQp, StopsAtTheIterationCap) {
  Rng rng(77);
  QpOptions opt;
  opt.n = 30;
  opt.me = 0;
  opt.mi = 60;
  opt.active_fraction = 0.5;
  opt.weak_fraction = 0.0;
  const QpProblem q = test::randomFeasibleQp(rng, opt);
  DenseQpSolver s;
  s.setup(30, 0, 60);
  s.settings().max_iterations = 2;
  EXPECT_EQ(solve(s, q), QpStatus::MaxIterations);
  s.settings().max_iterations = 1000;
  EXPECT_EQ(solve(s, q), QpStatus::Solved);
  EXPECT_GT(s.iterations(), 2);
}

}  // namespace
}  // namespace quadarm::qp
