// hqp_solve [--cold] [--budget N] FILE: reads an HQP problem file (docs/hqp.md), solves it with
// HqpSolver and prints the solution and, per level, the status, equality residual, slack norm,
// rank and iterations.
// Exit code: 0 when every level is Solved, 1 when the solve is not, 2 on a usage or file error
// (one line on stderr; sizes over the maxima of docs/hqp.md are file errors, refused before any
// allocation), 3 on an internal error (a defect, still reported in one line).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadarm/qp/hqp.h"
#include "quadarm/qp/hqp_problem_file.h"

namespace {

constexpr const char* kUsage =
    "usage: hqp_solve [--cold] [--budget N] FILE\n"
    "  Solves the hierarchical QP in FILE (format: docs/hqp.md) and prints the solution y,\n"
    "  then one line per level: status, |A y - b|, |max(0, D y - f)|, rank, active rows,\n"
    "  iterations, time. --cold: no warm start (it makes no difference on a single solve).\n"
    "  --budget N: at most N active-set iterations in all (HqpSettings::iteration_budget, as in\n"
    "  the controller); without it the solve is not budgeted.\n";

constexpr int kExitBadInput = 2;
constexpr int kExitInternalError = 3;

// One line for stderr: control characters (a newline in a quoted path) become spaces.
std::string oneLine(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return text;
}

int solve(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
  // Nothing escapes as an abort: anything that reaches here is a defect, reported in one line.
  try {
    return solve(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hqp_solve: internal error: %s\n", oneLine(e.what()).c_str());
  } catch (...) {
    std::fprintf(stderr, "hqp_solve: internal error: an unknown exception\n");
  }
  return kExitInternalError;
}

namespace {

int solve(int argc, char** argv) {
  using namespace quadarm::qp;
  std::string path;
  bool cold = false;
  int budget = std::numeric_limits<int>::max();
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cold") == 0) {
      cold = true;
    } else if (std::strcmp(argv[i], "--budget") == 0 && i + 1 < argc) {
      char* end = nullptr;
      const long value = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || value < 0 || value > std::numeric_limits<int>::max()) {
        std::fprintf(stderr, "hqp_solve: --budget expects an iteration count >= 0, got '%s'\n",
                     oneLine(argv[i]).c_str());
        return kExitBadInput;
      }
      budget = static_cast<int>(value);
    } else if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (path.empty()) {
      path = argv[i];
    } else {
      std::fprintf(stderr, "hqp_solve: expected one FILE, found a second argument '%s' (see %s)\n",
                   oneLine(argv[i]).c_str(), "hqp_solve --help");
      return kExitBadInput;
    }
  }
  if (path.empty()) {
    std::fputs("hqp_solve: expected a FILE, found none (see hqp_solve --help)\n", stderr);
    return kExitBadInput;
  }
  HqpProblem problem;
  try {
    // The reader refuses a size over the maxima before allocating it (kMaxHqpVars ... in
    // hqp_problem_file.h), which also bounds the solver's setup below.
    problem = readHqpProblemFile(path);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "hqp_solve: %s\n", oneLine(e.what()).c_str());
    return kExitBadInput;
  }
  if (problem.num_vars < 1 || problem.levels.empty()) {
    std::fprintf(stderr,
                 "hqp_solve: %s: expected at least 1 variable and 1 level, found %d and %zu\n",
                 oneLine(path).c_str(), problem.num_vars, problem.levels.size());
    return kExitBadInput;
  }
  std::vector<LevelShape> shapes;
  for (const Task& t : problem.levels) shapes.push_back(shapeOf(t));
  HqpSolver solver;
  solver.setup(problem.num_vars, shapes);
  solver.settings().warm_start = !cold;
  solver.settings().iteration_budget = budget;
  const HqpStatus status = solver.solve(problem.levels);

  std::printf("status %s\n", toString(status));
  std::printf("vars %d\n", problem.num_vars);
  std::printf("y");
  for (int i = 0; i < problem.num_vars; ++i) std::printf(" %.17g", solver.solution()(i));
  std::printf("\n");
  std::printf(
      "# level name status eq_residual slack_norm rank active iterations time_us slack_qp\n");
  for (std::size_t p = 0; p < problem.levels.size(); ++p) {
    const LevelDiagnostics& dg = solver.diagnostics()[p];
    std::printf("level %zu \"%s\" %s %.17g %.17g %d %d %d %.1f %s\n", p + 1,
                problem.levels[p].name.c_str(), toString(dg.status), dg.eq_residual_norm,
                dg.slack_norm, dg.rank, dg.active_inequalities, dg.iterations, dg.solve_time_us,
                dg.used_slack_qp ? "yes" : "no");
  }
  return status == QpStatus::Solved ? 0 : 1;
}

}  // namespace
