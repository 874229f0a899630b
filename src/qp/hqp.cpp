#include "quadarm/qp/hqp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "quadarm/qp/finite.h"

namespace quadarm::qp {
namespace {

using Clock = std::chrono::steady_clock;

double microsecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

bool rowsMatch(const Eigen::MatrixXd& M, const Eigen::VectorXd& v, int rows, int cols) {
  if (M.rows() != rows || v.size() != rows) return false;
  return rows == 0 || M.cols() == cols;
}

}  // namespace

void HqpSolver::setup(int num_vars, const std::vector<LevelShape>& shapes) {
  if (num_vars < 1 || shapes.empty()) {
    throw std::invalid_argument(
        "HqpSolver::setup: need num_vars >= 1 and at least one level, got " +
        std::to_string(num_vars) + " vars and " + std::to_string(shapes.size()) + " levels");
  }
  n_ = num_vars;
  shapes_ = shapes;
  const int levels = static_cast<int>(shapes.size());
  ineq_offset_.assign(levels, 0);
  total_ineq_ = 0;
  int max_eq = 0, max_ineq = 0;
  for (int p = 0; p < levels; ++p) {
    if (shapes[p].eq_rows < 0 || shapes[p].ineq_rows < 0) {
      throw std::invalid_argument("HqpSolver::setup: level " + std::to_string(p) +
                                  " has a negative row count");
    }
    ineq_offset_[p] = total_ineq_;
    total_ineq_ += shapes[p].ineq_rows;
    max_eq = std::max(max_eq, shapes[p].eq_rows);
    max_ineq = std::max(max_ineq, shapes[p].ineq_rows);
  }
  std::vector<int> eq_rows;
  for (const LevelShape& s : shapes) eq_rows.push_back(s.eq_rows);
  cascade_.setup(n_, eq_rows);
  projection_.setup(n_, n_, 0, total_ineq_);
  const int nx = n_ + max_ineq;
  slack_qp_.setup(nx, 0, total_ineq_);

  basis_.setZero(n_, n_);
  d_all_.setZero(total_ineq_, n_);
  f_fold_.setZero(total_ineq_);
  d_norms_.setZero(total_ineq_);
  dy_rows_.setZero(total_ineq_);
  w_star_.setZero(total_ineq_);
  coords_.setZero(n_);
  ay_.setZero(max_eq);
  y_.setZero(n_);
  y_base_.setZero(n_);
  y_ls_.setZero(n_);
  y_qp_.setZero(n_);
  residual_.setZero(max_eq);
  empty_a_.setZero(0, n_);
  empty_b_.setZero(0);
  sq_h_.setZero(nx, nx);
  sq_c_.setZero(total_ineq_, nx);
  sq_a_.setZero(0, nx);
  sq_m_.setZero(max_eq, n_);
  sq_g_.setZero(nx);
  sq_d_.setZero(total_ineq_);
  sq_scale_.setZero(total_ineq_);
  f_scale_.setZero(total_ineq_);
  sq_b_.setZero(0);
  warm_projection_.assign(levels, {});
  warm_slack_.assign(levels, {});
  for (int p = 0; p < levels; ++p) {
    warm_projection_[p].reserve(nx);
    warm_slack_[p].reserve(nx);
  }
  diagnostics_.assign(levels, LevelDiagnostics{});
  status_ = QpStatus::InvalidInput;
}

void HqpSolver::resetWarmStart() {
  for (auto& w : warm_projection_) w.clear();
  for (auto& w : warm_slack_) w.clear();
}

Eigen::Ref<const Eigen::VectorXd> HqpSolver::levelSlacks(int level) const {
  return w_star_.segment(ineq_offset_[level], shapes_[level].ineq_rows);
}

Eigen::Ref<const Eigen::MatrixXd> HqpSolver::formBasis(int p) {
  cascade_.basis(p, basis_);
  return basis_.leftCols(cascade_.freeBefore(p));
}

void HqpSolver::storeActiveSet(std::span<const int> active, std::vector<int>& out) {
  // Capacity was reserved in setup() for the largest possible active set: no reallocation.
  out.assign(active.begin(), active.end());
}

bool HqpSolver::validate(std::span<const Task> levels) const {
  if (levels.size() != shapes_.size() || n_ == 0) return false;
  for (std::size_t p = 0; p < levels.size(); ++p) {
    const Task& t = levels[p];
    if (!rowsMatch(t.A, t.b, shapes_[p].eq_rows, n_)) return false;
    if (!rowsMatch(t.D, t.f, shapes_[p].ineq_rows, n_)) return false;
    // D is checked through its row norms once stacked (solve()).
    if (!isFinite(t.A) || !isFinite(t.b) || !isFinite(t.f)) return false;
  }
  return true;
}

QpStatus HqpSolver::solveHardQp(int p, const Eigen::Ref<const Eigen::VectorXd>& from) {
  const Clock::time_point start = Clock::now();
  LevelDiagnostics& dg = diagnostics_[p];
  const int rows = rowsThrough(p);
  const double tol = settings_.qp.feasibility_tolerance;
  // Most ticks need no QP at all: the least-squares point already satisfies every row.
  auto dy = dy_rows_.head(rows);
  dy.noalias() = d_all_.topRows(rows) * from;
  const double y_norm = from.norm();
  bool feasible = true;
  for (int i = 0; i < rows && feasible; ++i) {
    feasible = dy(i) - f_fold_(i) <= tol * (std::abs(f_fold_(i)) + d_norms_(i) * y_norm);
  }
  known_rows_ = 0;
  if (feasible) {
    y_qp_ = from;
    known_rows_ = rows;
    warm_projection_[p].clear();
    dg.solve_time_us += microsecondsSince(start);
    return QpStatus::Solved;
  }
  // min |y - from|^2 over from + range(Z_{p+1}), s.t. the rows of levels 0..p: identity Hessian,
  // J = Z_{p+1} (orthonormal), so rows orthogonal to the freedom count as dependent (lift 1).
  const std::span<const int> warm =
      settings_.warm_start ? std::span<const int>(warm_projection_[p]) : std::span<const int>();
  const QpStatus st =
      projection_.solve(formBasis(p + 1), from, empty_a_, empty_b_, d_all_.topRows(rows),
                        f_fold_.head(rows), d_norms_.head(rows), f_scale_.head(rows), 1.0, warm);
  dg.iterations += projection_.iterations();
  if (st == QpStatus::Solved) {
    y_qp_ = projection_.y();
    dy = projection_.violations() + f_fold_.head(rows);
    known_rows_ = rows;
    storeActiveSet(projection_.activeSet(), warm_projection_[p]);
  }
  dg.solve_time_us += microsecondsSince(start);
  return st;
}

QpStatus HqpSolver::solveSlackQp(int p, const Task& task,
                                 const Eigen::Ref<const Eigen::VectorXd>& base) {
  const Clock::time_point start = Clock::now();
  LevelDiagnostics& dg = diagnostics_[p];
  dg.used_slack_qp = true;
  known_rows_ = 0;
  const auto Z = formBasis(p);
  const int m = shapes_[p].eq_rows;
  const int l = shapes_[p].ineq_rows;
  const int nz = static_cast<int>(Z.cols());
  const int nx = nz + l;
  const int hard_rows = ineq_offset_[p];
  const int rows = hard_rows + l;
  // Variables [z (nz); w (l)], y = base + Z z. Objective |M z - r|^2 + |w|^2 with M = A Z
  // (m x nz), r = b - A base: H = blockdiag(2 M^T M + delta I, 2 I), g = [-2 M^T r; 0]. The
  // bounds w >= 0 are left out: they are implied at the optimum (w_i = max(0, D_i y - f_i)).
  auto r = residual_.head(m);
  r = task.b;
  r.noalias() -= task.A * base;
  auto M = sq_m_.topLeftCorner(m, nz);
  M.noalias() = task.A * Z;
  auto H = sq_h_.topLeftCorner(nx, nx);
  H.setZero();
  H.topLeftCorner(nz, nz).noalias() = 2.0 * M.transpose() * M;
  // Tikhonov term delta |z|^2 (METHOD.md: regularise lightly where Z^T A^T A Z is singular). The
  // proximal rounds alone are exact but crawl along directions of tiny curvature, which real
  // ticks have (limits-only levels); delta is relative to the curvature of the objective.
  const double curvature = std::max(2.0, nz > 0 ? H.diagonal().head(nz).maxCoeff() : 0.0);
  H.diagonal().head(nz).array() += settings_.slack_regularisation * curvature;
  H.bottomRightCorner(l, l).diagonal().setConstant(2.0);
  auto g = sq_g_.head(nx);
  g.head(nz).noalias() = -2.0 * M.transpose() * r;
  g.tail(l).setZero();
  // Rows: inherited D_h Z z <= f_h - D_h base (hard), own D Z z - w <= f - D base.
  auto C = sq_c_.topLeftCorner(rows, nx);
  C.leftCols(nz).noalias() = d_all_.topRows(rows) * Z;
  C.rightCols(l).setZero();
  for (int i = 0; i < l; ++i) C(hard_rows + i, nz + i) = -1.0;
  auto d = sq_d_.head(rows);
  d.noalias() = d_all_.topRows(rows) * base;
  d = f_fold_.head(rows) - d;
  // A row whose normal is orthogonal to range(Z) (up to round-off) cannot be moved by z: its
  // z-part is round-off, zero it so it is not mistaken for a direction. If it is violated at the
  // base point, no z can fix it: the QP is infeasible (the base of an unverified level).
  const double dep_tol = settings_.qp.dependence_tolerance;
  const double base_norm = base.norm();
  for (int i = 0; i < hard_rows; ++i) {
    if (C.row(i).head(nz).norm() > dep_tol * d_norms_(i)) continue;
    C.row(i).head(nz).setZero();
    const double tol =
        settings_.qp.feasibility_tolerance * (std::abs(f_fold_(i)) + d_norms_(i) * base_norm);
    if (d(i) < -tol) {
      dg.solve_time_us += microsecondsSince(start);
      return QpStatus::Infeasible;
    }
    d(i) = std::max(d(i), 0.0);
  }
  const std::span<const int> warm =
      settings_.warm_start ? std::span<const int>(warm_slack_[p]) : std::span<const int>();
  // Tolerances on the scale of the rows and bounds the reduced ones were computed from.
  auto bound_scale = sq_scale_.head(rows);
  bound_scale = f_fold_.head(rows).cwiseAbs() + base_norm * d_norms_.head(rows);
  slack_qp_.settings() = settings_.qp;
  const QpStatus st = slack_qp_.solve(H, g, sq_a_.topLeftCorner(0, nx), sq_b_.head(0), C, d, warm,
                                      QpRowScales{d_norms_.head(rows), bound_scale});
  dg.iterations += slack_qp_.iterations();
  if (st == QpStatus::Solved) {
    storeActiveSet(slack_qp_.activeSet(), warm_slack_[p]);
    y_qp_ = base;
    y_qp_.noalias() += Z * slack_qp_.x().head(nz);
  }
  dg.solve_time_us += microsecondsSince(start);
  return st;
}

void HqpSolver::chainPoint(int p, Eigen::Ref<Eigen::VectorXd> y) {
  y = coords_;
  y.tail(n_ - cascade_.offset(p + 1)).setZero();
  cascade_.toVariables(p, y);
  y += y_base_;
}

void HqpSolver::foldBounds(int p, const Eigen::Ref<const Eigen::VectorXd>& y) {
  // D y is computed once, so every row holds exactly at y afterwards. On level p's rows the excess
  // is the optimal slack w*; on the higher levels' rows it is at most the feasibility tolerance,
  // and folding it stops round-off from tightening active rows.
  const int rows = rowsThrough(p);
  auto dy = dy_rows_.head(rows);
  dy.noalias() = d_all_.topRows(rows) * y;
  for (int i = 0; i < rows; ++i) {
    const double bound = std::max(f_fold_(i), dy(i));
    if (i >= ineq_offset_[p]) w_star_(i) = bound - f_fold_(i);
    f_fold_(i) = bound;
  }
  known_rows_ = rows;
}

HqpStatus HqpSolver::solve(std::span<const Task> levels) {
  const auto invalid = [&] {
    status_ = QpStatus::InvalidInput;
    for (auto& dg : diagnostics_) dg = LevelDiagnostics{QpStatus::InvalidInput};
    return status_;
  };
  if (!validate(levels)) return invalid();
  const int num_levels = static_cast<int>(levels.size());
  for (int p = 0; p < num_levels; ++p) {
    const int l = shapes_[p].ineq_rows;
    if (l == 0) continue;
    d_all_.middleRows(ineq_offset_[p], l) = levels[p].D;
    f_fold_.segment(ineq_offset_[p], l) = levels[p].f;
  }
  // Row norms, accumulated column by column (contiguous) rather than along the rows.
  d_norms_.setZero();
  for (int j = 0; j < n_; ++j) d_norms_ += d_all_.col(j).cwiseAbs2();
  d_norms_ = d_norms_.cwiseSqrt();
  // A NaN or infinity in D makes its row norm non-finite (so do entries above ~1e150).
  if (!isFinite(d_norms_)) return invalid();
  f_scale_ = f_fold_.cwiseAbs();
  w_star_.setZero();
  projection_.settings().max_iterations = settings_.qp.max_iterations;
  projection_.settings().feasibility_tolerance = settings_.qp.feasibility_tolerance;
  projection_.settings().dependence_tolerance = settings_.qp.dependence_tolerance;
  status_ = QpStatus::Solved;

  // 1. Null-space bases and least-squares factorisations: they depend on the A_p only.
  cascade_.begin(levels);
  Clock::time_point stamp = Clock::now();
  for (int p = 0; p < num_levels; ++p) {
    LevelDiagnostics& dg = diagnostics_[p];
    dg = LevelDiagnostics{};
    cascade_.factorLevel(p, levels[p], settings_.rank_threshold);
    dg.free_dims_before = cascade_.freeBefore(p);
    dg.rank = cascade_.rank(p);
    const Clock::time_point now = Clock::now();
    dg.solve_time_us = std::chrono::duration<double, std::micro>(now - stamp).count();
    stamp = now;
  }
  const int last = cascade_.lastActiveLevel();

  // 2. Least-squares chain from the last verified point, then one hard QP at the bottom. If it is
  // infeasible, some level's hard problem is. Feasibility is monotone (level j's hard problem
  // contains every higher level's rows and lies in their least-squares sets), and level j's slack
  // QP is feasible exactly when level j-1's hard problem is: so try the slack QPs from the bottom
  // up; the first that solves gives the lowest level whose hard problem fails, and its optimum.
  y_base_.setZero();
  known_rows_ = 0;
  int verified = 0;  // levels < verified are solved; y_base_ is optimal for them
  while (verified <= last) {
    // The steps live in Q-coordinates (coords_, nonzero in [c_verified, c_p) at level p): each
    // level sees the steps above it through c_p m_p products, and only the last point is mapped
    // back to y.
    coords_.setZero();
    for (int p = verified; p <= last; ++p) {
      const Task& task = levels[p];
      const int m = shapes_[p].eq_rows;
      if (m == 0 || cascade_.rank(p) == 0) continue;
      auto r = residual_.head(m);
      r = task.b;
      if (verified > 0) r.noalias() -= task.A * y_base_;
      if (p > verified) {
        cascade_.productWithCoordinates(p, coords_, ay_.head(m));
        r -= ay_.head(m);
      }
      cascade_.leastSquaresCoefficients(p, r,
                                        coords_.segment(cascade_.offset(p), cascade_.rank(p)));
    }
    chainPoint(last, y_ls_);
    QpStatus st = solveHardQp(last, y_ls_);
    if (st == QpStatus::Solved) {
      y_base_ = y_qp_;
      break;
    }
    int solved = -1;
    if (st == QpStatus::Infeasible) {
      for (int j = last; j >= verified; --j) {
        // The base point only has to lie in level j-1's least-squares set.
        if (j == verified) {
          st = solveSlackQp(j, levels[j], y_base_);
        } else {
          chainPoint(j - 1, y_ls_);
          st = solveSlackQp(j, levels[j], y_ls_);
        }
        if (st != QpStatus::Infeasible) {
          solved = j;
          break;
        }
      }
    } else {
      solved = last;
    }
    if (st != QpStatus::Solved) {
      // A QP failed (iteration cap, or numerically infeasible where it cannot be): return the
      // last point that is optimal for the levels above it.
      const int bad = std::max(solved, verified);
      diagnostics_[bad].status = st;
      status_ = st;
      known_rows_ = 0;
      break;
    }
    y_base_ = y_qp_;
    foldBounds(solved, y_base_);
    verified = solved + 1;
  }
  y_ = y_base_;

  // Diagnostics at the returned solution, against the original bounds.
  const double tol = settings_.qp.feasibility_tolerance;
  const double y_norm = y_.norm();
  for (int p = 0; p < num_levels; ++p) {
    const Task& task = levels[p];
    const int m = shapes_[p].eq_rows;
    const int l = shapes_[p].ineq_rows;
    LevelDiagnostics& dg = diagnostics_[p];
    if (m > 0) {
      residual_.head(m).noalias() = task.A * y_;
      residual_.head(m) -= task.b;
      dg.eq_residual_norm = residual_.head(m).norm();
    }
    if (l > 0) {
      const int o = ineq_offset_[p];
      auto dy = dy_rows_.segment(o, l);
      if (o + l > known_rows_) dy.noalias() = d_all_.middleRows(o, l) * y_;
      double slack_sq = 0.0;
      for (int i = 0; i < l; ++i) {
        const double excess = dy(i) - task.f(i);
        if (excess > 0.0) slack_sq += excess * excess;
        // A level left without freedom was not solved: its slacks are what the solution leaves.
        if (p > last) w_star_(o + i) = std::max(excess, 0.0);
        const double scale = std::abs(f_fold_(o + i)) + d_norms_(o + i) * y_norm;
        if (dy(i) - f_fold_(o + i) >= -tol * scale) ++dg.active_inequalities;
      }
      dg.slack_norm = std::sqrt(slack_sq);
    }
  }
  return status_;
}

}  // namespace quadarm::qp
