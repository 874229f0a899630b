#pragma once
// The Goldfarb-Idnani dual active-set method (Goldfarb & Idnani 1983) for a strictly convex QP,
// written over a factor J of the inverse Hessian so that one implementation serves both the
// general dense solver (J = L^-T from H = L L^T) and the HQP's projection problems (J = an
// orthonormal null-space basis Z, Hessian identity on range(Z)).
//
// The QP is posed in a "lift" space of dimension nl (for the HQP: the full decision vector y):
//
//   min_x 1/2 x^T x             with y = y_unc + J x,  J: nl x q, so the Hessian of the original
//   s.t.  A y = b  (me rows)    problem in its own coordinates is (J J^T)^-1 on range(J), and
//         C y <= d (mi rows)    y_unc is its unconstrained minimiser.
//
// Constraints are passed as A: me x nl, C: mi x nl (column-major: C y is one fast product; the row
// of a constraint entering the active set is gathered once). Equality rows that are linearly
// dependent on earlier ones (in the metric of J) are skipped and reported Infeasible only if their
// residual is not zero at the end.
//
// Everything is sized in setup(); solve() allocates nothing.
#include <span>

#include <Eigen/Core>

#include "quadarm/qp/qp_status.h"

namespace quadarm::qp {

struct DualActiveSetSettings {
  int max_iterations = 1000;  // add and drop steps per solve
  // A row is violated when C_i y - d_i > tol * (s_i + n_i |y|), with n_i = |C_i| and s_i = |d_i|
  // for a plain QP (the caller may pass larger scales for reduced problems): relative to the size
  // of the terms, so that round-off in C_i y is never taken for a violation.
  double feasibility_tolerance = 1e-11;
  // A row is dependent on the active set when the part of J^T c outside the active span is below
  // tol * max(|J^T c|, lift_scale |c|).
  double dependence_tolerance = 1e-11;
};

class DualActiveSet {
 public:
  // Reserves all memory: nl <= max_lift, q <= max_free, me <= max_eq, mi <= max_ineq.
  void setup(int max_lift, int max_free, int max_eq, int max_ineq);

  // J (nl x q) is copied. c_norms (mi): the 2-norms of the rows of C (or of the rows C was
  // reduced from), bound_scale (mi): |d_i| (or the size of the terms d was computed from); both
  // enter the tolerances only.
  // lift_scale: 0 for a plain QP (dependence measured in the metric of J); 1 when J has
  // orthonormal columns of a larger space and rows orthogonal to range(J) must count as dependent.
  // warm_active: indices of inequality rows to try as the initial active set (may be empty,
  // invalid or duplicated entries are ignored). Allocates nothing.
  QpStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& J,
                 const Eigen::Ref<const Eigen::VectorXd>& y_unc,
                 const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& b,
                 const Eigen::Ref<const Eigen::MatrixXd>& C,
                 const Eigen::Ref<const Eigen::VectorXd>& d,
                 const Eigen::Ref<const Eigen::VectorXd>& c_norms,
                 const Eigen::Ref<const Eigen::VectorXd>& bound_scale, double lift_scale,
                 std::span<const int> warm_active);

  // The point y (nl) of the last solve.
  Eigen::Ref<const Eigen::VectorXd> y() const { return y_.head(nl_); }
  // C y - d (mi) at y, recomputed from scratch at the end of a solve.
  Eigen::Ref<const Eigen::VectorXd> violations() const { return viol_.head(mi_); }
  // Multipliers in the sign convention  H x + g + A^T mu + C^T lambda = 0, lambda >= 0.
  Eigen::Ref<const Eigen::VectorXd> eqMultipliers() const { return mu_.head(me_); }
  Eigen::Ref<const Eigen::VectorXd> ineqMultipliers() const { return lambda_.head(mi_); }
  // Active inequality rows, in the order they entered: at the solution (Solved), where the
  // iteration cap stopped the method (MaxIterations), or where the entering row proved the rows
  // infeasible (Infeasible, from the main loop): a warm start for a later solve.
  std::span<const int> activeSet() const;
  int iterations() const { return iterations_; }

  DualActiveSetSettings& settings() { return settings_; }
  const DualActiveSetSettings& settings() const { return settings_; }

 private:
  // Adds the row whose (sign-adjusted) J^T n is in d_ to the factorisation J^T N = [R; 0].
  // Returns beta, the new diagonal entry of R; the first free column of J is then J2 d2 / beta.
  double addToFactorisation(int id, double sign, double multiplier);
  // One step of iterative refinement of y and u on the active set (active rows back to their
  // bounds up to round-off).
  void refine(const Eigen::Ref<const Eigen::MatrixXd>& A,
              const Eigen::Ref<const Eigen::VectorXd>& b,
              const Eigen::Ref<const Eigen::MatrixXd>& C,
              const Eigen::Ref<const Eigen::VectorXd>& d);
  // Copies the active inequality rows to active_out_ (activeSet()).
  void exportActiveSet();
  // u_A -= t r for the active rows, clipping inequality multipliers at zero.
  void stepMultipliers(double t);
  // Removes the active entry at position pos; restores R upper triangular with Givens rotations.
  void dropFromFactorisation(int pos);
  // y = y_unc + J1 R^-T (b_A - N_A^T y_unc), u = R^-1 R^-T (...): the minimiser over the active
  // set.
  void solveOnActiveSet(const Eigen::Ref<const Eigen::VectorXd>& y_unc,
                        const Eigen::Ref<const Eigen::MatrixXd>& A,
                        const Eigen::Ref<const Eigen::VectorXd>& b,
                        const Eigen::Ref<const Eigen::MatrixXd>& C,
                        const Eigen::Ref<const Eigen::VectorXd>& d);

  DualActiveSetSettings settings_;
  int nl_ = 0, q_ = 0, me_ = 0, mi_ = 0;
  int k_ = 0;  // number of active rows (equalities first)
  int iterations_ = 0;

  Eigen::MatrixXd J_;           // max_lift x max_free: [J1 | J2], J1 spans the active normals
  Eigen::MatrixXd R_;           // max_free x max_free, upper triangular k x k block in use
  Eigen::VectorXd y_;           // max_lift
  Eigen::VectorXd z_;           // max_lift, primal step direction
  Eigen::VectorXd row_;         // max_lift, the row being added, contiguous
  Eigen::VectorXd d_;           // max_free, J^T n of the row being added
  Eigen::VectorXd r_;           // max_free, dual step direction R^-1 d1
  Eigen::VectorXd u_;           // max_free, multipliers of the active rows (>= 0 for inequalities)
  Eigen::VectorXd sign_;        // max_free, +-1: the active normal is sign * (row) in >= form
  Eigen::VectorXd rhs_;         // max_free
  Eigen::VectorXd essential_;   // max_free, Householder vector
  Eigen::VectorXd house_work_;  // max_lift, workspace for applying Householder reflections
  Eigen::VectorXd viol_;        // max_ineq
  Eigen::VectorXd tol_abs_, tol_rel_, inv_norm_;  // max_ineq: tol |d_i|, tol |C_i|, 1 / |C_i|
  Eigen::VectorXd lambda_;                        // max_ineq
  Eigen::VectorXd mu_;                            // max_eq
  Eigen::VectorXi active_;      // max_free: id >= 0 inequality row, id < 0 equality row -1 - id
  Eigen::VectorXi active_pos_;  // max_ineq: position in active_, or -1
  Eigen::VectorXi eq_skipped_;  // max_eq: 1 when the equality row was dependent
  Eigen::VectorXi active_out_;  // max_free
  int active_out_size_ = 0;
};

}  // namespace quadarm::qp
