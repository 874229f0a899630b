#pragma once
// Strict-priority hierarchical QP with inequalities at every level: the null-space cascade with
// slacks of shared/METHOD.md, docs/hqp.md gives the details.
//
// Levels p = 1..N, each a Task {A_p, b_p, D_p, f_p} over y (n entries). With y_0 = 0, Z_0 = I:
//
//   level p:  min_{z,w} |A_p (y_{p-1} + Z z) - b_p|^2 + |w|^2
//             s.t. D_p (y_{p-1} + Z z) - f_p <= w,  w >= 0,
//                  D_j (y_{p-1} + Z z) <= f_j for every higher level j (f_j folded, see below)
//   y_p = y_{p-1} + Z z*,  Z_p = Z N(A_p Z)   (N: pivoted-QR null-space basis),
//   f_p <- max(f_p, D_p y_p) (the optimal slack folded into the bound, kept hard below).
//
// Each level is solved exactly (no weights, no 1e-3 tolerances; the slack QPs alone carry a 1e-10
// Tikhonov term, see HqpSettings::slack_regularisation). The slack problem's optimum has
// zero slack and the least-squares equality residual whenever the level's "hard" problem (its
// inequalities hard, its equalities at their least-squares optimum within Z) is feasible, and then
// any feasible point will do. So the solver first takes the least-squares steps of all levels
// (they depend on the bases Z only, not on which feasible point a level picks) and solves a single
// projection QP (identity Hessian, dual active-set method) at the last level with freedom: if it is
// feasible, every level's hard problem is, and its point is the answer. Otherwise it finds the
// first level whose hard problem is infeasible (hard QPs from the top down), solves that level's
// slack QP (DenseQpSolver over [z; w_S], with slack variables only for the set S of the level's
// rows that need one, grown until no other row is violated), folds its slacks, and repeats from
// the next level. The returned point is the one of the lowest level's optimal set closest to where
// the least-squares steps lead (docs/hqp.md).
//
// The work of one solve() is bounded by HqpSettings::iteration_budget active-set iterations, a
// deterministic budget (not a clock): when it runs out, solve() returns BudgetExhausted, the level
// being solved and every level below it report BudgetExhausted, and solution() is the last point
// optimal for the levels above that level (finite; y = 0 when it was the first level).
// Levels without freedom left (Z has no columns) are not solved; their diagnostics are evaluated.
//
// The shape of every level is fixed at setup(); after it, solve() allocates nothing.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "quadarm/qp/dense_qp.h"
#include "quadarm/qp/dual_active_set.h"
#include "quadarm/qp/null_space_cascade.h"
#include "quadarm/qp/qp_status.h"
#include "quadarm/qp/task.h"

namespace quadarm::qp {

// Overall status of an HQP solve: Solved only if every level is Solved; otherwise the first
// non-Solved level status (InvalidInput for shape or value errors in the input).
using HqpStatus = QpStatus;

struct HqpSettings {
  // Start each level from the previous solve(): its active sets, its slack rows, and where the
  // infeasible levels were. Changes the work, and the answer only by round-off.
  bool warm_start = true;
  // Rank threshold of the null-space QR, relative to the largest row norm of the level's A.
  double rank_threshold = 1e-10;
  // The slack QPs (only where a level's hard problem is infeasible) add delta |z|^2 to the level's
  // objective, delta = this times the largest curvature of the objective (>= 2, that of |w|^2):
  // it changes the optimal values by about delta |z|^2, and bounds the solution where the
  // objective is flat along some direction.
  double slack_regularisation = 1e-10;
  // Active-set iterations of all the QPs of one solve() together (hard, locating and slack QPs,
  // proximal rounds included; qp.max_iterations still caps each QP). Counted, not timed, so a
  // run is reproducible. When it runs out, solve() returns BudgetExhausted (see the class
  // comment). 150: the warm loops around the robot's recorded infeasible ticks need 4-12 a tick;
  // the reach-ground tick cold needs 264, exhausts it and solves on the next tick; 150 bound
  // the slowest of those ticks to about 0.45 ms on the development machine (docs/hqp.md).
  int iteration_budget = 150;
  QpSettings qp;  // tolerances and caps of every level's QP
};

struct LevelDiagnostics {
  QpStatus status = QpStatus::Solved;
  double eq_residual_norm = 0.0;  // |A y - b| at the returned solution y
  double slack_norm = 0.0;        // |max(0, D y - f)| at the returned solution y (original f)
  int free_dims_before = 0;       // columns of Z entering the level
  int rank = 0;                   // rank of A Z: dimensions this level fixed
  int active_inequalities = 0;    // own rows at their (folded) bound at the returned solution
  // Budget units spent on this level: its active-set changes, and one per QP factorised (a hard
  // QP, a slack round, a proximal round after the first) even when it takes no step.
  int iterations = 0;
  int slack_rows = 0;          // rows given a slack variable in the slack QP (0 if none)
  double solve_time_us = 0.0;  // wall time spent on this level (factorisation, steps, QPs)
  bool used_slack_qp = false;  // the hard problem was infeasible; the slack QP was solved
};

class HqpSolver {
 public:
  // num_vars: n. shapes: the rows of A and D of each level (N >= 1 levels). Reserves all memory:
  // O(n^2 sum(m_p) / 2 + n sum(l_p) + (n + max l_p)^2) doubles (the first term: one QR object
  // per level and possible rank above, so that rank changes never reallocate; about 0.5 MB for
  // the robot's stacks). Resets the warm starts.
  void setup(int num_vars, const std::vector<LevelShape>& shapes);

  // levels: N tasks with exactly the setup() shapes and n columns. Allocates nothing.
  HqpStatus solve(std::span<const Task> levels);

  HqpStatus status() const { return status_; }
  // y (n); meaningful unless status() == InvalidInput.
  const Eigen::VectorXd& solution() const { return y_; }
  // One entry per level (size N, fixed at setup()).
  const std::vector<LevelDiagnostics>& diagnostics() const { return diagnostics_; }
  // The optimal slacks w*_p (l_p) of a level, measured at that level's own solution y_p (for a
  // level left without freedom: max(0, D y - f) at the solution).
  Eigen::Ref<const Eigen::VectorXd> levelSlacks(int level) const;

  // Forgets the active sets of the previous solve (the next solve starts cold).
  void resetWarmStart();

  HqpSettings& settings() { return settings_; }
  const HqpSettings& settings() const { return settings_; }
  int numVars() const { return n_; }
  const std::vector<LevelShape>& shapes() const { return shapes_; }

 private:
  bool validate(std::span<const Task> levels) const;
  // Z_p (the freedom entering level p, n x nz_p), formed in basis_.
  Eigen::Ref<const Eigen::MatrixXd> formBasis(int p);
  int rowsThrough(int p) const { return ineq_offset_[p] + shapes_[p].ineq_rows; }
  // Is level p's problem with every inequality hard feasible? Projects `from` (a point of level p's
  // least-squares set) onto the rows of levels 0..p within from + range(Z_{p+1}); result in y_qp_.
  QpStatus solveHardQp(int p, const Eigen::Ref<const Eigen::VectorXd>& from);
  // Level p's slack QP over [z; w_S] from the point `base` (optimal for levels < p): slack
  // variables only for the rows in S (from the warm start, then every row found violated), grown
  // until no other row of the level is violated. Result in y_qp_.
  QpStatus solveSlackQp(int p, const Task& task, const Eigen::Ref<const Eigen::VectorXd>& base);
  // Builds the slack QP of the current slack set from the reduced rows (sq_cz_, sq_dz_) and the
  // reduced objective (sq_hz_, sq_gz_) and solves it from the compact warm start sq_warm_.
  QpStatus solveSlackRound(int p, int nz);
  // The per-QP iteration cap left by the budget, and the book-keeping after a QP of level p: it
  // costs `units` of the budget (its steps, and at least one for its factorisation and warm
  // start), and a QP stopped by a cap that was the budget's reports BudgetExhausted rather than
  // MaxIterations.
  int iterationCap() const;
  QpStatus spend(int p, QpStatus status, int units, bool capped_by_budget);
  // The least-squares point of level p: y_base_ + Q coords_ (steps of the levels up to p).
  void chainPoint(int p, Eigen::Ref<Eigen::VectorXd> y);
  // f <- max(f, D y) for the rows of levels 0..p; the excess on level p's rows is its w*.
  void foldBounds(int p, const Eigen::Ref<const Eigen::VectorXd>& y);
  void storeActiveSet(std::span<const int> active, std::vector<int>& out);

  HqpSettings settings_;
  int n_ = 0;
  int total_ineq_ = 0;
  std::vector<LevelShape> shapes_;
  std::vector<int> ineq_offset_;  // first stacked inequality row of each level
  HqpStatus status_ = QpStatus::InvalidInput;

  NullSpaceCascade cascade_;  // null-space bases and least-squares steps
  DualActiveSet projection_;  // the hard (projection) problems
  DenseQpSolver slack_qp_;    // the slack problems

  Eigen::MatrixXd basis_;    // n x n: Z_p of the QP being solved
  Eigen::MatrixXd d_all_;    // sum(l_p) x n: all D_p stacked
  Eigen::VectorXd f_fold_;   // sum(l_p): bounds, folded with the slacks of the solved levels
  Eigen::VectorXd d_norms_;  // sum(l_p): row norms of the stacked D
  Eigen::VectorXd f_scale_;  // sum(l_p): |f|, for the tolerances
  Eigen::VectorXd dy_rows_;  // sum(l_p): D y
  int known_rows_ = 0;  // dy_rows_ holds D y for the first known_rows_ rows at the current point
  Eigen::VectorXd w_star_;  // sum(l_p): optimal slacks, at each level's own solution
  Eigen::VectorXd coords_;  // n: least-squares steps since y_base_, in Q-coordinates
  Eigen::VectorXd y_, y_base_, y_ls_, y_qp_, residual_, ay_;
  Eigen::MatrixXd empty_a_;  // 0 x n
  Eigen::VectorXd empty_b_;  // 0

  int budget_left_ = 0;  // iterations left of settings_.iteration_budget in this solve()

  // Slack QP data, sized for the largest level: nx = n + max l_p variables.
  Eigen::MatrixXd sq_h_, sq_c_, sq_a_, sq_m_;
  Eigen::VectorXd sq_g_, sq_d_, sq_b_, sq_scale_, sq_norms_;
  // The level's rows in z (all of them, sum(l_p) x n: D Z, bounds f - D base, tolerance scales)
  // and its objective in z (H_z n x n, g_z n): the compact QP of each round is gathered from them.
  Eigen::MatrixXd sq_cz_, sq_hz_;
  Eigen::VectorXd sq_dz_, sq_scale_all_, sq_gz_, sq_viol_;
  std::vector<int> slack_rows_;  // S: own rows (0..l-1) with a slack variable, in entry order
  Eigen::VectorXi slack_pos_;    // max l_p: position of an own row in S, or -1
  std::vector<int> sq_warm_;     // the warm start of a round, in the compact QP's row indices

  std::vector<std::vector<int>> warm_projection_;  // per level, capacity reserved
  // Per level, the active rows of its last slack QP as stacked row indices (own rows among them
  // are the ones that had a slack variable and needed it: the next S starts from them).
  std::vector<std::vector<int>> warm_slack_;
  // Per level, 1 where the slack QP was solved: in the previous solve (the hint of where the
  // infeasible levels are) and in this one.
  std::vector<char> slack_last_, slack_now_;
  std::vector<LevelDiagnostics> diagnostics_;
};

}  // namespace quadarm::qp
