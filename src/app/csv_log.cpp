#include "quadarm/app/csv_log.h"

namespace quadarm::app {
namespace {

const char* const kBaseQ[7] = {"base_x_m", "base_y_m", "base_z_m", "base_qw",
                               "base_qx",  "base_qy",  "base_qz"};
const char* const kBaseV[6] = {"base_vx_m_s",   "base_vy_m_s",   "base_vz_m_s",
                               "base_wx_rad_s", "base_wy_rad_s", "base_wz_rad_s"};

}  // namespace

CsvLog::CsvLog(const std::string& path, const model::RobotModel& model) : file_(path, "--log") {
  std::ofstream& out = file_.stream();
  out << "t_s";
  for (const char* c : kBaseQ) out << ',' << c;
  for (int j = 0; j < control::kNumJoints; ++j) out << ",q_" << model.jointName(j) << "_rad";
  for (const char* c : kBaseV) out << ',' << c;
  for (int j = 0; j < control::kNumJoints; ++j) out << ",qd_" << model.jointName(j) << "_rad_s";
  const char* groups[4] = {"tau_", "tau_ff_", "q_ref_", "qd_ref_"};
  const char* units[4] = {"_Nm", "_Nm", "_rad", "_rad_s"};
  for (int g = 0; g < 4; ++g) {
    for (int j = 0; j < control::kNumJoints; ++j)
      out << ',' << groups[g] << model.jointName(j) << units[g];
  }
  out << '\n';
}

void CsvLog::write(const control::RobotState& state, const control::JointCommand& command,
                   const control::JointCommand::JointVector& applied_tau_Nm) {
  std::ofstream& out = file_.stream();
  out << state.t_s;
  for (int i = 0; i < control::kNq; ++i) out << ',' << state.q[i];
  for (int i = 0; i < control::kNv; ++i) out << ',' << state.v[i];
  const control::JointCommand::JointVector* columns[4] = {
      &applied_tau_Nm, &command.tau_ff_Nm, &command.q_ref_rad, &command.qd_ref_rad_s};
  for (const auto* c : columns) {
    for (int j = 0; j < control::kNumJoints; ++j) out << ',' << (*c)[j];
  }
  out << '\n';
}

}  // namespace quadarm::app
