#pragma once
// `quadarm run --dump-hqp DIR [--dump-every N]`: writes the HQP the controller solved every Nth
// control tick, and at every tick whose HQP did not solve, as problem files (docs/hqp.md) named
// tick_<index>.hqp, so a tick can be replayed offline with `hqp_solve FILE`.
#include <string>
#include <vector>

#include "quadarm/app/run.h"

namespace quadarm::app {

class HqpDump final : public RunObserver {
 public:
  // Creates DIR if needed; throws InputError when it cannot. every_n >= 1.
  HqpDump(const std::string& dir, long every_n);
  // A run that ended without onEnd() failed: its dump files are removed (and DIR, if this
  // created it), so a failed run leaves no output behind.
  ~HqpDump() override;
  HqpDump(const HqpDump&) = delete;
  HqpDump& operator=(const HqpDump&) = delete;
  void onStart(const sim::Simulation& sim, const control::Controller& controller) override;
  void onControlPeriod(const sim::Simulation& sim, const control::Controller& controller) override;
  void onEnd(const sim::Simulation& sim) override;
  long filesWritten() const { return files_; }

 private:
  std::string dir_;
  long every_n_;
  long tick_ = 0;
  long files_ = 0;
  bool created_dir_ = false;
  bool ended_ = false;
  std::vector<std::string> written_;
};

}  // namespace quadarm::app
