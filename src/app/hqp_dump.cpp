#include "quadarm/app/hqp_dump.h"

#include <cstdio>
#include <filesystem>

#include "quadarm/app/input_error.h"
#include "quadarm/qp/hqp_problem_file.h"
#include "quadarm/wbc/hqp_controller.h"

namespace quadarm::app {
namespace fs = std::filesystem;

HqpDump::HqpDump(const std::string& dir, long every_n) : dir_(dir), every_n_(every_n) {
  std::error_code error;
  created_dir_ = fs::create_directories(dir, error);
  if (error || !fs::is_directory(fs::status(dir, error))) {
    throw InputError("--dump-hqp '" + dir + "': expected a directory that can be created, found " +
                     (error ? error.message() : "a file"));
  }
  if (every_n < 1) {
    throw InputError("--dump-every: expected a whole number >= 1, found " +
                     std::to_string(every_n));
  }
}

HqpDump::~HqpDump() {
  if (ended_) return;
  std::error_code ignored;
  for (const std::string& f : written_) fs::remove(f, ignored);
  if (created_dir_) fs::remove(dir_, ignored);  // only if empty: never what others put there
}

void HqpDump::onStart(const sim::Simulation&, const control::Controller& controller) {
  if (dynamic_cast<const wbc::HqpController*>(&controller) == nullptr) {
    throw InputError(
        "--dump-hqp: expected a controller that solves an HQP (controller.type: wbc), "
        "found '" +
        controller.name() + "'");
  }
}

void HqpDump::onControlPeriod(const sim::Simulation&, const control::Controller& controller) {
  const auto& hqp = dynamic_cast<const wbc::HqpController&>(controller);
  const bool failed = hqp.hqpSolver().status() != qp::QpStatus::Solved;
  if (tick_ % every_n_ == 0 || failed) {
    char name[32];
    std::snprintf(name, sizeof(name), "tick_%07ld.hqp", tick_);
    qp::HqpProblem problem;
    problem.num_vars = hqp.hqpSolver().numVars();
    problem.levels.assign(hqp.hqpLevels().begin(), hqp.hqpLevels().end());
    const std::string path = (fs::path(dir_) / name).string();
    written_.push_back(path);
    try {
      qp::writeHqpProblemFile(path, problem);
    } catch (const std::runtime_error& e) {
      throw InputError("--dump-hqp '" + dir_ + "': expected a writable directory, found " +
                       e.what());
    }
    ++files_;
  }
  ++tick_;
}

void HqpDump::onEnd(const sim::Simulation&) {
  ended_ = true;
}

}  // namespace quadarm::app
