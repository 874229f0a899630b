// Real control ticks of the robot on which the HQP once went wrong, replayed from the problem
// files `quadarm run --dump-hqp` wrote (tests/qp/data/). Level 1 is the dynamics and contact
// equalities, level 2 the friction, torque and joint-limit inequalities alone. The oracle for
// level 2 is independent of the cascade: one dense QP over [y; w] with level 1 as hard equalities,
//   min |w|^2 + eps |y|^2  s.t.  A_1 y = b_1,  D_2 y - f_2 <= w,  w >= 0,
// whose optimal |w| is the smallest slack any y meeting level 1 can have.
//  - reach_far_wrist_singularity.hqp: manip_reach_far at t = 7.55 s, the wrist racing through
//    its singularity; level 2 is feasible (min slack ~0) but was reported Solved with slack 598.
//  - reach_ground_limits_maxiter.hqp: manip_reach_ground at t = 1.73 s; level 2 needs a slack of
//    about 1.28 and hit MaxIterations.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "quadarm/qp/dense_qp.h"
#include "quadarm/qp/hqp.h"
#include "quadarm/qp/hqp_problem_file.h"

namespace quadarm::qp {
namespace {

const std::string kData = std::string(QUADARM_QP_TEST_DATA_DIR);

// The smallest |w| of level 2 over the y that satisfy level 1 exactly.
double minimalLevel2Slack(const HqpProblem& p) {
  const Task& l1 = p.levels[0];
  const Task& l2 = p.levels[1];
  const int n = p.num_vars;
  const int l = static_cast<int>(l2.D.rows());
  const int nx = n + l;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nx, nx);
  H.diagonal().head(n).setConstant(1e-10);
  H.diagonal().tail(l).setConstant(1.0);
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(nx);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(l1.A.rows(), nx);
  A.leftCols(n) = l1.A;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2 * l, nx);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(2 * l);
  C.topLeftCorner(l, n) = l2.D;
  C.topRightCorner(l, l) = -Eigen::MatrixXd::Identity(l, l);
  d.head(l) = l2.f;
  C.bottomRightCorner(l, l) = -Eigen::MatrixXd::Identity(l, l);
  DenseQpSolver solver;
  solver.setup(nx, static_cast<int>(A.rows()), 2 * l);
  EXPECT_EQ(solver.solve(H, g, A, l1.b, C, d), QpStatus::Solved);
  return solver.x().tail(l).norm();
}

void expectLevel2AtItsMinimalSlack(const std::string& file) {
  const HqpProblem p = readHqpProblemFile(kData + "/" + file);
  ASSERT_GE(p.levels.size(), 2u);
  const double oracle = minimalLevel2Slack(p);
  std::vector<LevelShape> shapes;
  for (const Task& t : p.levels) shapes.push_back(shapeOf(t));
  HqpSolver hqp;
  hqp.setup(p.num_vars, shapes);
  // Cold, these ticks need more than the default budget (hqp_budget_test.cpp): this test is
  // about the answer, so it lifts the budget.
  hqp.settings().iteration_budget = std::numeric_limits<int>::max();
  ASSERT_EQ(hqp.solve(p.levels), QpStatus::Solved) << file;
  const Eigen::VectorXd& y = hqp.solution();
  EXPECT_LT((p.levels[0].A * y - p.levels[0].b).norm(), 1e-8) << file;
  const double slack = (p.levels[1].D * y - p.levels[1].f).cwiseMax(0.0).norm();
  EXPECT_LE(slack, oracle + 1e-6 * (1.0 + oracle))
      << file << ": level 2 slack " << slack << ", the smallest possible is " << oracle;
}

TEST(HqpRobotRegression, WristSingularityTickMeetsTheFeasibleLimits) {
  expectLevel2AtItsMinimalSlack("reach_far_wrist_singularity.hqp");
}

TEST(HqpRobotRegression, ReachGroundTickFindsTheSmallestSlack) {
  expectLevel2AtItsMinimalSlack("reach_ground_limits_maxiter.hqp");
}

}  // namespace
}  // namespace quadarm::qp
