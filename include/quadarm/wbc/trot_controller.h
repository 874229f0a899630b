#pragma once
// The trotting controller (loco-manipulation mode, paper Table 2): the whole-body core with the
// trotting stack (trot_stack.h). Levels, highest first: physics, contacts, joint_limits,
// safe_set, swing_feet_arm, base_orientation, momentum, regularisation (docs/wbc.md).
#include "quadarm/wbc/stack_controller.h"
#include "quadarm/wbc/trot_stack.h"

namespace quadarm::wbc {

class TrotController final : public StackController<TrotStack, TrotConfig> {
 public:
  TrotController(const model::RobotModel& model, const TrotConfig& config)
      : StackController(model, config, "wbc_trot") {}
};

}  // namespace quadarm::wbc
