#pragma once
// Runs one scenario: the simulation, the controller at its rate, the timeline, the metrics, the
// optional CSV log, and the check of the scenario's expectations.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "quadarm/app/metrics.h"
#include "quadarm/app/scenario.h"
#include "quadarm/control/controller.h"
#include "quadarm/sim/simulation.h"

namespace quadarm::app {

// Something that watches a run as it goes (a video recorder, a live plot): called after setup,
// after every control period, and once at the end. Observers must not change the simulation.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void onStart(const sim::Simulation& sim, const control::Controller& controller) = 0;
  virtual void onControlPeriod(const sim::Simulation& sim,
                               const control::Controller& controller) = 0;
  // Called once when the run completes. An observer destroyed without onEnd() (the run threw)
  // must drop its outputs, so a failed run leaves no half-written files.
  virtual void onEnd(const sim::Simulation& sim) = 0;
};

struct RunOptions {
  std::optional<double> duration_s;  // overrides the scenario's
  std::string metrics_path;          // empty: no metrics file
  std::string log_path;              // empty: no CSV log
  unsigned seed = 0;
  std::ostream* progress = nullptr;     // where the progress line goes (nullptr: nowhere)
  std::vector<RunObserver*> observers;  // not owned
};

struct RunResult {
  Metrics metrics;
  std::vector<std::string> failed_expectations;  // one readable line each
  bool passed() const { return failed_expectations.empty(); }
};

// Sets up everything a run of the scenario would (robot model, scene, pushes, controller, initial
// state) without running it: `quadarm check`. Throws what runScenario would throw in setup.
void checkScenario(const Scenario& scenario);

// Throws InputError for bad input found while setting up (before any output file is written).
RunResult runScenario(const Scenario& scenario, const RunOptions& options);

// Checks `expect` against metrics; returns a line per failed expectation.
std::vector<std::string> checkExpectations(const std::vector<Expectation>& expect,
                                           const Metrics& metrics);

}  // namespace quadarm::app
