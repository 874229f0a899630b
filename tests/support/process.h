#pragma once
// Runs a program as a child process for the end-to-end tests: its exit code or the signal that
// ended it, its stdout and stderr apart, and a timeout after which it is killed (with its whole
// process group), so a hang fails the test instead of blocking the suite.
#include <string>
#include <vector>

namespace quadarm::test {

struct ProcessResult {
  bool exited = false;  // normal exit; exit_code is valid
  int exit_code = -1;
  int signal = 0;          // the signal that ended it, 0 if none
  bool timed_out = false;  // killed by us after the timeout
  std::string out;         // stdout
  std::string err;         // stderr
};

// argv[0] is the program's path. stdin is /dev/null; the child runs in `cwd` if given (so that
// relative output paths land where the test looks). Never throws for the child's behaviour;
// throws std::runtime_error if the process cannot be started.
ProcessResult runProcess(const std::vector<std::string>& argv, double timeout_s,
                         const std::string& cwd = "");

// Lines in a text: the number of '\n', plus one if it does not end with one.
int countLines(const std::string& text);

}  // namespace quadarm::test
