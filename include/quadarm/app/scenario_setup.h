#pragma once
// What every runner of a scenario does the same way (`quadarm run`, the viewer): where the robot
// starts, and the pushes the simulation applies.
#include "quadarm/app/scenario.h"
#include "quadarm/model/robot_model.h"
#include "quadarm/sim/simulation.h"

namespace quadarm::app {

// The stand keyframe moved by the scenario's base offset and turned by its yaw.
Eigen::Matrix<double, control::kNq, 1> initialPose(const Scenario& scenario,
                                                   const model::RobotModel& robot);

// Registers the timeline's pushes with the simulation. Throws InputError naming the event for a
// body the scene does not have.
// events: the run's timeline (random_teleop expanded).
void addPushes(const Scenario& scenario, const std::vector<TimelineEvent>& events,
               sim::Simulation& sim);

}  // namespace quadarm::app
