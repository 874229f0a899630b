#pragma once
// Builds the controller a scenario names, over the controller's own robot model.
#include <memory>

#include "quadarm/app/scenario.h"
#include "quadarm/control/controller.h"
#include "quadarm/model/robot_model.h"

namespace quadarm::app {

std::unique_ptr<control::Controller> makeController(const ControllerConfig& config,
                                                    const model::RobotModel& model);

}  // namespace quadarm::app
