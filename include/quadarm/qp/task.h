#pragma once
// A task over the decision vector y (n entries): the equality part A y = b, met in the
// least-squares sense, and the inequality part D y <= f, met with the smallest slacks. Either part
// may have zero rows. Tasks of one priority level are stacked into one Task. Weights, if any, live
// outside.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace quadarm::qp {

struct Task {
  std::string name;
  Eigen::MatrixXd A;  // m x n
  Eigen::VectorXd b;  // m
  Eigen::MatrixXd D;  // l x n
  Eigen::VectorXd f;  // l
  // Optional, for diagnostics and problem files: empty, or one label per row.
  std::vector<std::string> row_labels_eq;
  std::vector<std::string> row_labels_ineq;
};

// Rows of one level; fixed between HqpSolver::setup() and the solves.
struct LevelShape {
  int eq_rows = 0;    // m
  int ineq_rows = 0;  // l
};

// Stacks tasks into one level (rows in the given order, labels prefixed with the task names).
// All tasks must have the same number of columns. Allocates the result.
Task stackTasks(const std::string& name, const std::vector<Task>& tasks);

// A Task of the given shape, all zero (n columns). Allocates.
Task zeroTask(const std::string& name, int num_vars, LevelShape shape);

// The shape of a task.
inline LevelShape shapeOf(const Task& task) {
  return {static_cast<int>(task.A.rows()), static_cast<int>(task.D.rows())};
}

}  // namespace quadarm::qp
