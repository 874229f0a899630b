#include "quadarm/app/controller_factory.h"

#include "quadarm/app/input_error.h"
#include "quadarm/wbc/mode_supervisor.h"
#include "quadarm/wbc/stand_controller.h"

namespace quadarm::app {

std::unique_ptr<control::Controller> makeController(const ControllerConfig& config,
                                                    const model::RobotModel& model) {
  if (config.type == "stand_pd") return std::make_unique<wbc::StandController>(model, config.stand);
  // The whole-body controller switches between its modes' stacks on the operator's mode.
  if (config.type == "wbc") {
    return std::make_unique<wbc::ModeSupervisor>(model, config.wbc, config.trot, config.mode);
  }
  throw InputError("controller.type: expected stand_pd or wbc, found '" + config.type + "'");
}

}  // namespace quadarm::app
