#pragma once
// Baseline controller: joint PD to the `stand` keyframe plus a gravity feed-forward that assumes
// the weight is shared equally by the four feet. Enough to stand; not the whole-body controller.
#include "quadarm/control/controller.h"
#include "quadarm/model/robot_dynamics.h"
#include "quadarm/wbc/safe_command.h"

namespace quadarm::wbc {

struct StandGains {
  double kp_leg_Nm_rad = 300.0;
  double kd_leg_Nm_s_rad = 8.0;
  double kp_arm_Nm_rad = 80.0;
  double kd_arm_Nm_s_rad = 3.0;
};

class StandController final : public control::Controller {
 public:
  StandController(const model::RobotModel& model, const StandGains& gains);
  void reset(const control::RobotState& state) override;
  void compute(const control::RobotState& state, const control::OperatorCommand& op,
               control::JointCommand& command) override;
  const control::ControllerCounters& counters() const override { return counters_; }
  std::string name() const override { return "stand_pd"; }

 private:
  const model::RobotModel& model_;
  model::RobotDynamics dyn_;
  StandGains gains_;
  control::ControllerCounters counters_;
};

}  // namespace quadarm::wbc
