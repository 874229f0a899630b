#include "quadarm/app/controller_factory.h"

#include "quadarm/app/input_error.h"
#include "quadarm/wbc/manipulation_controller.h"
#include "quadarm/wbc/stand_controller.h"
#include "quadarm/wbc/trot_controller.h"

namespace quadarm::app {

std::unique_ptr<control::Controller> makeController(const ControllerConfig& config,
                                                    const model::RobotModel& model) {
  if (config.type == "stand_pd") return std::make_unique<wbc::StandController>(model, config.stand);
  if (config.type == "wbc" && config.mode == control::Mode::LocoManipulation) {
    return std::make_unique<wbc::TrotController>(model, config.trot);
  }
  if (config.type == "wbc") return std::make_unique<wbc::ManipulationController>(model, config.wbc);
  throw InputError("controller.type: expected stand_pd or wbc, found '" + config.type + "'");
}

}  // namespace quadarm::app
