#include "quadarm/qp/task.h"

#include <stdexcept>

namespace quadarm::qp {
namespace {

void appendLabels(const Task& task, int rows, const std::vector<std::string>& labels,
                  std::vector<std::string>& out) {
  for (int i = 0; i < rows; ++i) {
    const std::string row = labels.empty() ? std::to_string(i) : labels[i];
    out.push_back(task.name.empty() ? row : task.name + "/" + row);
  }
}

}  // namespace

Task stackTasks(const std::string& name, const std::vector<Task>& tasks) {
  Task out;
  out.name = name;
  int n = -1, m = 0, l = 0;
  const auto check = [&](const Task& t, Eigen::Index rows, Eigen::Index cols, std::size_t labels,
                         const char* part) {
    if (rows == 0) return;
    if (n < 0) n = static_cast<int>(cols);
    if (cols != n) {
      throw std::invalid_argument("stackTasks: " + std::string(part) + " of task '" + t.name +
                                  "' has " + std::to_string(cols) + " columns, expected " +
                                  std::to_string(n));
    }
    if (labels != 0 && labels != static_cast<std::size_t>(rows)) {
      throw std::invalid_argument("stackTasks: task '" + t.name + "' has " +
                                  std::to_string(labels) + " " + part + " labels for " +
                                  std::to_string(rows) + " rows");
    }
  };
  for (const Task& t : tasks) {
    check(t, t.A.rows(), t.A.cols(), t.row_labels_eq.size(), "A");
    check(t, t.D.rows(), t.D.cols(), t.row_labels_ineq.size(), "D");
    m += static_cast<int>(t.A.rows());
    l += static_cast<int>(t.D.rows());
  }
  n = std::max(n, 0);
  out.A.setZero(m, n);
  out.b.setZero(m);
  out.D.setZero(l, n);
  out.f.setZero(l);
  int i = 0, j = 0;
  for (const Task& t : tasks) {
    if (t.A.rows() > 0) {
      out.A.middleRows(i, t.A.rows()) = t.A;
      out.b.segment(i, t.A.rows()) = t.b;
    }
    if (t.D.rows() > 0) {
      out.D.middleRows(j, t.D.rows()) = t.D;
      out.f.segment(j, t.D.rows()) = t.f;
    }
    appendLabels(t, static_cast<int>(t.A.rows()), t.row_labels_eq, out.row_labels_eq);
    appendLabels(t, static_cast<int>(t.D.rows()), t.row_labels_ineq, out.row_labels_ineq);
    i += static_cast<int>(t.A.rows());
    j += static_cast<int>(t.D.rows());
  }
  return out;
}

Task zeroTask(const std::string& name, int num_vars, LevelShape shape) {
  Task t;
  t.name = name;
  t.A.setZero(shape.eq_rows, num_vars);
  t.b.setZero(shape.eq_rows);
  t.D.setZero(shape.ineq_rows, num_vars);
  t.f.setZero(shape.ineq_rows);
  return t;
}

}  // namespace quadarm::qp
