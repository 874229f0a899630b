#include "quadarm/qp/null_space_cascade.h"

#include <algorithm>
#include <cmath>

#include "quadarm/qp/householder_kernels.h"

namespace quadarm::qp {

void NullSpaceCascade::setup(int num_vars, const std::vector<int>& eq_rows) {
  n_ = num_vars;
  levels_.assign(eq_rows.size(), Level{});
  col_offset_.assign(eq_rows.size(), 0);
  cols_after_.assign(eq_rows.size(), 0);
  int cols = 0;
  for (std::size_t p = 0; p < eq_rows.size(); ++p) {
    Level& L = levels_[p];
    L.m = eq_rows[p];
    L.formed = p > 0 && 2 * L.m >= n_;
    L.mt.setZero(n_, L.m);
    L.qrs.clear();
    if (L.m > 0) {
      L.qrs.reserve(n_ + 1);
      for (int nz = 0; nz <= n_; ++nz) {
        L.qrs.emplace_back(nz, L.m);
        if (nz > 0) L.qrs.back().compute(Eigen::MatrixXd::Zero(nz, L.m));
      }
    }
    L.lt.setZero(L.m, L.m);
    L.ls_qr = Eigen::HouseholderQR<Eigen::MatrixXd>(L.m, L.m);
    L.c.setZero(L.m);
    // Factorise once so that every internal buffer has its final size.
    if (L.m > 0) L.ls_qr.compute(L.lt);
    col_offset_[p] = cols;
    if (!L.formed) cols += L.m;
    cols_after_[p] = cols;
  }
  stacked_.setZero(n_, cols);
  z_work_.setZero(n_, n_);
  y_work_.setZero(n_);
  last_ = -1;
  end_offset_ = 0;
}

void NullSpaceCascade::factor(std::span<const Task> levels, double rank_threshold) {
  begin(levels);
  for (int p = 0; p < numLevels(); ++p) factorLevel(p, levels[p], rank_threshold);
}

void NullSpaceCascade::begin(std::span<const Task> levels) {
  for (int p = 0; p < numLevels(); ++p) {
    Level& L = levels_[p];
    L.A = &levels[p].A;
    if (L.m > 0 && !L.formed) stacked_.middleCols(col_offset_[p], L.m) = levels[p].A.transpose();
  }
  last_ = -1;
  end_offset_ = 0;
}

void NullSpaceCascade::factorLevel(int p, const Task& level, double rank_threshold) {
  Level& L = levels_[p];
  const int c = end_offset_;  // coordinates c.. are the freedom Z_p
  const int nz = n_ - c;
  L.offset = c;
  L.rank = 0;
  if (nz == 0) return;
  last_ = p;
  if (L.m == 0) return;
  // (A_p Z_p)^T in Q-coordinates (nz x m): rows c.. of the transformed A_p^T.
  if (L.formed) {
    basis(p, z_work_);
    L.mt.topRows(nz).noalias() = z_work_.leftCols(nz).transpose() * level.A.transpose();
  } else {
    L.mt.topRows(nz) = stacked_.block(c, col_offset_[p], nz, L.m);
  }
  L.nz = nz;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& decomposition = L.qrs[nz];
  decomposition.compute(L.mt.topRows(nz));
  const auto& qr = decomposition.matrixQR();
  const double threshold = rank_threshold * level.A.rowwise().norm().maxCoeff();
  const int diag = std::min(nz, L.m);
  while (L.rank < diag && std::abs(qr(L.rank, L.rank)) > threshold) ++L.rank;
  const int r = L.rank;
  if (r > 0 && r < L.m) {
    // More rows than rank: the least-squares system is L u ~ c with L = [R11 R12]^T (m x r,
    // full column rank); factorise it once for all steps.
    L.lt.leftCols(r) = qr.topRows(r).transpose();
    L.lt.leftCols(r).triangularView<Eigen::StrictlyUpper>().setZero();
    L.lt.rightCols(L.m - r).setZero();
    L.ls_qr.compute(L.lt);
  }
  // Carry the lower levels' A^T into the new coordinates. The reflectors beyond the rank act
  // inside span(Q_p2) only; they are not needed for a basis of it.
  const int first = cols_after_[p];
  const int rest = static_cast<int>(stacked_.cols()) - first;
  if (rest > 0) {
    for (int k = 0; k < r; ++k) {
      reflectLeft(qr.col(k).segment(k + 1, nz - k - 1), L.qr().hCoeffs()(k),
                  stacked_.block(c + k, first, nz - k, rest));
    }
  }
  end_offset_ = c + r;
}

template <typename Derived>
void NullSpaceCascade::applyLevelReflectors(int j, Eigen::MatrixBase<Derived>& v) const {
  const Level& L = levels_[j];
  if (L.rank == 0) return;
  const auto& qr = L.qr().matrixQR();
  for (int k = L.rank - 1; k >= 0; --k) {
    const int start = L.offset + k;
    const int len = n_ - start;
    reflectLeft(qr.col(k).segment(k + 1, len - 1), L.qr().hCoeffs()(k), v.bottomRows(len));
  }
}

void NullSpaceCascade::basis(int p, Eigen::Ref<Eigen::MatrixXd> out) const {
  const int c = offset(p);
  const int nz = n_ - c;
  auto z = out.leftCols(nz);
  z.topRows(c).setZero();
  z.bottomRows(nz).setIdentity();
  for (int j = std::min(p, numLevels()) - 1; j >= 0; --j) applyLevelReflectors(j, z);
}

void NullSpaceCascade::leastSquaresCoefficients(int p,
                                                const Eigen::Ref<const Eigen::VectorXd>& residual,
                                                Eigen::Ref<Eigen::VectorXd> u_out) {
  Level& L = levels_[p];
  const int r = L.rank;
  if (r == 0) return;
  const auto& qr = L.qr().matrixQR();
  const auto& perm = L.qr().colsPermutation().indices();
  for (int i = 0; i < L.m; ++i) L.c(i) = residual(perm(i));
  auto u = L.c.head(r);
  if (r == L.m) {
    // Square, full rank: R11^T u = P^T r.
    qr.topLeftCorner(r, r).triangularView<Eigen::Upper>().transpose().solveInPlace(u);
  } else {
    const auto& lq = L.ls_qr.matrixQR();
    for (int k = 0; k < r; ++k) {
      reflectLeft(lq.col(k).segment(k + 1, L.m - k - 1), L.ls_qr.hCoeffs()(k), L.c.tail(L.m - k));
    }
    lq.topLeftCorner(r, r).triangularView<Eigen::Upper>().solveInPlace(u);
  }
  // Level p's coordinates in Q: its own reflectors map [u; 0] to Q_p [u; 0], and Q_p's first
  // rank columns are Q's columns c_p.. (the later levels act on later coordinates only).
  u_out.head(r) = u;
}

void NullSpaceCascade::productWithCoordinates(int p, const Eigen::Ref<const Eigen::VectorXd>& x,
                                              Eigen::Ref<Eigen::VectorXd> out) const {
  // Rows [0, c_p) of level p's transformed A_p^T are final once the levels above are factorised:
  // they are (Q^T A_p^T)[0, c_p).
  const int c = offset(p);
  const Level& L = levels_[p];
  if (L.m == 0) return;
  if (L.formed) {
    y_work_.head(c) = x.head(c);
    y_work_.tail(n_ - c).setZero();
    toVariables(p - 1, y_work_);
    out.noalias() = *L.A * y_work_;
    return;
  }
  out.noalias() = stacked_.block(0, col_offset_[p], c, L.m).transpose() * x.head(c);
}

void NullSpaceCascade::toVariables(int p, Eigen::Ref<Eigen::VectorXd> x) const {
  for (int j = std::min(p, numLevels() - 1); j >= 0; --j) applyLevelReflectors(j, x);
}

}  // namespace quadarm::qp
