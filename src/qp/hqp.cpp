#include "quadarm/qp/hqp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "quadarm/qp/finite.h"

namespace quadarm::qp {
namespace {

using Clock = std::chrono::steady_clock;

// Rows given a slack variable per round of a slack QP: the most violated ones. Few keep the QP
// small (rows violated at the start are often met once the first ones have moved the point);
// too few cost rounds, each a factorisation of the round's QP. Measured on the recorded ticks.
constexpr int kSlackRowsPerRound = 8;
constexpr double kTiny = 1e-300;  // guards a division by a zero row norm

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
  sq_norms_.setZero(total_ineq_);
  sq_cz_.setZero(total_ineq_, n_);
  sq_hz_.setZero(n_, n_);
  sq_dz_.setZero(total_ineq_);
  sq_scale_all_.setZero(total_ineq_);
  sq_gz_.setZero(n_);
  sq_viol_.setZero(max_ineq);
  slack_rows_.clear();
  slack_rows_.reserve(max_ineq);
  slack_pos_.setConstant(max_ineq, -1);
  sq_warm_.clear();
  sq_warm_.reserve(std::max(nx, total_ineq_));
  f_scale_.setZero(total_ineq_);
  sq_b_.setZero(0);
  warm_projection_.assign(levels, {});
  warm_slack_.assign(levels, {});
  for (int p = 0; p < levels; ++p) {
    warm_projection_[p].reserve(nx);
    warm_slack_[p].reserve(nx);
  }
  diagnostics_.assign(levels, LevelDiagnostics{});
  slack_last_.assign(levels, 0);
  slack_now_.assign(levels, 0);
  status_ = QpStatus::InvalidInput;
}

void HqpSolver::resetWarmStart() {
  std::fill(slack_last_.begin(), slack_last_.end(), 0);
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
  // A QP costs its warm start even when it takes no step: with nothing left, none is started (the
  // warm start is kept for the next solve).
  if (budget_left_ <= 0) {
    dg.solve_time_us += microsecondsSince(start);
    return QpStatus::BudgetExhausted;
  }
  const std::span<const int> warm =
      settings_.warm_start ? std::span<const int>(warm_projection_[p]) : std::span<const int>();
  const int cap = iterationCap();
  projection_.settings().max_iterations = cap;
  QpStatus st =
      projection_.solve(formBasis(p + 1), from, empty_a_, empty_b_, d_all_.topRows(rows),
                        f_fold_.head(rows), d_norms_.head(rows), f_scale_.head(rows), 1.0, warm);
  const bool capped = st == QpStatus::MaxIterations && cap < settings_.qp.max_iterations &&
                      projection_.iterations() >= cap;
  st = spend(p, st, std::max(1, projection_.iterations()), capped);
  if (st == QpStatus::Solved) {
    y_qp_ = projection_.y();
    dy = projection_.violations() + f_fold_.head(rows);
    known_rows_ = rows;
  }
  // Where the rows proved infeasible (or the budget stopped the QP) the active set is kept too:
  // on the next tick the same proof takes an iteration or two instead of a search.
  storeActiveSet(projection_.activeSet(), warm_projection_[p]);
  dg.solve_time_us += microsecondsSince(start);
  return st;
}

int HqpSolver::iterationCap() const {
  return std::min(settings_.qp.max_iterations, budget_left_);
}

QpStatus HqpSolver::spend(int p, QpStatus status, int units, bool capped_by_budget) {
  diagnostics_[p].iterations += units;
  budget_left_ = std::max(0, budget_left_ - units);
  return capped_by_budget ? QpStatus::BudgetExhausted : status;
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
  const int hard_rows = ineq_offset_[p];
  const int rows = hard_rows + l;
  // Objective in z, y = base + Z z: |M z - r|^2 with M = A Z (m x nz), r = b - A base, so
  // H_z = 2 M^T M + delta I, g_z = -2 M^T r; each slack variable adds w_i^2.
  auto r = residual_.head(m);
  r = task.b;
  r.noalias() -= task.A * base;
  auto M = sq_m_.topLeftCorner(m, nz);
  M.noalias() = task.A * Z;
  auto Hz = sq_hz_.topLeftCorner(nz, nz);
  Hz.noalias() = 2.0 * M.transpose() * M;
  // Tikhonov term delta |z|^2 (METHOD.md: regularise lightly where Z^T A^T A Z is singular). The
  // proximal rounds alone are exact but crawl along directions of tiny curvature, which real
  // ticks have (limits-only levels); delta is relative to the curvature of the objective.
  const double curvature = std::max(2.0, nz > 0 ? Hz.diagonal().maxCoeff() : 0.0);
  Hz.diagonal().array() += settings_.slack_regularisation * curvature;
  sq_gz_.head(nz).noalias() = -2.0 * M.transpose() * r;
  // Every row of levels 0..p in z: D Z z <= f - D base (the higher levels' hard, own ones with
  // their slack when in S).
  auto Cz = sq_cz_.topLeftCorner(rows, nz);
  Cz.noalias() = d_all_.topRows(rows) * Z;
  auto dz = sq_dz_.head(rows);
  dz.noalias() = d_all_.topRows(rows) * base;
  dz = f_fold_.head(rows) - dz;
  // A row whose normal is orthogonal to range(Z) (up to round-off) cannot be moved by z: its
  // z-part is round-off, zero it so it is not mistaken for a direction. If it is violated at the
  // base point, no z can fix it: the QP is infeasible (the base of an unverified level).
  const double dep_tol = settings_.qp.dependence_tolerance;
  const double base_norm = base.norm();
  for (int i = 0; i < hard_rows; ++i) {
    if (Cz.row(i).norm() > dep_tol * d_norms_(i)) continue;
    Cz.row(i).setZero();
    const double tol =
        settings_.qp.feasibility_tolerance * (std::abs(f_fold_(i)) + d_norms_(i) * base_norm);
    if (dz(i) < -tol) {
      dg.solve_time_us += microsecondsSince(start);
      return QpStatus::Infeasible;
    }
    dz(i) = std::max(dz(i), 0.0);
  }
  // Tolerances on the scale of the rows and bounds the reduced ones were computed from.
  auto scale_all = sq_scale_all_.head(rows);
  scale_all = f_fold_.head(rows).cwiseAbs() + base_norm * d_norms_.head(rows);

  // The slack set S starts from the own rows that needed a slack last time; the warm start of the
  // first round maps last time's active rows to this QP's row indices (own rows outside S are
  // not in it).
  slack_rows_.clear();
  slack_pos_.head(l).setConstant(-1);
  const std::span<const int> warm =
      settings_.warm_start ? std::span<const int>(warm_slack_[p]) : std::span<const int>();
  const auto addSlackRow = [&](int i) {
    slack_pos_(i) = static_cast<int>(slack_rows_.size());
    slack_rows_.push_back(i);
  };
  for (const int id : warm) {
    const int i = id - hard_rows;
    if (i >= 0 && i < l && slack_pos_(i) < 0) addSlackRow(i);
  }
  sq_warm_.clear();
  for (const int id : warm) {
    if (id < hard_rows) {
      sq_warm_.push_back(id);
    } else if (id < rows) {
      sq_warm_.push_back(hard_rows + slack_pos_(id - hard_rows));
    }
  }
  // Rounds: solve with slacks on S only, the other own rows left out (a relaxation); if none of
  // them is violated at its optimum, that point with w = 0 on them is optimal for the full slack
  // problem. Otherwise the most violated rows (kSlackRowsPerRound of them) join S and the next
  // round starts from this round's active set. S grows every round, so there are at most l + 1
  // rounds, and every round after the first needs at least one iteration (a violated row must
  // enter): the budget bounds them.
  QpStatus st = QpStatus::Solved;
  const double tol = settings_.qp.feasibility_tolerance;
  bool round_ran = false;  // slack_qp_ holds a round of this QP (its active set is the warm start)
  while (true) {
    // Every round refactorises its QP, so each costs budget even without a step; with nothing left
    // the next round is not started and sq_warm_ (the last round's active set) is kept.
    if (budget_left_ <= 0) {
      st = QpStatus::BudgetExhausted;
      break;
    }
    st = solveSlackRound(p, nz);
    round_ran = true;
    if (st != QpStatus::Solved) break;
    const auto x = slack_qp_.x();
    const double x_norm = x.norm();
    auto viol = sq_viol_.head(l);
    viol.noalias() = Cz.bottomRows(l) * x.head(nz);
    viol -= dz.tail(l);
    // Violations scaled by the row norms (as the dual method prices them); rows in S and rows
    // within tolerance do not count.
    for (int i = 0; i < l; ++i) {
      const int row = hard_rows + i;
      const bool violated =
          slack_pos_(i) < 0 && viol(i) > tol * (scale_all(row) + d_norms_(row) * x_norm);
      viol(i) = violated ? viol(i) / std::max(d_norms_(row), kTiny) : 0.0;
    }
    int added = 0;
    for (; added < kSlackRowsPerRound; ++added) {
      int worst = -1;
      double worst_score = 0.0;
      for (int i = 0; i < l; ++i) {
        if (viol(i) > worst_score) {
          worst_score = viol(i);
          worst = i;
        }
      }
      if (worst < 0) break;
      addSlackRow(worst);
      viol(worst) = 0.0;
    }
    if (added == 0) break;
    const auto active = slack_qp_.activeSet();
    sq_warm_.assign(active.begin(), active.end());
  }
  dg.slack_rows = static_cast<int>(slack_rows_.size());
  if (st == QpStatus::Solved || st == QpStatus::BudgetExhausted) {
    // Also where the budget stopped the QP: the next solve continues from there rather than from
    // nothing, so a run of infeasible ticks converges over a few ticks even when one tick's
    // budget is too small. Capacity was reserved in setup(): no reallocation.
    warm_slack_[p].clear();
    const std::span<const int> active =
        round_ran ? slack_qp_.activeSet() : std::span<const int>(sq_warm_);
    for (const int c : active) {
      warm_slack_[p].push_back(c < hard_rows ? c : hard_rows + slack_rows_[c - hard_rows]);
    }
  }
  if (st == QpStatus::Solved) {
    y_qp_ = base;
    y_qp_.noalias() += Z * slack_qp_.x().head(nz);
  }
  dg.solve_time_us += microsecondsSince(start);
  return st;
}

QpStatus HqpSolver::solveSlackRound(int p, int nz) {
  const int hard_rows = ineq_offset_[p];
  const int s = static_cast<int>(slack_rows_.size());
  const int nx = nz + s;
  const int rows = hard_rows + s;
  // Variables [z (nz); w_S (s)]: H = blockdiag(H_z, 2 I), g = [g_z; 0]. The bounds w >= 0 are left
  // out: they are implied at the optimum (w_i = max(0, D_i y - f_i)).
  auto H = sq_h_.topLeftCorner(nx, nx);
  H.setZero();
  H.topLeftCorner(nz, nz) = sq_hz_.topLeftCorner(nz, nz);
  H.diagonal().tail(s).setConstant(2.0);
  auto g = sq_g_.head(nx);
  g.head(nz) = sq_gz_.head(nz);
  g.tail(s).setZero();
  // Rows: the higher levels' D_h Z z <= f_h - D_h base, then D_i Z z - w_i <= f_i - D_i base for
  // i in S.
  auto C = sq_c_.topLeftCorner(rows, nx);
  C.setZero();
  C.topLeftCorner(hard_rows, nz) = sq_cz_.topLeftCorner(hard_rows, nz);
  auto d = sq_d_.head(rows);
  auto norms = sq_norms_.head(rows);
  auto scale = sq_scale_.head(rows);
  d.head(hard_rows) = sq_dz_.head(hard_rows);
  norms.head(hard_rows) = d_norms_.head(hard_rows);
  scale.head(hard_rows) = sq_scale_all_.head(hard_rows);
  for (int k = 0; k < s; ++k) {
    const int row = hard_rows + slack_rows_[k];
    C.row(hard_rows + k).head(nz) = sq_cz_.row(row).head(nz);
    C(hard_rows + k, nz + k) = -1.0;
    d(hard_rows + k) = sq_dz_(row);
    norms(hard_rows + k) = d_norms_(row);
    scale(hard_rows + k) = sq_scale_all_(row);
  }
  // What is left of the budget caps the steps (one unit is kept for the round's factorisation)
  // and, separately, the proximal rounds (each a warm start on that factorisation), so a round
  // may overrun what is left by its proximal rounds, never by more than that. The Tikhonov term
  // keeps the slack QPs definite: the soak's slowest ticks needed no proximal round.
  slack_qp_.settings() = settings_.qp;
  const int cap = std::min(settings_.qp.max_iterations, budget_left_ - 1);
  const int round_cap = std::min(settings_.qp.max_proximal_rounds, budget_left_);
  slack_qp_.settings().max_iterations = cap;
  slack_qp_.settings().max_proximal_rounds = round_cap;
  const QpStatus st = slack_qp_.solve(H, g, sq_a_.topLeftCorner(0, nx), sq_b_.head(0), C, d,
                                      sq_warm_, QpRowScales{norms, scale});
  const int iterations = slack_qp_.iterations();
  const int rounds = slack_qp_.proximalRounds();
  const bool capped = st == QpStatus::MaxIterations &&
                      ((cap < settings_.qp.max_iterations && iterations >= cap) ||
                       (round_cap < settings_.qp.max_proximal_rounds && rounds >= round_cap));
  // One unit for the factorisation, one per proximal round after the first, one per step.
  return spend(p, st, 1 + std::max(0, rounds - 1) + iterations, capped);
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
  projection_.settings().feasibility_tolerance = settings_.qp.feasibility_tolerance;
  projection_.settings().dependence_tolerance = settings_.qp.dependence_tolerance;
  status_ = QpStatus::Solved;
  budget_left_ = std::max(0, settings_.iteration_budget);
  std::fill(slack_now_.begin(), slack_now_.end(), 0);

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
  // contains every higher level's rows and lies in their least-squares sets): the first level
  // from the top whose hard QP is infeasible is the one that needs slacks, and its slack QP is
  // feasible because the level above it is. Solve it, fold its slacks, repeat below it.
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
    // Find the first level whose hard problem is infeasible, in [first, end), and solve its slack
    // QP. With a hint (h: the first level at or below `verified` that needed a slack QP in the
    // previous solve), the hard QP at h goes first: feasible, the search continues below h;
    // infeasible, h's slack QP is tried at once, and it is feasible exactly when every level above
    // h is, which makes h the first infeasible level. Without a hint the bottom hard QP goes
    // first, as most ticks are feasible. The level found is the same either way: the answer does
    // not depend on the hint.
    int hint = -1;
    for (int p = verified; p <= last && hint < 0 && settings_.warm_start; ++p) {
      if (slack_last_[p]) hint = p;
    }
    const auto slackQpAt = [&](int j) {
      // The base point only has to lie in the least-squares set of the level above.
      if (j == verified) return solveSlackQp(j, levels[j], y_base_);
      chainPoint(j - 1, y_ls_);
      return solveSlackQp(j, levels[j], y_ls_);
    };
    int first = verified, end = last + 1;
    int solved = verified;  // the level whose QP is solved (or failed) in this round
    bool searched = false;  // the slack QP of `solved` was already tried
    QpStatus st = QpStatus::Solved;
    if (hint >= 0) {
      chainPoint(hint, y_ls_);
      st = solveHardQp(hint, y_ls_);
      if (st == QpStatus::Solved) {
        first = hint + 1;
      } else if (st == QpStatus::Infeasible) {
        solved = hint;
        st = slackQpAt(hint);
        searched = st != QpStatus::Infeasible;
        if (!searched) {  // a level above the hint is infeasible now
          end = hint;
          st = QpStatus::Solved;
        }
      }
    } else {
      chainPoint(last, y_ls_);
      st = solveHardQp(last, y_ls_);
      if (st == QpStatus::Solved) {
        y_base_ = y_qp_;
        break;
      }
      if (st == QpStatus::Infeasible) {
        end = last;
        st = QpStatus::Solved;
      }
    }
    if (st == QpStatus::Solved && !searched) {
      // Hard QPs from the top: projections (identity Hessian over the null space), far cheaper
      // than slack QPs.
      for (solved = first; solved < end; ++solved) {
        chainPoint(solved, y_ls_);
        st = solveHardQp(solved, y_ls_);
        if (st != QpStatus::Solved) break;
      }
      if (st == QpStatus::Solved && end > last) {  // every level's hard problem is feasible
        y_base_ = y_qp_;
        break;
      }
      // Infeasible at `solved`; or none in [first, end) is, and `end` is known to be.
      if (st == QpStatus::Solved || st == QpStatus::Infeasible) {
        st = slackQpAt(solved);
        // Where the budget stopped it too: the level is infeasible, the hint holds.
        if (st == QpStatus::Solved || st == QpStatus::BudgetExhausted) slack_now_[solved] = 1;
      }
    } else if (searched) {
      slack_now_[solved] = 1;
    }
    if (st != QpStatus::Solved) {
      // A QP failed (the iteration budget or cap, or numerically infeasible where it cannot be):
      // return y_base_, the last point optimal for the levels above `verified`. Whichever QP
      // failed, no level from `verified` on is solved at that point.
      for (int p = verified; p < num_levels; ++p) diagnostics_[p].status = st;
      status_ = st;
      known_rows_ = 0;
      break;
    }
    y_base_ = y_qp_;
    foldBounds(solved, y_base_);
    verified = solved + 1;
  }
  y_ = y_base_;
  std::swap(slack_last_, slack_now_);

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
