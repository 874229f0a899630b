#include "quadarm/qp/dense_qp.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "quadarm/qp/finite.h"

namespace quadarm::qp {

void DenseQpSolver::setup(int max_vars, int max_eq, int max_ineq) {
  core_.setup(max_vars, max_vars, max_eq, max_ineq);
  L_.setZero(max_vars, max_vars);
  J_.setZero(max_vars, max_vars);
  max_eq_ = max_eq;
  max_ineq_ = max_ineq;
  c_norms_.setZero(max_ineq);
  bound_scale_.setZero(max_ineq);
  x_.setZero(max_vars);
  center_.setZero(max_vars);
  g_eff_.setZero(max_vars);
  y_unc_.setZero(max_vars);
  tmp_.setZero(max_vars);
  warm_.setZero(max_ineq);
  n_ = 0;
  is_setup_ = true;
}

QpStatus DenseQpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                              const Eigen::Ref<const Eigen::VectorXd>& g,
                              const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::VectorXd>& b,
                              const Eigen::Ref<const Eigen::MatrixXd>& C,
                              const Eigen::Ref<const Eigen::VectorXd>& d) {
  return solve(H, g, A, b, C, d, {});
}

QpStatus DenseQpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                              const Eigen::Ref<const Eigen::VectorXd>& g,
                              const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::VectorXd>& b,
                              const Eigen::Ref<const Eigen::MatrixXd>& C,
                              const Eigen::Ref<const Eigen::VectorXd>& d,
                              std::span<const int> initial_active) {
  return solveImpl(H, g, A, b, C, d, initial_active, nullptr);
}

QpStatus DenseQpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                              const Eigen::Ref<const Eigen::VectorXd>& g,
                              const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::VectorXd>& b,
                              const Eigen::Ref<const Eigen::MatrixXd>& C,
                              const Eigen::Ref<const Eigen::VectorXd>& d,
                              std::span<const int> initial_active, const QpRowScales& scales) {
  return solveImpl(H, g, A, b, C, d, initial_active, &scales);
}

QpStatus DenseQpSolver::solveImpl(const Eigen::Ref<const Eigen::MatrixXd>& H,
                                  const Eigen::Ref<const Eigen::VectorXd>& g,
                                  const Eigen::Ref<const Eigen::MatrixXd>& A,
                                  const Eigen::Ref<const Eigen::VectorXd>& b,
                                  const Eigen::Ref<const Eigen::MatrixXd>& C,
                                  const Eigen::Ref<const Eigen::VectorXd>& d,
                                  std::span<const int> initial_active, const QpRowScales* scales) {
  const int n = static_cast<int>(H.rows());
  const int me = static_cast<int>(A.rows());
  const int mi = static_cast<int>(C.rows());
  iterations_ = 0;
  proximal_rounds_ = 0;
  eps_ = 0.0;
  status_ = QpStatus::InvalidInput;
  n_ = 0;
  if (!is_setup_ || n > x_.size() || me > max_eq_ || mi > max_ineq_ || H.cols() != n ||
      g.size() != n || A.cols() != n || b.size() != me || C.cols() != n || d.size() != mi ||
      initial_active.size() > static_cast<std::size_t>(warm_.size()) ||
      (scales != nullptr && (scales->norms.size() != mi || scales->bounds.size() != mi))) {
    return status_;
  }
  if (!isFinite(H) || !isFinite(g) || !isFinite(A) || !isFinite(b) || !isFinite(C) ||
      !isFinite(d)) {
    return status_;
  }
  n_ = n;
  // The warm-start list may alias core_'s active set, which the solve overwrites: copy it.
  const int num_warm = static_cast<int>(initial_active.size());
  for (int i = 0; i < num_warm; ++i) warm_(i) = initial_active[i];

  if (scales != nullptr) {
    c_norms_.head(mi) = scales->norms;
    bound_scale_.head(mi) = scales->bounds;
  } else {
    c_norms_.head(mi) = C.rowwise().norm();
    bound_scale_.head(mi) = d.cwiseAbs();
  }

  // Factorise H; if it is not comfortably positive definite, factorise H + eps I instead and
  // iterate proximal rounds (see the header).
  auto L = L_.topLeftCorner(n, n);
  L = H;
  const double max_diag = n > 0 ? H.diagonal().maxCoeff() : 0.0;
  bool definite = false;
  {
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(L);
    if (llt.info() == Eigen::Success && n > 0) {
      const double lo = L.diagonal().minCoeff();
      const double hi = L.diagonal().maxCoeff();
      definite = lo * lo >= settings_.definiteness_ratio * hi * hi;
    }
  }
  if (!definite && n > 0) {
    eps_ = settings_.regularisation * std::max(max_diag, 1.0);
    L = H;
    L.diagonal().array() += eps_;
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(L);
    if (llt.info() != Eigen::Success) return status_;  // H is indefinite
  }
  // J = L^-T, so that J J^T = (H + eps I)^-1.
  auto J = J_.topLeftCorner(n, n);
  J.setIdentity();
  L.triangularView<Eigen::Lower>().transpose().solveInPlace(J);

  core_.settings().max_iterations = settings_.max_iterations;
  core_.settings().feasibility_tolerance = settings_.feasibility_tolerance;
  core_.settings().dependence_tolerance = settings_.dependence_tolerance;

  auto x = x_.head(n);
  auto center = center_.head(n);
  auto g_eff = g_eff_.head(n);
  auto y_unc = y_unc_.head(n);
  auto tmp = tmp_.head(n);
  center.setZero();
  int warm_size = num_warm;
  while (true) {
    g_eff = g;
    if (eps_ > 0.0) g_eff -= eps_ * center;
    // Unconstrained minimiser -(J J^T) g_eff.
    tmp.noalias() = J.transpose() * g_eff;
    y_unc.noalias() = J * tmp;
    y_unc = -y_unc;
    core_.settings().max_iterations = settings_.max_iterations - iterations_;
    status_ = core_.solve(J, y_unc, A, b, C, d, c_norms_.head(mi), bound_scale_.head(mi), 0.0,
                          {warm_.data(), static_cast<std::size_t>(warm_size)});
    iterations_ += core_.iterations();
    x = core_.y();
    if (status_ != QpStatus::Solved || eps_ == 0.0) return status_;
    ++proximal_rounds_;
    // Stationarity residual of the unperturbed problem: eps (x - x_k), against the terms of
    // H x + g (the multiplier terms balance them) and the proximal term itself (when H x and g
    // vanish, as in a feasibility problem).
    tmp.noalias() = H * x;
    const double residual = eps_ * (x - center).norm();
    const double scale = std::max({tmp.norm(), g.norm(), eps_ * x.norm(), 1e-300});
    if (residual <= settings_.stationarity_tolerance * scale) return status_;
    if (proximal_rounds_ >= settings_.max_proximal_rounds) {
      status_ = QpStatus::MaxIterations;
      return status_;
    }
    center = x;
    const auto active = core_.activeSet();
    warm_size = static_cast<int>(active.size());
    for (int i = 0; i < warm_size; ++i) warm_(i) = active[i];
  }
}

}  // namespace quadarm::qp
