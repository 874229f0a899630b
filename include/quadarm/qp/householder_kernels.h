#pragma once
// Application of one Householder reflection H = I - tau v v^T, v = [1; essential], to a small
// block, written as one dot product and one update per column. For the blocks of the cascade (tens
// of rows, a few columns) this avoids the general matrix-vector and outer-product kernels that
// Eigen's applyHouseholderOnTheLeft() dispatches to, which cost more than the arithmetic at these
// sizes. Allocates nothing.
#include <Eigen/Core>

namespace quadarm::qp {

// B <- H B. B: len x k (any column-major block), essential: len - 1.
template <typename Essential, typename Block>
inline void reflectLeft(const Eigen::MatrixBase<Essential>& essential, double tau, Block&& B) {
  if (tau == 0.0) return;
  const Eigen::Index tail = B.rows() - 1;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    auto col = B.col(j);
    const double s = tau * (col(0) + essential.dot(col.tail(tail)));
    col(0) -= s;
    col.tail(tail) -= s * essential;
  }
}

// B <- B H. B: rows x len (any column-major block), essential: len - 1, work: rows entries.
template <typename Essential, typename Block, typename Work>
inline void reflectRight(const Eigen::MatrixBase<Essential>& essential, double tau, Block&& B,
                         Work&& work) {
  if (tau == 0.0) return;
  // work = B v, then B -= tau work v^T, column by column. Columns where v is exactly zero are
  // left alone (exactly what the arithmetic would do): in the slack QPs most of v is, the slack
  // variables of rows that never entered the active set.
  work = B.col(0);
  for (Eigen::Index j = 1; j < B.cols(); ++j) {
    if (essential(j - 1) != 0.0) work += essential(j - 1) * B.col(j);
  }
  work *= tau;
  B.col(0) -= work;
  for (Eigen::Index j = 1; j < B.cols(); ++j) {
    if (essential(j - 1) != 0.0) B.col(j) -= essential(j - 1) * work;
  }
}

}  // namespace quadarm::qp
