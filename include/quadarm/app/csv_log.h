#pragma once
// The run's CSV log, one row per control tick: time, q (25), v (24), the applied torque, and the
// command's references (feed-forward torque, q_ref, qd_ref). The header names every column with
// its unit.
#include <string>

#include "quadarm/app/output_file.h"
#include "quadarm/control/joint_command.h"
#include "quadarm/control/robot_state.h"
#include "quadarm/model/robot_model.h"

namespace quadarm::app {

class CsvLog {
 public:
  CsvLog(const std::string& path, const model::RobotModel& model);
  void write(const control::RobotState& state, const control::JointCommand& command,
             const control::JointCommand::JointVector& applied_tau_Nm);
  void commit() { file_.commit(); }

 private:
  OutputFile file_;
};

}  // namespace quadarm::app
