#pragma once
// The run's CSV log, one row per control tick: time, q (25), v (24), the applied torque, the
// command's references (feed-forward torque, q_ref, qd_ref), the controller's compute time, and,
// for a tracking controller, the end-effector and base references and measurements (position and
// orientation as a rotation vector, world frame) and the planned contact forces; for a trotting
// stack also its gait, CoM, command and footholds, the period-averaged base velocity of the
// trotting metrics, and what the arm follows with the simulated hand against its target. The header
// names every column with its unit.
#include <string>

#include "quadarm/app/limit_metrics.h"
#include "quadarm/app/loco_metrics.h"
#include "quadarm/app/output_file.h"
#include "quadarm/control/controller.h"
#include "quadarm/control/joint_command.h"
#include "quadarm/control/robot_state.h"
#include "quadarm/model/robot_model.h"

namespace quadarm::app {

class CsvLog {
 public:
  // `tracking`: the controller's diagnostics, or nullptr for a controller without (adds those
  // columns, with one slack column per HQP level named after it). The file is opened here (a bad
  // path fails before the run); the header is written with the first row, so that the trotting
  // columns are there when the controller reported `loco` on its first tick. `model` and
  // `tracking` must outlive the log.
  CsvLog(const std::string& path, const model::RobotModel& model,
         const control::TrackingDiagnostics* tracking);
  void write(const control::RobotState& state, const control::JointCommand& command,
             const control::JointCommand::JointVector& applied_tau_Nm, double tick_us,
             const control::TrackingDiagnostics* tracking, const LimitTick& limits,
             const LocoTick& loco);
  void commit();

 private:
  void writeHeader();

  OutputFile file_;
  const model::RobotModel& model_;
  const control::TrackingDiagnostics* header_tracking_;
  bool tracking_;
  bool loco_ = false;
  bool header_written_ = false;
};

}  // namespace quadarm::app
