#pragma once
// What a controller built on the HQP exposes for replays: the levels it solved last tick (in
// order of priority) and how the solve went. Tools find it with dynamic_cast from a Controller.
#include <span>

#include "quadarm/qp/hqp.h"

namespace quadarm::wbc {

class HqpController {
 public:
  virtual ~HqpController() = default;
  virtual std::span<const qp::Task> hqpLevels() const = 0;
  virtual const qp::HqpSolver& hqpSolver() const = 0;
};

}  // namespace quadarm::wbc
