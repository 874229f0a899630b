#pragma once
// Plays a scenario's timeline: the operator command in force at a given time. A twist or base
// velocity holds from its at_s for for_s seconds (or until the next one), then returns to zero; a
// mode holds until the next mode event. Pushes are not commands and go to the simulation.
#include <vector>

#include "quadarm/app/scenario.h"
#include "quadarm/control/operator_command.h"

namespace quadarm::app {

class TimelinePlayer {
 public:
  TimelinePlayer(const std::vector<TimelineEvent>& events, control::Mode initial_mode);
  // The command at time t_s. Times must not decrease between calls. No allocation.
  const control::OperatorCommand& at(double t_s);

 private:
  const std::vector<TimelineEvent>& events_;
  std::size_t next_ = 0;
  control::OperatorCommand command_;
  double twist_until_s_ = 0.0;
  double base_until_s_ = 0.0;
};

}  // namespace quadarm::app
