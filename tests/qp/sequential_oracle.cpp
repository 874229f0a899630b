#include "sequential_oracle.h"

#include "quadarm/qp/dense_qp.h"

namespace quadarm::qp::test {

SequentialSolution solveSequentially(const std::vector<Task>& levels, int n) {
  SequentialSolution out;
  Eigen::MatrixXd A_hard(0, n);
  Eigen::VectorXd b_hard(0);
  Eigen::MatrixXd D_hard(0, n);
  Eigen::VectorXd f_hard(0);
  out.y = Eigen::VectorXd::Zero(n);
  for (const Task& t : levels) {
    const int m = static_cast<int>(t.A.rows());
    const int l = static_cast<int>(t.D.rows());
    const int nx = n + l;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nx, nx);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(nx);
    if (m > 0) {
      H.topLeftCorner(n, n) = 2.0 * t.A.transpose() * t.A;
      g.head(n) = -2.0 * t.A.transpose() * t.b;
    }
    H.bottomRightCorner(l, l) = 2.0 * Eigen::MatrixXd::Identity(l, l);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(A_hard.rows(), nx);
    A.leftCols(n) = A_hard;
    const int hard = static_cast<int>(D_hard.rows());
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(hard + 2 * l, nx);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(hard + 2 * l);
    C.topLeftCorner(hard, n) = D_hard;
    d.head(hard) = f_hard;
    if (l > 0) {
      C.block(hard, 0, l, n) = t.D;
      C.block(hard, n, l, l) = -Eigen::MatrixXd::Identity(l, l);
      d.segment(hard, l) = t.f;
      C.block(hard + l, n, l, l) = -Eigen::MatrixXd::Identity(l, l);
    }
    DenseQpSolver qp;
    qp.setup(nx, static_cast<int>(A.rows()), static_cast<int>(C.rows()));
    qp.settings().max_proximal_rounds = 2000;
    qp.settings().max_iterations = 100000;
    out.status = qp.solve(H, g, A, b_hard, C, d);
    if (out.status != QpStatus::Solved) return out;
    out.y = qp.x().head(n);
    const Eigen::VectorXd w =
        l > 0 ? Eigen::VectorXd((t.D * out.y - t.f).cwiseMax(0.0)) : Eigen::VectorXd(0);
    out.eq_residual.push_back(m > 0 ? (t.A * out.y - t.b).norm() : 0.0);
    out.slack_norm.push_back(w.norm());
    // Freeze this level's optimal values for the levels below.
    A_hard.conservativeResize(A_hard.rows() + m, n);
    b_hard.conservativeResize(b_hard.size() + m);
    if (m > 0) {
      A_hard.bottomRows(m) = t.A;
      b_hard.tail(m) = t.A * out.y;
    }
    D_hard.conservativeResize(hard + l, n);
    f_hard.conservativeResize(hard + l);
    if (l > 0) {
      D_hard.bottomRows(l) = t.D;
      f_hard.tail(l) = t.f + w;
    }
  }
  return out;
}

}  // namespace quadarm::qp::test
