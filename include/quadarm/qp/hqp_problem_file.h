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
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "quadarm/qp/task.h"

namespace quadarm::qp {

// The largest problem the reader accepts (and so hqp_solve, which reads through it), each bound
// checked as soon as its count is read, before anything of that size is allocated. The bounds
// follow HqpSolver::setup's memory: per level with m equality rows it keeps a QR factorisation
// for each possible null-space size (n + 1 of them, nz x m each), about n^2 m / 2 doubles, so its
// memory grows as n^2 times the total equality rows (n^3 when they are many). At these maxima
// hqp_solve peaks near 400 MB (measured on random problems at the limits); the robot's problems (36
// variables, 5 levels, 18 equality and about 100 inequality rows) are far inside them. See
// docs/hqp.md.
inline constexpr int kMaxHqpVars = 256;
inline constexpr int kMaxHqpLevels = 16;
inline constexpr int kMaxHqpEqRows = 512;     // summed over the levels
inline constexpr int kMaxHqpIneqRows = 2048;  // summed over the levels
// A file at the maxima above, at full precision, is under 64 MiB.
inline constexpr std::uintmax_t kMaxHqpFileBytes = std::uintmax_t{64} << 20;

struct HqpProblem {
  int num_vars = 0;
  std::vector<Task> levels;
};

// Throws std::invalid_argument if a task's dimensions do not match num_vars or its labels.
void writeHqpProblem(std::ostream& out, const HqpProblem& problem);
// Throws std::runtime_error if the file cannot be written.
void writeHqpProblemFile(const std::string& path, const HqpProblem& problem);

// Throws std::runtime_error naming the source, the line, what was expected and what was found,
// in one line; also for sizes over the maxima above. The file must be a regular file (a FIFO
// would block the reader) of at most kMaxHqpFileBytes.
// Labels that are all empty in a part come back as an empty label vector.
HqpProblem readHqpProblem(std::istream& in, const std::string& source_name);
HqpProblem readHqpProblemFile(const std::string& path);

}  // namespace quadarm::qp
