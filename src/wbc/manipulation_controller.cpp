#include "quadarm/wbc/manipulation_controller.h"

namespace quadarm::wbc {

ManipulationController::ManipulationController(const model::RobotModel& model,
                                               const ManipulationConfig& config)
    : stack_(model, config), core_(model, config, stack_) {}

}  // namespace quadarm::wbc
