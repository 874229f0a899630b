#pragma once
// Runs one scenario: the simulation, the controller at its rate, the timeline, the metrics, the
// optional CSV log, and the check of the scenario's expectations.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "quadarm/app/metrics.h"
#include "quadarm/app/scenario.h"

namespace quadarm::app {

struct RunOptions {
  std::optional<double> duration_s;  // overrides the scenario's
  std::string metrics_path;          // empty: no metrics file
  std::string log_path;              // empty: no CSV log
  unsigned seed = 0;
  std::ostream* progress = nullptr;  // where the progress line goes (nullptr: nowhere)
};

struct RunResult {
  Metrics metrics;
  std::vector<std::string> failed_expectations;  // one readable line each
  bool passed() const { return failed_expectations.empty(); }
};

// Throws InputError for bad input found while setting up (before any output file is written).
RunResult runScenario(const Scenario& scenario, const RunOptions& options);

// Checks `expect` against metrics; returns a line per failed expectation.
std::vector<std::string> checkExpectations(const std::vector<Expectation>& expect,
                                           const Metrics& metrics);

}  // namespace quadarm::app
