#pragma once
// An independent solution of a task hierarchy, in Kanoun's form (Kanoun et al. 2011): each level
// is one QP over the full decision vector y and its own slacks,
//
//   min_{y, w} |A_p y - b_p|^2 + |w|^2   s.t.  A_j y = A_j y*_j,  D_j y <= f_j + w*_j  (j < p),
//                                              D_p y - w <= f_p,  w >= 0,
//
// solved with DenseQpSolver (singular Hessian: proximal rounds). No null spaces, no folding, no
// shortcuts: the comparison tests the cascade's reductions, not the QP solver.
#include <vector>

#include <Eigen/Core>

#include "quadarm/qp/qp_status.h"
#include "quadarm/qp/task.h"

namespace quadarm::qp::test {

struct SequentialSolution {
  QpStatus status = QpStatus::Solved;
  std::vector<double> eq_residual;  // |A_p y*_p - b_p| per level
  std::vector<double> slack_norm;   // |w*_p| per level
  Eigen::VectorXd y;                // y* of the last level
};

SequentialSolution solveSequentially(const std::vector<Task>& levels, int num_vars);

}  // namespace quadarm::qp::test
