#pragma once
// The manipulation-mode controller: the whole-body core (whole_body_core.h) with the manipulation
// stack (manipulation_stack.h). Levels, highest first: physics, contacts, joint_limits, safe_set,
// end_effector, base_pose, regularisation (docs/wbc.md).
#include "quadarm/wbc/manipulation_stack.h"
#include "quadarm/wbc/stack_controller.h"

namespace quadarm::wbc {

class ManipulationController final : public StackController<ManipulationStack, ManipulationConfig> {
 public:
  ManipulationController(const model::RobotModel& model, const ManipulationConfig& config)
      : StackController(model, config, "wbc_manipulation") {}
};

}  // namespace quadarm::wbc
