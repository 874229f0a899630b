#include "quadarm/app/scenario_setup.h"

#include <Eigen/Geometry>

#include "quadarm/app/input_error.h"

namespace quadarm::app {

Eigen::Matrix<double, control::kNq, 1> initialPose(const Scenario& scenario,
                                                   const model::RobotModel& robot) {
  Eigen::Matrix<double, control::kNq, 1> q = robot.standPose();
  q.head<3>() += scenario.initial_base_offset_m;
  const Eigen::Quaterniond yaw(
      Eigen::AngleAxisd(scenario.initial_yaw_rad, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond start = yaw * Eigen::Quaterniond(q[3], q[4], q[5], q[6]);
  q.segment<4>(3) << start.w(), start.x(), start.y(), start.z();
  return q;
}

void addPushes(const Scenario& scenario, const std::vector<TimelineEvent>& events,
               sim::Simulation& sim) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    const TimelineEvent& e = events[i];
    if (e.kind != TimelineEvent::Kind::Push) continue;
    try {
      sim.addPush(e.push);
    } catch (const std::invalid_argument&) {
      throw InputError(scenario.path + ": field 'timeline[" + std::to_string(i) +
                       "].push.body': expected a body of the model, found '" + e.push.body + "'");
    }
  }
}

}  // namespace quadarm::app
