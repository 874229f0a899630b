#pragma once
// The equality part of the null-space cascade, for all levels at once, in factored form.
//
// Level p (A_p: m_p x n) works in the freedom Z_p (n x nz_p, orthonormal) left by the levels
// above; with a column-pivoted Householder QR (Eigen::ColPivHouseholderQR) of (A_p Z_p)^T:
//
//   (A_p Z_p)^T P = Q_p [R11 R12; 0 R22],   rank r_p = #{i : |R_ii| > threshold_p},  R22 dropped,
//   Z_{p+1} = Z_p Q_p2                       (Q_p2: the last nz_p - r_p columns of Q_p)
//
// Z_p is never formed level by level: with c_p = r_0 + ... + r_{p-1}, every Z_p is the trailing
// n - c_p columns of one orthogonal matrix Q = (all reflectors of all levels, level p's acting on
// coordinates c_p..n-1), and (A_p Z_p)^T is obtained by applying the higher levels' reflectors to
// A_p^T as in one Householder QR of [A_0^T ... A_{N-1}^T] with pivoting restricted to each level.
// This costs about half of forming each Z_p and each product A_p Z_p explicitly (levels with as
// many rows as half the variables are the exception: for them Z_p is formed). Not an SVD: the
// pivoted QR reveals the rank of these small matrices reliably and costs a fraction.
//
// The factorisation depends on the A_p only; the least-squares steps for any residuals follow
// cheaply in the coordinates of Q. Every QR runs on a decomposition object made in setup() for its
// exact size (one per possible nz), so nothing changes size when the ranks change: after setup(),
// nothing allocates.
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "quadarm/qp/task.h"

namespace quadarm::qp {

class NullSpaceCascade {
 public:
  // n: decision variables; eq_rows: m_p of each level. Allocates.
  void setup(int num_vars, const std::vector<int>& eq_rows);

  // Factorises levels 0..N-1 (levels[p].A: m_p x n, values assumed finite) until no freedom is
  // left. rank_threshold: relative to the largest row norm of each A_p. Allocates nothing.
  void factor(std::span<const Task> levels, double rank_threshold);
  // The same in steps (so that a caller can time each level): begin(), then factorLevel(p) for
  // p = 0, 1, ..., N-1 in order.
  void begin(std::span<const Task> levels);
  void factorLevel(int p, const Task& level, double rank_threshold);

  int numLevels() const { return static_cast<int>(levels_.size()); }
  // Rank of A_p Z_p (0 for the levels after the freedom ran out).
  int rank(int p) const { return levels_[p].rank; }
  // Columns of Z_p (p may be N: the freedom left below the last level).
  int freeBefore(int p) const { return n_ - offset(p); }
  // The last level that had freedom (nz_p > 0) and rows, or -1.
  int lastActiveLevel() const { return last_; }

  // Writes Z_p (n x freeBefore(p)) into the first columns of out (n x >= freeBefore(p)).
  // Allocates nothing; costs about 2 n (n - c_p) c_p multiply-adds.
  void basis(int p, Eigen::Ref<Eigen::MatrixXd> out) const;

  // First coordinate of level p in Q (c_p); offset(N) = c_N.
  int offset(int p) const { return p < numLevels() ? levels_[p].offset : end_offset_; }

  // The least-squares steps in Q-coordinates: level p's step is dy = Q [0_{c_p}; u; 0] with
  // u = argmin |[R11 R12]^T u - P^T r| (rank(p) entries) for the residual r = b_p - A_p y (m_p).
  // Allocates nothing.
  void leastSquaresCoefficients(int p, const Eigen::Ref<const Eigen::VectorXd>& residual,
                                Eigen::Ref<Eigen::VectorXd> u);
  // out = A_p Q x (m_p) for x (n) with nonzeros in coordinates [0, c_p) only: the higher levels'
  // steps seen by level p, c_p m_p multiply-adds. Allocates nothing.
  void productWithCoordinates(int p, const Eigen::Ref<const Eigen::VectorXd>& x,
                              Eigen::Ref<Eigen::VectorXd> out) const;
  // x <- Q x for x (n) with nonzeros in coordinates [0, c_{p+1}) only (reflectors of levels 0..p).
  // Allocates nothing.
  void toVariables(int p, Eigen::Ref<Eigen::VectorXd> x) const;

 private:
  struct Level {
    int m = 0;
    int rank = 0;
    int offset = 0;      // c_p
    int nz = 0;          // columns of Z_p
    Eigen::MatrixXd mt;  // n x m: (A_p Z_p)^T in Q-coordinates (nz rows)
    // One decomposition per possible nz (n + 1 of them, made in setup()): the one in use always
    // has the size of its input, so a change of rank above never reallocates.
    std::vector<Eigen::ColPivHouseholderQR<Eigen::MatrixXd>> qrs;
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr() const { return qrs[nz]; }
    Eigen::MatrixXd lt;                           // m x m: [R11 R12]^T, padded
    Eigen::HouseholderQR<Eigen::MatrixXd> ls_qr;  // of lt, when rank < m
    Eigen::VectorXd c;                            // m
    // A level with many rows (m >= n/2, e.g. a regularisation task on all of y) is not carried
    // through the higher levels' reflectors (that would cost about as much as forming Q^T): its
    // (A_p Z_p)^T is formed from Z_p when its turn comes.
    bool formed = false;
    const Eigen::MatrixXd* A = nullptr;  // the level's A during a factorisation
  };
  // v <- Q_j v, Q_j = the reflectors of level j (acting on coordinates c_j..n-1). v: n x k.
  template <typename Derived>
  void applyLevelReflectors(int j, Eigen::MatrixBase<Derived>& v) const;

  int n_ = 0;
  int last_ = -1;
  int end_offset_ = 0;  // c_N
  std::vector<Level> levels_;
  Eigen::MatrixXd stacked_;         // n x sum(m_p) of the carried levels: their A_p^T, transformed
  std::vector<int> col_offset_;     // first column of a carried level in stacked_
  std::vector<int> cols_after_;     // first column in stacked_ of the carried levels below level p
  Eigen::MatrixXd z_work_;          // n x n: Z_p of a formed level
  mutable Eigen::VectorXd y_work_;  // n
};

}  // namespace quadarm::qp
