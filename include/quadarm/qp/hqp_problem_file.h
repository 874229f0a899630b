#pragma once
// HQP problem files: a plain-text form of a hierarchy of Tasks, written at full double precision
// (the shortest decimal form that reads back to the same bits), so that a failing control tick can
// be saved, reproduced with `hqp_solve FILE`, and fed to other solvers. docs/hqp.md gives the
// format; in short:
//
//   quadarm-hqp 1
//   vars <n>
//   levels <N>
//   level "<name>" eq <m> ineq <l>
//   eq "<label>" <b_i> <A_i1> ... <A_in>        (m lines)
//   ineq "<label>" <f_i> <D_i1> ... <D_in>      (l lines)
//   ...                                          (N level blocks)
//   end
//
// '#' starts a comment outside quotes. Reading and writing allocate (they are not for the tick).
#include <iosfwd>
#include <string>
#include <vector>

#include "quadarm/qp/task.h"

namespace quadarm::qp {

struct HqpProblem {
  int num_vars = 0;
  std::vector<Task> levels;
};

// Throws std::invalid_argument if a task's dimensions do not match num_vars or its labels.
void writeHqpProblem(std::ostream& out, const HqpProblem& problem);
// Throws std::runtime_error if the file cannot be written.
void writeHqpProblemFile(const std::string& path, const HqpProblem& problem);

// Throws std::runtime_error naming the source, the line, what was expected and what was found.
// Labels that are all empty in a part come back as an empty label vector.
HqpProblem readHqpProblem(std::istream& in, const std::string& source_name);
HqpProblem readHqpProblemFile(const std::string& path);

}  // namespace quadarm::qp
