#pragma once
// Random test problems with known properties, for the qp tests.
#include <random>
#include <vector>

#include <Eigen/Core>

#include "quadarm/qp/task.h"

namespace quadarm::qp::test {

class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double normal() { return normal_(gen_); }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen_);
  }
  int integer(int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(gen_);
  }  // [lo, hi]
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  Eigen::MatrixXd gaussian(int rows, int cols);
  Eigen::VectorXd gaussianVector(int size) { return gaussian(size, 1); }

 private:
  std::mt19937 gen_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// min 1/2 x'Hx + g'x s.t. A x = b, C x <= d.
struct QpProblem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::MatrixXd C;
  Eigen::VectorXd d;
  Eigen::VectorXd x_ref;  // a known optimal point (feasible problems)
};

enum class Hessian { Definite, Singular, Zero, IllConditioned };

struct QpOptions {
  int n = 10;
  int me = 3;
  int mi = 15;
  Hessian hessian = Hessian::Definite;
  bool duplicate_rows = false;     // copies of some rows of A and C (with consistent bounds)
  bool dependent_rows = false;     // rows that are combinations of others
  bool rank_deficient_eq = false;  // A of rank < me (consistent right-hand side)
  double active_fraction = 0.3;    // rows of C active at x_ref
  double weak_fraction = 0.3;      // of those, with zero multiplier
};

// A feasible QP whose optimum x_ref is known by construction: x_ref, an active set and
// multipliers are drawn first and g is set so that the KKT conditions hold at x_ref.
QpProblem randomFeasibleQp(Rng& rng, const QpOptions& opt);

// A QP with no feasible point (a Farkas certificate is built in); kind selects the conflict:
// 0 two opposite inequalities, 1 inconsistent equalities, 2 equality against inequality,
// 3 a random infeasible polytope.
QpProblem randomInfeasibleQp(Rng& rng, int n, int kind, Hessian hessian);

struct HierarchyOptions {
  int n = 10;
  int levels = 3;
  int max_eq = 4;
  int max_ineq = 6;
  double infeasible_task = 0.5;  // chance that a level's targets are not all reachable
  bool degenerate = true;        // duplicated and dependent rows, zero rows
};

// Random levels over n variables; level 0's inequalities hold at a drawn point, lower levels'
// targets and bounds are random, so that their hard problems are often infeasible.
std::vector<Task> randomHierarchy(Rng& rng, const HierarchyOptions& opt);

// The shape of the robot's loco-manipulation stack (36 variables: 24 accelerations, 12 contact
// forces): level 1 dynamics (6) and two stance feet (6) with friction pyramids (20, swing feet
// pinned to zero force), torque limits (36) and joint limits (36); then swing feet (6), base
// orientation (3), centroidal momentum (6). Random matrices of the real ranks; a point y* meets
// every row (some limits exactly), so every level's hard problem is feasible unless
// reachable = false, which moves the lower levels' targets away.
std::vector<Task> robotShapedHierarchy(Rng& rng, bool reachable);

std::vector<LevelShape> shapesOf(const std::vector<Task>& levels);

}  // namespace quadarm::qp::test
