// Problem files: bit-exact round trips, readable errors, and the hqp_solve tool on a written file.
#include "quadarm/qp/hqp_problem_file.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "quadarm/qp/hqp.h"
#include "random_problems.h"

namespace quadarm::qp {
namespace {

using test::Rng;

// An empty matrix has a null data(), and memcmp on a null pointer is undefined even for 0 bytes
// (UBSan reports it): compare only when there is something to compare.
bool sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
}

bool sameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
}

// Doubles with arbitrary bit patterns (all finite), plus the awkward ones.
HqpProblem awkwardProblem(unsigned seed) {
  Rng rng(seed);
  std::mt19937_64 bits(seed);
  test::HierarchyOptions opt;
  opt.n = 7;
  opt.levels = 4;
  HqpProblem p;
  p.num_vars = opt.n;
  p.levels = test::randomHierarchy(rng, opt);
  const double specials[] = {-0.0,
                             0.1,
                             1.0 / 3.0,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::epsilon(),
                             -1e-300,
                             123456789012345678.0};
  int k = 0;
  for (Task& t : p.levels) {
    for (Eigen::Index i = 0; i < t.A.size(); ++i) {
      double v;
      do {
        const std::uint64_t u = bits();
        std::memcpy(&v, &u, sizeof(v));
      } while (!std::isfinite(v));
      t.A.data()[i] = (i % 3 == 0) ? specials[k++ % 10] : v;
    }
    if (t.D.size() > 0) t.D(0, 0) = specials[k++ % 10];
    if (t.b.size() > 0) t.b(0) = specials[k++ % 10];
    if (t.f.size() > 0) t.f(t.f.size() - 1) = std::numeric_limits<double>::infinity();
  }
  p.levels[0].name = "dynamics \"and\" contacts \\ with\nnewline";
  p.levels[1].name = "";
  for (int i = 0; i < p.levels[0].A.rows(); ++i) {
    p.levels[0].row_labels_eq.push_back(i == 1 ? "" : "row " + std::to_string(i) + " \"q\"");
  }
  return p;
}

TEST(HqpProblemFile, RoundTripIsBitExact) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const HqpProblem p = awkwardProblem(seed);
    std::stringstream file;
    writeHqpProblem(file, p);
    const HqpProblem q = readHqpProblem(file, "memory");
    ASSERT_EQ(q.num_vars, p.num_vars);
    ASSERT_EQ(q.levels.size(), p.levels.size());
    for (std::size_t l = 0; l < p.levels.size(); ++l) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " level " + std::to_string(l));
      EXPECT_EQ(q.levels[l].name, p.levels[l].name);
      EXPECT_TRUE(sameBits(q.levels[l].A, p.levels[l].A));
      EXPECT_TRUE(sameBits(q.levels[l].b, p.levels[l].b));
      EXPECT_TRUE(sameBits(q.levels[l].D, p.levels[l].D));
      EXPECT_TRUE(sameBits(q.levels[l].f, p.levels[l].f));
      EXPECT_EQ(q.levels[l].row_labels_eq, p.levels[l].row_labels_eq);
      EXPECT_EQ(q.levels[l].row_labels_ineq, p.levels[l].row_labels_ineq);
    }
    // Writing the read problem gives the same text.
    std::stringstream again;
    writeHqpProblem(again, q);
    EXPECT_EQ(again.str(), file.str());
  }
}

TEST(HqpProblemFile, ReadErrorsNameTheLineAndWhatWasExpected) {
  const auto message = [](const std::string& text) {
    std::istringstream in(text);
    try {
      readHqpProblem(in, "bad.hqp");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("not-a-problem 1\n"),
            "bad.hqp:1: expected 'quadarm-hqp', found 'not-a-problem'");
  EXPECT_EQ(message("quadarm-hqp 2\n"), "bad.hqp:1: expected format version 1, found '2'");
  EXPECT_EQ(message("quadarm-hqp 1\nvars -3\n"),
            "bad.hqp:2: expected the number of variables, found '-3'");
  EXPECT_EQ(message("quadarm-hqp 1\nvars 2\nlevels 1\nlevel \"a\" eq 1 ineq 0\neq \"r\" 1 2 x\n"),
            "bad.hqp:5: expected a number in a 'eq' row, found 'x'");
  EXPECT_EQ(message("quadarm-hqp 1\nvars 2\nlevels 1\nlevel \"a\" eq 1 ineq 0\neq \"r\" 1 2\n"),
            "bad.hqp:6: expected a number in a 'eq' row, found the end of the file");
  EXPECT_EQ(message("quadarm-hqp 1\nvars 1\nlevels 1\nlevel \"a\" eq 0 ineq 0\nend\nextra\n"),
            "bad.hqp:6: expected the end of the file after 'end', found 'extra'");
  EXPECT_EQ(message("# comment\nquadarm-hqp 1 # more\nvars 1\nlevels 1\nlevel \"a\" eq 0 ineq 1\n"
                    "ineq \"\" +1.5 -2e0\nend\n"),
            "no error");
  EXPECT_THROW(readHqpProblemFile("/nonexistent/problem.hqp"), std::runtime_error);
}

TEST(HqpProblemFile, WriterRejectsMismatchedTasks) {
  HqpProblem p;
  p.num_vars = 3;
  Task t;
  t.A = Eigen::MatrixXd::Ones(2, 4);
  t.b = Eigen::VectorXd::Ones(2);
  p.levels.push_back(t);
  std::ostringstream out;
  EXPECT_THROW(writeHqpProblem(out, p), std::invalid_argument);
}

TEST(HqpSolveTool, SolvesAWrittenFileLikeTheLibrary) {
  Rng rng(77);
  HqpProblem p;
  p.num_vars = 36;
  p.levels = test::robotShapedHierarchy(rng, false);
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("hqp_solve_test_" + std::to_string(::getpid()) + ".hqp");
  writeHqpProblemFile(path.string(), p);

  HqpSolver solver;
  solver.setup(36, test::shapesOf(p.levels));
  solver.settings().iteration_budget = std::numeric_limits<int>::max();  // hqp_solve's default
  ASSERT_EQ(solver.solve(p.levels), QpStatus::Solved);

  const std::string command = std::string(QUADARM_HQP_SOLVE) + " " + path.string() + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int exit_status = ::pclose(pipe);
  std::filesystem::remove(path);
  EXPECT_EQ(WEXITSTATUS(exit_status), 0) << output;

  std::istringstream lines(output);
  std::string line;
  std::vector<std::string> level_lines;
  Eigen::VectorXd y(0);
  std::string status;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "status") words >> status;
    if (key == "level") level_lines.push_back(line);
    if (key == "y") {
      std::vector<double> values;
      double v;
      while (words >> v) values.push_back(v);
      y = Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
    }
  }
  EXPECT_EQ(status, "Solved");
  ASSERT_EQ(y.size(), 36);
  // The tool is the Release build of the same code; the tests use a checked build of it.
  EXPECT_LE((y - solver.solution()).norm(), 1e-12 * (1.0 + y.norm()));
  ASSERT_EQ(level_lines.size(), 4u);
  EXPECT_NE(level_lines[0].find("\"dynamics, contacts, limits\" Solved"), std::string::npos);
  EXPECT_NE(level_lines[3].find("Solved"), std::string::npos);

  // A missing file is a usage error (exit code 2) with a message.
  FILE* bad = ::popen((std::string(QUADARM_HQP_SOLVE) + " /nonexistent.hqp 2>&1").c_str(), "r");
  ASSERT_NE(bad, nullptr);
  std::string message;
  while (std::fgets(buffer, sizeof(buffer), bad) != nullptr) message += buffer;
  EXPECT_EQ(WEXITSTATUS(::pclose(bad)), 2);
  EXPECT_EQ(message,
            "hqp_solve: /nonexistent.hqp: expected a regular HQP problem file, found no file\n");
}

}  // namespace
}  // namespace quadarm::qp
