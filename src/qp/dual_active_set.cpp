#include "quadarm/qp/dual_active_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Householder>
#include <Eigen/Jacobi>

#include "quadarm/qp/householder_kernels.h"

namespace quadarm::qp {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void DualActiveSet::setup(int max_lift, int max_free, int max_eq, int max_ineq) {
  J_.setZero(max_lift, max_free);
  R_.setZero(max_free, max_free);
  y_.setZero(max_lift);
  z_.setZero(max_lift);
  row_.setZero(max_lift);
  d_.setZero(max_free);
  r_.setZero(max_free);
  u_.setZero(max_free);
  sign_.setZero(max_free);
  rhs_.setZero(max_free);
  essential_.setZero(max_free);
  house_work_.setZero(max_lift);
  viol_.setZero(max_ineq);
  tol_abs_.setZero(max_ineq);
  tol_rel_.setZero(max_ineq);
  inv_norm_.setZero(max_ineq);
  lambda_.setZero(max_ineq);
  mu_.setZero(max_eq);
  active_.setConstant(max_free, 0);
  active_pos_.setConstant(max_ineq, -1);
  eq_skipped_.setZero(max_eq);
  active_out_.setZero(max_free);
  nl_ = q_ = me_ = mi_ = k_ = iterations_ = active_out_size_ = 0;
}

void DualActiveSet::exportActiveSet() {
  active_out_size_ = 0;
  for (int j = 0; j < k_; ++j) {
    if (active_(j) >= 0) active_out_(active_out_size_++) = active_(j);
  }
}

std::span<const int> DualActiveSet::activeSet() const {
  return {active_out_.data(), static_cast<std::size_t>(active_out_size_)};
}

double DualActiveSet::addToFactorisation(int id, double sign, double multiplier) {
  const int free = q_ - k_;
  auto d2 = d_.segment(k_, free);
  auto essential = essential_.head(free - 1);
  double tau = 0.0;
  double beta = 0.0;
  d2.makeHouseholder(essential, tau, beta);
  reflectRight(essential, tau, J_.block(0, k_, nl_, free), house_work_.head(nl_));
  R_.col(k_).head(k_) = d_.head(k_);
  R_(k_, k_) = beta;
  u_(k_) = multiplier;
  sign_(k_) = sign;
  active_(k_) = id;
  if (id >= 0) active_pos_(id) = k_;
  ++k_;
  return beta;
}

void DualActiveSet::stepMultipliers(double t) {
  for (int j = 0; j < k_; ++j) {
    u_(j) -= t * r_(j);
    // Inequality multipliers stay >= 0; round-off below zero is clipped.
    if (active_(j) >= 0) u_(j) = std::max(u_(j), 0.0);
  }
}

void DualActiveSet::dropFromFactorisation(int pos) {
  const int id = active_(pos);
  if (id >= 0) active_pos_(id) = -1;
  for (int j = pos; j + 1 < k_; ++j) {
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    u_(j) = u_(j + 1);
    sign_(j) = sign_(j + 1);
    active_(j) = active_(j + 1);
    if (active_(j) >= 0) active_pos_(active_(j)) = j;
  }
  // Columns pos..k-2 of R are now upper Hessenberg; rotate rows (j, j+1) back to triangular and
  // apply the same rotations to the columns of J so that J^T N = R still holds.
  for (int j = pos; j + 1 < k_; ++j) {
    Eigen::JacobiRotation<double> rotation;
    rotation.makeGivens(R_(j, j), R_(j + 1, j));
    R_.block(0, j, k_, k_ - 1 - j).applyOnTheLeft(j, j + 1, rotation.adjoint());
    R_(j + 1, j) = 0.0;
    J_.block(0, 0, nl_, q_).applyOnTheRight(j, j + 1, rotation);
  }
  --k_;
}

void DualActiveSet::solveOnActiveSet(const Eigen::Ref<const Eigen::VectorXd>& y_unc,
                                     const Eigen::Ref<const Eigen::MatrixXd>& A,
                                     const Eigen::Ref<const Eigen::VectorXd>& b,
                                     const Eigen::Ref<const Eigen::MatrixXd>& C,
                                     const Eigen::Ref<const Eigen::VectorXd>& d) {
  for (int j = 0; j < k_; ++j) {
    const int id = active_(j);
    if (id >= 0) {
      rhs_(j) = sign_(j) * (d(id) - C.row(id).dot(y_unc));
    } else {
      const int e = -1 - id;
      rhs_(j) = sign_(j) * (b(e) - A.row(e).dot(y_unc));
    }
  }
  auto w = rhs_.head(k_);
  const auto R = R_.topLeftCorner(k_, k_).triangularView<Eigen::Upper>();
  R.transpose().solveInPlace(w);
  y_.head(nl_) = y_unc;
  y_.head(nl_).noalias() += J_.topLeftCorner(nl_, k_) * w;
  u_.head(k_) = w;
  R.solveInPlace(u_.head(k_));
}

void DualActiveSet::refine(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::VectorXd>& b,
                           const Eigen::Ref<const Eigen::MatrixXd>& C,
                           const Eigen::Ref<const Eigen::VectorXd>& d) {
  if (k_ == 0) return;
  const auto y = y_.head(nl_);
  for (int j = 0; j < k_; ++j) {
    const int id = active_(j);
    if (id >= 0) {
      rhs_(j) = sign_(j) * (d(id) - C.row(id).dot(y));
    } else {
      const int e = -1 - id;
      rhs_(j) = sign_(j) * (b(e) - A.row(e).dot(y));
    }
  }
  auto w = rhs_.head(k_);
  const auto R = R_.topLeftCorner(k_, k_).triangularView<Eigen::Upper>();
  R.transpose().solveInPlace(w);
  y_.head(nl_).noalias() += J_.topLeftCorner(nl_, k_) * w;
  R.solveInPlace(w);
  for (int j = 0; j < k_; ++j) {
    u_(j) += w(j);
    if (active_(j) >= 0) u_(j) = std::max(u_(j), 0.0);
  }
}

QpStatus DualActiveSet::solve(const Eigen::Ref<const Eigen::MatrixXd>& J,
                              const Eigen::Ref<const Eigen::VectorXd>& y_unc,
                              const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::VectorXd>& b,
                              const Eigen::Ref<const Eigen::MatrixXd>& C,
                              const Eigen::Ref<const Eigen::VectorXd>& d,
                              const Eigen::Ref<const Eigen::VectorXd>& c_norms,
                              const Eigen::Ref<const Eigen::VectorXd>& bound_scale,
                              double lift_scale, std::span<const int> warm_active) {
  nl_ = static_cast<int>(J.rows());
  q_ = static_cast<int>(J.cols());
  me_ = static_cast<int>(A.rows());
  mi_ = static_cast<int>(C.rows());
  k_ = 0;
  iterations_ = 0;
  active_out_size_ = 0;
  if (nl_ > J_.rows() || q_ > J_.cols() || me_ > mu_.size() || mi_ > viol_.size() ||
      y_unc.size() != nl_ || A.cols() != nl_ || b.size() != me_ || C.cols() != nl_ ||
      d.size() != mi_ || c_norms.size() != mi_ || bound_scale.size() != mi_) {
    return QpStatus::InvalidInput;
  }
  J_.topLeftCorner(nl_, q_) = J;
  active_pos_.head(mi_).setConstant(-1);
  eq_skipped_.head(me_).setZero();
  lambda_.head(mi_).setZero();
  mu_.head(me_).setZero();
  const double dep_tol = settings_.dependence_tolerance;
  const auto Jq = [&] { return J_.topLeftCorner(nl_, q_); };

  // Returns true when the row whose J^T n is in d_ is dependent on the active rows.
  const auto dependent = [&](double row_norm) {
    const double d2 = d_.segment(k_, q_ - k_).squaredNorm();
    const double ref = std::max(d_.head(q_).norm(), lift_scale * row_norm);
    return d2 <= (dep_tol * ref) * (dep_tol * ref);
  };

  // Equality rows enter first and never leave; then the warm-start rows. Factorisation only: the
  // point and the multipliers follow in closed form below.
  for (int e = 0; e < me_; ++e) {
    if (k_ == q_) {
      eq_skipped_(e) = 1;
      continue;
    }
    row_.head(nl_) = A.row(e).transpose();
    d_.head(q_).noalias() = Jq().transpose() * row_.head(nl_);
    if (dependent(row_.head(nl_).norm())) {
      eq_skipped_(e) = 1;
      continue;
    }
    addToFactorisation(-1 - e, 1.0, 0.0);
  }
  for (const int i : warm_active) {
    if (i < 0 || i >= mi_ || active_pos_(i) >= 0 || k_ == q_) continue;
    row_.head(nl_) = C.row(i).transpose();
    d_.head(q_).noalias() = Jq().transpose() * row_.head(nl_);
    d_.head(q_) = -d_.head(q_);
    if (dependent(c_norms(i))) continue;
    addToFactorisation(i, -1.0, 0.0);
  }
  solveOnActiveSet(y_unc, A, b, C, d);
  // Keep the dual method's invariant (multipliers of inequalities >= 0): drop the most negative
  // warm-start row and re-solve until none is negative.
  while (true) {
    int worst = -1;
    double worst_u = 0.0;
    for (int j = 0; j < k_; ++j) {
      if (active_(j) >= 0 && u_(j) < worst_u) {
        worst_u = u_(j);
        worst = j;
      }
    }
    if (worst < 0) break;
    dropFromFactorisation(worst);
    ++iterations_;
    solveOnActiveSet(y_unc, A, b, C, d);
  }
  // The closed form cancels large terms when H is badly conditioned: one refinement step brings
  // the active rows back to round-off.
  refine(A, b, C, d);
  for (int e = 0; e < me_; ++e) {
    if (!eq_skipped_(e)) continue;
    const double res = A.row(e).dot(y_.head(nl_)) - b(e);
    const double tol =
        settings_.feasibility_tolerance * (std::abs(b(e)) + A.row(e).norm() * y_.head(nl_).norm());
    if (std::abs(res) > std::max(tol, std::numeric_limits<double>::min())) {
      return QpStatus::Infeasible;
    }
  }

  viol_.head(mi_).noalias() = C * y_.head(nl_);
  viol_.head(mi_) -= d;
  // Per-row constants of the violation test and the pricing (see rowTolerance()).
  for (int i = 0; i < mi_; ++i) {
    tol_abs_(i) = settings_.feasibility_tolerance * bound_scale(i);
    tol_rel_(i) = settings_.feasibility_tolerance * c_norms(i);
    inv_norm_(i) = 1.0 / std::max(c_norms(i), std::numeric_limits<double>::min());
  }
  bool verified = false;
  while (true) {
    // Most violated inactive row, violations scaled by the row norm.
    const double y_norm = y_.head(nl_).norm();
    int p = -1;
    double best = 0.0;
    for (int i = 0; i < mi_; ++i) {
      const double v = viol_(i);
      if (v <= tol_abs_(i) + tol_rel_(i) * y_norm || active_pos_(i) >= 0) continue;
      const double score = v * inv_norm_(i);
      if (score > best) {
        best = score;
        p = i;
      }
    }
    if (p < 0) {
      if (verified) break;
      // Incremental updates accumulate round-off: put the active rows back on their bounds and
      // confirm on freshly computed values.
      refine(A, b, C, d);
      viol_.head(mi_).noalias() = C * y_.head(nl_);
      viol_.head(mi_) -= d;
      verified = true;
      continue;
    }
    verified = false;

    double u_plus = 0.0;  // multiplier accumulated by the entering row p
    bool fresh = false;   // viol_ was just recomputed from scratch
    while (true) {
      if (iterations_ >= settings_.max_iterations) {
        exportActiveSet();
        return QpStatus::MaxIterations;
      }
      ++iterations_;
      row_.head(nl_) = C.row(p).transpose();
      d_.head(q_).noalias() = Jq().transpose() * row_.head(nl_);
      d_.head(q_) = -d_.head(q_);
      r_.head(k_) = d_.head(k_);
      R_.topLeftCorner(k_, k_).triangularView<Eigen::Upper>().solveInPlace(r_.head(k_));
      // Partial (dual) step length: the first active inequality whose multiplier reaches zero.
      double t1 = kInf;
      int l = -1;
      for (int j = 0; j < k_; ++j) {
        if (active_(j) < 0 || r_(j) <= 0.0) continue;
        const double ratio = u_(j) / r_(j);
        if (ratio < t1) {
          t1 = ratio;
          l = j;
        }
      }
      const bool is_dependent = (k_ == q_) || dependent(c_norms(p));
      const double d2_sq = is_dependent ? 0.0 : d_.segment(k_, q_ - k_).squaredNorm();
      // Full (primal) step length: the one that makes row p active. GI residual s = -viol.
      const double t2 = is_dependent ? kInf : viol_(p) / d2_sq;
      const double t = std::min(t1, t2);
      if (t == kInf) {
        // Infeasible, unless the violation was round-off accumulated by the incremental updates
        // (after steps through large intermediate points): decide on fresh values.
        if (fresh) {
          exportActiveSet();
          return QpStatus::Infeasible;
        }
        refine(A, b, C, d);
        viol_.head(mi_).noalias() = C * y_.head(nl_);
        viol_.head(mi_) -= d;
        fresh = true;
        const double y_norm_now = y_.head(nl_).norm();
        if (viol_(p) > tol_abs_(p) + tol_rel_(p) * y_norm_now) continue;
        break;
      }
      fresh = false;
      if (is_dependent) {
        stepMultipliers(t);
        u_plus += t;
        dropFromFactorisation(l);
        continue;
      }
      if (t2 <= t1) {
        stepMultipliers(t2);
        const double beta = addToFactorisation(p, -1.0, u_plus + t2);
        // J2 d2 = beta * (first free column after the Householder reflection): the primal step.
        z_.head(nl_) = beta * J_.col(k_ - 1).head(nl_);
        y_.head(nl_) += t2 * z_.head(nl_);
        viol_.head(mi_).noalias() += t2 * (C * z_.head(nl_));
        viol_(p) = 0.0;
        break;
      }
      // Partial step: move towards row p until an active multiplier vanishes, drop that row.
      z_.head(nl_).noalias() = J_.block(0, k_, nl_, q_ - k_) * d_.segment(k_, q_ - k_);
      y_.head(nl_) += t * z_.head(nl_);
      viol_.head(mi_).noalias() += t * (C * z_.head(nl_));
      stepMultipliers(t);
      u_(l) = 0.0;
      u_plus += t;
      dropFromFactorisation(l);
    }
  }

  for (int j = 0; j < k_; ++j) {
    const int id = active_(j);
    if (id >= 0) {
      lambda_(id) = u_(j);
      active_out_(active_out_size_++) = id;
    } else {
      mu_(-1 - id) = -sign_(j) * u_(j);
    }
  }
  return QpStatus::Solved;
}

}  // namespace quadarm::qp
