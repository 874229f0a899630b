// Issue 12: a seeded fuzz of the three ways in. Mutations of the shipped scenarios (through
// `quadarm check`, and a sample through `quadarm run`), of the shipped HQP problem files (through
// `hqp_solve`) and of command lines. The oracle is the tools' contract, not a list of answers:
// every case exits 0 or 1 (valid input) or 2 with exactly one line on stderr and nothing on
// stdout (invalid input); never a signal, never a hang (each case has a timeout), never an
// output left behind on exit 2, never an input modified. `run` must agree with `check` on the
// same file. Each test prints its counts by outcome. The seed is fixed, so a failure reproduces;
// QUADARM_FUZZ_SEED=N explores another sequence. QUADARM_FUZZ_CLI and QUADARM_FUZZ_HQP_SOLVE
// point the fuzz at other builds of the tools (an older one, to see what it finds there).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "process.h"

namespace {
namespace fs = std::filesystem;
using quadarm::test::ProcessResult;
using quadarm::test::runProcess;

// Cases per test at scale 1; QUADARM_FUZZ_SCALE (e.g. 0.25) scales them, for builds where each
// process start is slow (the sanitizer run of .ci/run).
constexpr int kScenarioCases = 300;   // through `check`
constexpr int kScenarioRunEvery = 8;  // every 8th scenario case also through `run`
constexpr int kProblemCases = 300;
constexpr int kCommandLineCases = 200;
constexpr int kMinCases = 24;        // enough for both outcomes to occur at any scale
constexpr double kTimeout_s = 20.0;  // the slowest valid case takes well under 1 s

std::string tool(const char* env_name, const char* built) {
  const char* env = std::getenv(env_name);
  return env != nullptr && *env != '\0' ? env : built;
}
const std::string kCli = tool("QUADARM_FUZZ_CLI", QUADARM_CLI);
const std::string kHqpSolve = tool("QUADARM_FUZZ_HQP_SOLVE", QUADARM_HQP_SOLVE);

int scaled(int cases) {
  const char* env = std::getenv("QUADARM_FUZZ_SCALE");
  const double scale = env != nullptr ? std::strtod(env, nullptr) : 1.0;
  return std::max(kMinCases, static_cast<int>(cases * (scale > 0.0 ? scale : 1.0)));
}

unsigned fuzzSeed() {
  const char* env = std::getenv("QUADARM_FUZZ_SEED");
  return env != nullptr ? static_cast<unsigned>(std::strtoul(env, nullptr, 10)) : 12u;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Names and bytes (regular files) or types (anything else) of a directory's entries.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const fs::file_status s = e.symlink_status();
    out[e.path().filename().string()] = fs::is_regular_file(s)
                                            ? readFile(e.path())
                                            : "<type " + std::to_string(int(s.type())) + ">";
  }
  return out;
}

// Counts by outcome; the bad ones must stay 0.
struct Outcomes {
  std::map<std::string, int> count;
  std::vector<std::string> examples;  // the first few bad cases, for the failure message

  void add(const std::string& outcome) { ++count[outcome]; }
  void bad(const std::string& outcome, const std::string& what) {
    add(outcome);
    if (examples.size() < 5) examples.push_back(outcome + ": " + what);
  }
  int of(const std::string& outcome) const {
    const auto it = count.find(outcome);
    return it == count.end() ? 0 : it->second;
  }
  void print(const std::string& title, int cases) const {
    std::cout << "[fuzz] " << title << ": " << cases << " cases;";
    for (const auto& [name, n] : count) std::cout << " " << name << "=" << n;
    std::cout << std::endl;
  }
  // The contract, checked on the totals, with the first offending cases shown.
  void expectContract() const {
    std::string shown;
    for (const std::string& e : examples) shown += "\n  " + e;
    for (const char* bad : {"signal", "timeout", "other_exit", "not_one_line", "output_left",
                            "input_modified", "run_disagrees_with_check"}) {
      EXPECT_EQ(of(bad), 0) << bad << shown;
    }
  }
};

// Classifies one run by the contract. Exit 1 is a valid outcome of run (an expectation failed)
// and of hqp_solve (not solved); `check` has no exit 1, which the scenario test flags itself.
std::string classify(const ProcessResult& r) {
  if (r.timed_out) return "timeout";
  if (r.signal != 0) return "signal";
  if (!r.exited) return "other_exit";
  if (r.exit_code == 0) return "exit0";
  if (r.exit_code == 1) return "exit1";
  if (r.exit_code == 2) {
    return r.out.empty() && quadarm::test::countLines(r.err) == 1 ? "exit2" : "not_one_line";
  }
  return "other_exit";
}

std::string shownResult(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + " signal " + std::to_string(r.signal) +
         (r.timed_out ? " timed out" : "") + ", stderr: " + r.err.substr(0, 300);
}

// ---- mutations ----------------------------------------------------------------------------

class Mutator {
 public:
  explicit Mutator(unsigned seed) : rng_(seed) {}

  int below(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  template <typename T>
  const T& pick(const std::vector<T>& v) {
    return v[below(static_cast<int>(v.size()))];
  }

  std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  static std::string join(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    return out;
  }

  // Positions of the tokens (runs of non-space, non-punctuation characters) of a text.
  std::vector<std::pair<std::size_t, std::size_t>> tokens(const std::string& text,
                                                          const std::string& separators) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && separators.find(text[i]) != std::string::npos) ++i;
      const std::size_t start = i;
      while (i < text.size() && separators.find(text[i]) == std::string::npos) ++i;
      if (i > start) out.emplace_back(start, i - start);
    }
    return out;
  }

  // One of the generic text mutations; `values` are replacements for a token.
  std::string mutateText(std::string text, const std::vector<std::string>& values,
                         const std::string& separators) {
    std::vector<std::string> ls = lines(text);
    switch (below(9)) {
      case 0:
      case 1: {  // replace a token by a special value (the most productive mutation)
        const auto toks = tokens(text, separators);
        if (toks.empty()) return text;
        const auto [pos, len] = pick(toks);
        return text.replace(pos, len, pick(values));
      }
      case 2:  // delete a line
        if (!ls.empty()) ls.erase(ls.begin() + below(int(ls.size())));
        return join(ls);
      case 3:  // duplicate a line (duplicate keys, duplicate rows)
        if (!ls.empty()) {
          const int i = below(int(ls.size()));
          ls.insert(ls.begin() + i, ls[i]);
        }
        return join(ls);
      case 4:  // swap two lines
        if (ls.size() > 1) std::swap(ls[below(int(ls.size()))], ls[below(int(ls.size()))]);
        return join(ls);
      case 5: {  // insert a byte: syntax, a control character, or bytes that are not UTF-8
        static const std::vector<std::string> bytes = {":",    "-",        "{",
                                                       "}",    "[",        "]",
                                                       "\"",   "'",        "#",
                                                       "&",    "*",        "!",
                                                       "|",    ">",        "\t",
                                                       "\n",   " ",        std::string(1, '\0'),
                                                       "\xff", "\xc0\xaf", "\xed\xa0\x80",
                                                       "\x01"};
        text.insert(text.empty() ? 0 : below(int(text.size())), pick(bytes));
        return text;
      }
      case 6:  // truncate
        return text.substr(0, text.empty() ? 0 : below(int(text.size())));
      case 7: {  // change one character of a token (a near-miss key or number)
        const auto toks = tokens(text, separators);
        if (toks.empty()) return text;
        const auto [pos, len] = pick(toks);
        text[pos + below(int(len))] = "azAZ09._-+e"[below(11)];
        return text;
      }
      default:  // indent or dedent a line (moves a key to another map)
        if (!ls.empty()) {
          std::string& l = ls[below(int(ls.size()))];
          if (below(2) == 0)
            l = "  " + l;
          else if (l.rfind("  ", 0) == 0)
            l = l.substr(2);
        }
        return join(ls);
    }
  }

 private:
  std::mt19937 rng_;
};

class FuzzTest : public testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(testing::TempDir()) /
            ("fuzz_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    in_ = root_ / "in";
    out_ = root_ / "out";
    fs::create_directories(in_ / "adir");
    fs::create_directories(out_);
    // Special paths the mutations use as values: each must be refused, never opened.
    ASSERT_EQ(::mkfifo((in_ / "fifo").c_str(), 0600), 0);
    fs::create_symlink(in_ / "loop_b", in_ / "loop_a");
    fs::create_symlink(in_ / "loop_a", in_ / "loop_b");
    models_before_ = modelsSnapshot();
  }
  void TearDown() override {
    // The shipped inputs (models, scenarios, problem files) are never modified by any case.
    EXPECT_EQ(modelsSnapshot(), models_before_) << "a shipped input file was modified";
    fs::remove_all(root_);
  }

  static std::map<std::string, std::string> modelsSnapshot() {
    std::map<std::string, std::string> all;
    for (const char* dir : {"models", "models/scenes", "scenarios", "tests/qp/data"}) {
      for (const auto& [name, bytes] : snapshot(fs::path(QUADARM_SOURCE_DIR) / dir)) {
        all[std::string(dir) + "/" + name] = bytes;
      }
    }
    return all;
  }

  // Paths as mutation values: valid ones and every kind that must be refused.
  std::vector<std::string> specialPaths() const {
    return {(in_ / "fifo").string(),
            (in_ / "loop_a").string(),
            (in_ / "adir").string(),
            std::string(300, 'x'),
            "/dev/null",
            "/dev/zero",
            "/nonexistent/x.xml",
            "../quadarm.xml",
            "flat",
            (in_ / "case.yaml").string()};
  }

  // Runs one case; on exit 2 nothing may be left in out/, and in/ must be as it was.
  ProcessResult runCase(const std::vector<std::string>& argv, Outcomes& outcomes,
                        std::string* outcome_out = nullptr) {
    const auto in_before = snapshot(in_);
    // In out/: relative output paths among the mutations land there, and are checked.
    const ProcessResult r = runProcess(argv, kTimeout_s, out_.string());
    std::string outcome = classify(r);
    std::string args;
    for (const std::string& a : argv) args.append(" '").append(a, 0, 60).append("'");
    if (outcome == "exit2" && !fs::is_empty(out_)) outcome = "output_left";
    if (snapshot(in_) != in_before) outcome = "input_modified";
    if (outcome.rfind("exit", 0) == 0) {
      outcomes.add(outcome);
    } else {
      outcomes.bad(outcome, args + ": " + shownResult(r));
    }
    // Valid runs may write outputs (and dumps into in/adir); start each case clean.
    fs::remove_all(out_);
    fs::create_directories(out_);
    for (const auto& e : fs::directory_iterator(in_ / "adir")) fs::remove_all(e.path());
    if (outcome_out != nullptr) *outcome_out = outcome;
    return r;
  }

  fs::path root_, in_, out_;
  std::map<std::string, std::string> models_before_;
};

const std::vector<std::string> kScenarioValues = {"nan",        ".nan",        "-.inf",
                                                  "1e308",      "-1",          "0",
                                                  "1e-300",     "500.0000001", "1e9",
                                                  "0x10",       "abc",         "\"\"",
                                                  "[1, 2]",     "{a: 1}",      "true",
                                                  "~",          "2000",        "3600.1",
                                                  "250",        "0.002",       "0.05",
                                                  "*undefined", "&a 1",        "!!binary x",
                                                  "wbc",        "stand",       "manipulation",
                                                  "trunk",      "fall_reason", "scenario",
                                                  "fell",       "{equals: 0}", "{max: 1, min: 0}",
                                                  "\"\\xff\"",  "---",         "format_version",
                                                  "duration_s"};

TEST_F(FuzzTest, Scenarios) {
  std::vector<std::string> seeds;
  for (const auto& e : fs::directory_iterator(fs::path(QUADARM_SOURCE_DIR) / "scenarios")) {
    seeds.push_back(readFile(e.path()));
  }
  ASSERT_GE(seeds.size(), 4u);
  std::vector<std::string> values = kScenarioValues;
  for (const std::string& p : specialPaths()) values.push_back(p);
  Mutator mutate(fuzzSeed());
  Outcomes check_outcomes, run_outcomes;
  const fs::path scenario = in_ / "case.yaml";
  const int cases = scaled(kScenarioCases);
  for (int c = 0; c < cases; ++c) {
    std::string text = mutate.pick(seeds);
    const int mutations = 1 + mutate.below(3);
    for (int k = 0; k < mutations; ++k) text = mutate.mutateText(text, values, " \t\n:,[]{}");
    writeFile(scenario, text);
    std::string checked;
    const ProcessResult chk = runCase({kCli, "check", scenario.string()}, check_outcomes, &checked);
    if (checked == "exit1") check_outcomes.bad("other_exit", "check exited 1");
    if (c % kScenarioRunEvery != 0) continue;
    // The same file through `run`, short: it must agree with `check`. A valid file may still be
    // refused by run for --duration (shorter than a period at a low control rate).
    std::string ran;
    const ProcessResult run =
        runCase({kCli, "run", scenario.string(), "--duration", "0.02", "--metrics",
                 (out_ / "m.json").string(), "--log", (out_ / "log.csv").string()},
                run_outcomes, &ran);
    const bool agree = checked == "exit0"
                           ? (ran == "exit0" || ran == "exit1" ||
                              (ran == "exit2" && run.err.find("--duration") != std::string::npos))
                           : (checked != "exit2" || (ran == "exit2" && run.err == chk.err));
    if (!agree) {
      run_outcomes.bad("run_disagrees_with_check",
                       "check: " + shownResult(chk) + " / run: " + shownResult(run));
    }
  }
  check_outcomes.print("scenarios via check", cases);
  run_outcomes.print("scenarios via run --duration 0.02", (cases - 1) / kScenarioRunEvery + 1);
  check_outcomes.expectContract();
  run_outcomes.expectContract();
  // Both kinds occur, or the fuzz tested only one side of the contract.
  EXPECT_GT(check_outcomes.of("exit0"), 0);
  EXPECT_GT(check_outcomes.of("exit2"), 0);
  EXPECT_GT(run_outcomes.of("exit0") + run_outcomes.of("exit1"), 0);
}

TEST_F(FuzzTest, ProblemFiles) {
  std::vector<std::string> seeds;
  for (const auto& e :
       fs::directory_iterator(fs::path(QUADARM_SOURCE_DIR) / "tests" / "qp" / "data")) {
    seeds.push_back(readFile(e.path()));
  }
  ASSERT_GE(seeds.size(), 2u);
  std::vector<std::string> values = {
      "nan",        "inf",        "-inf",       "-0",          "1e308", "1e-320",     "1e999",
      "abc",        "\"\"",       "\"",         "0x1p3",       "0",     "1",          "-1",
      "35",         "37",         "255",        "256",         "257",   "1000",       "10000",
      "1000000000", "2147483647", "2147483648", "99999999999", "eq",    "ineq",       "level",
      "end",        "vars",       "levels",     "quadarm-hqp", "#",     "\"a\\\"b\"", "\"\\n\""};
  for (const std::string& p : specialPaths()) values.push_back(p);
  Mutator mutate(fuzzSeed() + 1);
  Outcomes outcomes;
  const fs::path problem = in_ / "case.hqp";
  const int cases = scaled(kProblemCases);
  for (int c = 0; c < cases; ++c) {
    std::string text = mutate.pick(seeds);
    const int mutations = 1 + mutate.below(3);
    for (int k = 0; k < mutations; ++k) text = mutate.mutateText(text, values, " \t\n");
    writeFile(problem, text);
    runCase({kHqpSolve, problem.string()}, outcomes);
  }
  outcomes.print("problem files via hqp_solve", cases);
  outcomes.expectContract();
  EXPECT_GT(outcomes.of("exit0") + outcomes.of("exit1"), 0);
  EXPECT_GT(outcomes.of("exit2"), 0);
}

TEST_F(FuzzTest, CommandLines) {
  // A short stand scenario and a short whole-body one (which --dump-hqp needs), so that every
  // valid command line runs quickly: no --duration value below makes a run long.
  const std::string stand = (in_ / "stand.yaml").string();
  const std::string wbc = (in_ / "wbc.yaml").string();
  writeFile(stand, "format_version: 1\nscene: flat\nduration_s: 0.02\nexpect: {fell: false}\n");
  writeFile(wbc,
            "format_version: 1\nscene: flat\nduration_s: 0.02\ninitial: {mode: manipulation}\n"
            "controller: {type: wbc}\nexpect: {fell: true}\n");  // exit 1: the robot stands
  const std::string model = std::string(QUADARM_SOURCE_DIR) + "/models/quadarm.xml";
  const std::string m = (out_ / "m.json").string(), l = (out_ / "log.csv").string(),
                    d = (out_ / "dumps").string();
  const std::vector<std::vector<std::string>> bases = {
      {"info"},
      {"info", "--json", "--model", model},
      {"check", stand},
      {"check", wbc},
      {"run", stand, "--duration", "0.02", "--metrics", m, "--log", l, "--seed", "3"},
      {"run", wbc, "--headless", "--metrics", m, "--dump-hqp", d, "--dump-every", "5"},
  };
  std::vector<std::string> values = {"nan",
                                     "1e308",
                                     "1e9",
                                     "1e-300",
                                     "-1",
                                     "0",
                                     "0.002",
                                     "0.02",
                                     "abc",
                                     "",
                                     "--duration",
                                     "--metrics",
                                     "--log",
                                     "--seed",
                                     "--dump-hqp",
                                     "--dump-every",
                                     "--bogus",
                                     "--json",
                                     "--model",
                                     "run",
                                     "check",
                                     "info",
                                     "4294967296",
                                     "1.5",
                                     "-",
                                     "--",
                                     m,
                                     l,
                                     d,
                                     stand,
                                     wbc,
                                     model,
                                     "=",
                                     "--duration=0.01"};
  for (const std::string& p : specialPaths()) values.push_back(p);
  Mutator mutate(fuzzSeed() + 2);
  Outcomes outcomes;
  const int cases = scaled(kCommandLineCases);
  for (int c = 0; c < cases; ++c) {
    std::vector<std::string> args = mutate.pick(bases);
    const int mutations = 1 + mutate.below(3);
    for (int k = 0; k < mutations; ++k) {
      const int at = mutate.below(int(args.size()) + 1);
      switch (mutate.below(4)) {
        case 0:  // replace a token
          if (at < int(args.size())) args[at] = mutate.pick(values);
          break;
        case 1:  // insert a token
          args.insert(args.begin() + at, mutate.pick(values));
          break;
        case 2:  // delete a token
          if (at < int(args.size())) args.erase(args.begin() + at);
          break;
        default:  // repeat a flag with its value (a flag given twice)
          if (at + 1 < int(args.size())) args.insert(args.end(), {args[at], args[at + 1]});
      }
    }
    std::vector<std::string> argv{kCli};
    argv.insert(argv.end(), args.begin(), args.end());
    runCase(argv, outcomes);
  }
  outcomes.print("command lines via quadarm", cases);
  outcomes.expectContract();
  EXPECT_GT(outcomes.of("exit0") + outcomes.of("exit1"), 0);
  EXPECT_GT(outcomes.of("exit2"), 0);
}

}  // namespace
