#pragma once
// Dense convex QP solver:
//
//   min_x 1/2 x^T H x + g^T x   s.t.   A x = b,   C x <= d
//
// x: n, H: n x n symmetric positive semi-definite, g: n, A: me x n, b: me, C: mi x n, d: mi.
//
// Method: the Goldfarb-Idnani dual active-set method (DualActiveSet) on the Cholesky factor of H.
// When H is singular or too badly conditioned for a plain Cholesky factorisation, the solver
// does not perturb the problem: it runs proximal-point rounds
//
//   x_{k+1} = argmin 1/2 x^T H x + g^T x + eps/2 |x - x_k|^2   s.t. the same constraints,
//
// each a strictly convex QP warm-started from the previous round's active set and sharing one
// factorisation of H + eps I, with x_0 = 0 and eps = regularisation * max(max_i H_ii, 1). Every
// round satisfies the constraints and complementarity exactly; the stationarity residual of the
// original problem is eps |x_{k+1} - x_k|, and the rounds stop once it is below
// stationarity_tolerance relative to the size of the terms in H x + g. So the returned point solves
// the unperturbed QP, and its multipliers are those of the unperturbed KKT system, to that
// tolerance.
//
// Memory: setup() reserves everything for n <= max_vars, me <= max_eq, mi <= max_ineq; solve()
// allocates nothing (arguments must be plain column-major matrices or blocks of them, so that the
// Eigen::Ref arguments bind without copies).
#include <span>

#include <Eigen/Core>

#include "quadarm/qp/dual_active_set.h"
#include "quadarm/qp/qp_status.h"

namespace quadarm::qp {

// Optional scales of the inequality rows for the tolerances (DualActiveSet::solve): norms (mi)
// replaces |C_i| and bounds (mi) replaces |d_i|. For a QP that is a reduction of a larger one,
// whose C and d are small differences of large terms (the HQP's slack QPs).
struct QpRowScales {
  Eigen::Ref<const Eigen::VectorXd> norms;
  Eigen::Ref<const Eigen::VectorXd> bounds;
};

struct QpSettings {
  int max_iterations = 1000;  // active-set changes per solve, summed over proximal rounds
  int max_proximal_rounds = 200;
  double feasibility_tolerance = 1e-11;  // see DualActiveSetSettings
  double dependence_tolerance = 1e-11;   // see DualActiveSetSettings
  // H is treated as positive definite when its Cholesky factor L has
  // min_i L_ii^2 >= definiteness_ratio * max_i L_ii^2 (a cheap lower bound on the conditioning).
  double definiteness_ratio = 1e-12;
  double regularisation = 1e-6;           // eps of the proximal rounds, relative to max_i H_ii
  double stationarity_tolerance = 1e-13;  // |H x + g + A^T mu + C^T lambda|, relative
};

class DenseQpSolver {
 public:
  // Reserves all memory (O(max_vars^2 + max_eq + max_ineq) doubles).
  void setup(int max_vars, int max_eq, int max_ineq);

  // Solves from scratch. Allocates nothing.
  QpStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                 const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& b,
                 const Eigen::Ref<const Eigen::MatrixXd>& C,
                 const Eigen::Ref<const Eigen::VectorXd>& d);
  // Solves starting from a guess of the active inequality rows (indices into C), e.g. the
  // previous solve's activeSet(). Wrong guesses cost iterations, never correctness. The span may
  // point into this solver (it is copied first). Allocates nothing.
  QpStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                 const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& b,
                 const Eigen::Ref<const Eigen::MatrixXd>& C,
                 const Eigen::Ref<const Eigen::VectorXd>& d, std::span<const int> initial_active);
  // The same with explicit row scales (see QpRowScales). Allocates nothing.
  QpStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                 const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& b,
                 const Eigen::Ref<const Eigen::MatrixXd>& C,
                 const Eigen::Ref<const Eigen::VectorXd>& d, std::span<const int> initial_active,
                 const QpRowScales& scales);

  QpStatus status() const { return status_; }
  // Solution (n) and multipliers, sign convention H x + g + A^T mu + C^T lambda = 0, lambda >= 0.
  // Valid when status() == Solved.
  Eigen::Ref<const Eigen::VectorXd> x() const { return x_.head(n_); }
  Eigen::Ref<const Eigen::VectorXd> eqMultipliers() const { return core_.eqMultipliers(); }
  Eigen::Ref<const Eigen::VectorXd> ineqMultipliers() const { return core_.ineqMultipliers(); }
  // Indices of the active inequality rows at the solution, or where the iteration cap stopped
  // the solve (MaxIterations) or the rows proved infeasible: pass to solve() to warm start.
  std::span<const int> activeSet() const { return core_.activeSet(); }
  int iterations() const { return iterations_; }           // active-set changes, all rounds
  int proximalRounds() const { return proximal_rounds_; }  // 0 when H was factorised as is
  double regularisationUsed() const { return eps_; }       // eps of the rounds, 0 if none

  QpSettings& settings() { return settings_; }
  const QpSettings& settings() const { return settings_; }

 private:
  QpSettings settings_;
  DualActiveSet core_;
  QpStatus status_ = QpStatus::InvalidInput;
  QpStatus solveImpl(const Eigen::Ref<const Eigen::MatrixXd>& H,
                     const Eigen::Ref<const Eigen::VectorXd>& g,
                     const Eigen::Ref<const Eigen::MatrixXd>& A,
                     const Eigen::Ref<const Eigen::VectorXd>& b,
                     const Eigen::Ref<const Eigen::MatrixXd>& C,
                     const Eigen::Ref<const Eigen::VectorXd>& d,
                     std::span<const int> initial_active, const QpRowScales* scales);

  int n_ = 0;
  int iterations_ = 0;
  int proximal_rounds_ = 0;
  double eps_ = 0.0;
  bool is_setup_ = false;

  Eigen::MatrixXd L_;  // max_vars^2: Cholesky factor of H (+ eps I), in place
  Eigen::MatrixXd J_;  // max_vars^2: L^-T
  int max_eq_ = 0, max_ineq_ = 0;
  Eigen::VectorXd c_norms_;      // max_ineq
  Eigen::VectorXd bound_scale_;  // max_ineq
  Eigen::VectorXd x_;            // max_vars
  Eigen::VectorXd center_;       // max_vars, proximal centre x_k
  Eigen::VectorXd g_eff_;        // max_vars
  Eigen::VectorXd y_unc_;        // max_vars
  Eigen::VectorXd tmp_;          // max_vars
  Eigen::VectorXi warm_;         // max_ineq
};

}  // namespace quadarm::qp
