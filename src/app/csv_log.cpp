#include "quadarm/app/csv_log.h"

#include <cstring>
#include <string>

#include <Eigen/Geometry>

#include "quadarm/plan/gait.h"

namespace quadarm::app {
namespace {

const char* const kBaseQ[7] = {"base_x_m", "base_y_m", "base_z_m", "base_qw",
                               "base_qx",  "base_qy",  "base_qz"};
const char* const kBaseV[6] = {"base_vx_m_s",   "base_vy_m_s",   "base_vz_m_s",
                               "base_wx_rad_s", "base_wy_rad_s", "base_wz_rad_s"};

// The gait mode as a number, so that every column is numeric: Standing 0, Trotting 1, Stopping 2,
// anything else -1.
int gaitModeCode(const char* mode) {
  if (mode == nullptr) return -1;
  const plan::GaitMode modes[] = {plan::GaitMode::Standing, plan::GaitMode::Trotting,
                                  plan::GaitMode::Stopping};
  for (int i = 0; i < 3; ++i) {
    if (std::strcmp(mode, plan::toString(modes[i])) == 0) return i;
  }
  return -1;
}

}  // namespace

CsvLog::CsvLog(const std::string& path, const model::RobotModel& model,
               const control::TrackingDiagnostics* tracking)
    : file_(path, "--log"),
      model_(model),
      header_tracking_(tracking),
      tracking_(tracking != nullptr) {}

void CsvLog::commit() {
  if (!header_written_) writeHeader();
  file_.commit();
}

void CsvLog::writeHeader() {
  header_written_ = true;
  const model::RobotModel& model = model_;
  const control::TrackingDiagnostics* tracking = header_tracking_;
  loco_ = tracking != nullptr && (tracking->loco || tracking->may_trot);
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
  out << ",tick_us,joint_speed_over,joint_pos_over,push_window,torque_step_max_frac";
  if (tracking_) {
    // The measured base position is already in q's columns (base_x_m ...): only its rotation here.
    for (const char* frame : {"ee_ref", "ee", "base_ref", "base"}) {
      if (std::string(frame) != "base") {
        for (const char* axis : {"x", "y", "z"}) out << ',' << frame << '_' << axis << "_m";
      }
      for (const char* axis : {"rx", "ry", "rz"}) out << ',' << frame << '_' << axis << "_rad";
    }
    for (int f = 0; f < control::kNumFeet; ++f) {
      for (const char* axis : {"fx", "fy", "fz"})
        out << ",foot_" << model::kFootNames[f] << '_' << axis << "_N";
    }
    for (int f = 0; f < control::kNumFeet; ++f) {
      for (const char* axis : {"x", "y", "z"})
        out << ",foot_" << model::kFootNames[f] << '_' << axis << "_m";
    }
    out << ",qp_failed_level,hqp_iterations";
    for (int p = 0; p < tracking->num_levels; ++p) out << ",slack_" << tracking->level_names[p];
    out << ",ee_cmd_vx_m_s,ee_cmd_vy_m_s,ee_cmd_vz_m_s,ee_ref_vx_m_s,ee_ref_vy_m_s,ee_ref_vz_m_s"
           ",ee_refused_m,ee_refused_rad,ee_at_boundary,payload_est_kg";
  }
  if (loco_) {
    out << ",gait_mode";
    for (const char* kind : {"stance", "scheduled_touchdown", "contact", "touchdown_event"}) {
      for (int f = 0; f < control::kNumFeet; ++f) out << ',' << kind << '_' << model::kFootNames[f];
    }
    out << ",base_cmd_vx_m_s,base_cmd_vy_m_s,base_cmd_wz_rad_s"
           ",base_avg_vx_m_s,base_avg_vy_m_s,base_avg_wz_rad_s,vel_steady,yaw_ref_rad";
    for (const char* quantity : {"com_ref", "com"}) {
      for (const char* axis : {"x", "y", "z"}) out << ',' << quantity << '_' << axis << "_m";
      for (const char* axis : {"vx", "vy", "vz"}) out << ',' << quantity << '_' << axis << "_m_s";
    }
    out << ",zmp_x_m,zmp_y_m,ground_est_z_m,ground_est_rise_rad,base_speed_limit_m_s";
    for (const char* quantity : {"foothold", "foot_ref"}) {
      for (int f = 0; f < control::kNumFeet; ++f) {
        for (const char* axis : {"x", "y", "z"})
          out << ',' << quantity << '_' << model::kFootNames[f] << '_' << axis << "_m";
      }
    }
    // The arm's target is in ee_ref_*_m above (world frame); here what it is and the simulated
    // hand against it.
    out << ",arm_target,ee_sim_x_m,ee_sim_y_m,ee_sim_z_m,ee_dev_m";
    for (int f = 0; f < control::kNumFeet; ++f)
      out << ",ground_normal_err_" << model::kFootNames[f] << "_rad";
    for (int f = 0; f < control::kNumFeet; ++f)
      out << ",stance_slip_" << model::kFootNames[f] << "_m";
  }
  out << '\n';
}

void CsvLog::write(const control::RobotState& state, const control::JointCommand& command,
                   const control::JointCommand::JointVector& applied_tau_Nm, double tick_us,
                   const control::TrackingDiagnostics* tracking, const LimitTick& limits,
                   const LocoTick& loco) {
  if (!header_written_) writeHeader();
  std::ofstream& out = file_.stream();
  out << state.t_s;
  for (int i = 0; i < control::kNq; ++i) out << ',' << state.q[i];
  for (int i = 0; i < control::kNv; ++i) out << ',' << state.v[i];
  const control::JointCommand::JointVector* columns[4] = {
      &applied_tau_Nm, &command.tau_ff_Nm, &command.q_ref_rad, &command.qd_ref_rad_s};
  for (const auto* c : columns) {
    for (int j = 0; j < control::kNumJoints; ++j) out << ',' << (*c)[j];
  }
  out << ',' << tick_us << ',' << limits.joint_speed_over << ',' << limits.joint_pos_over << ','
      << limits.push_window << ',' << limits.torque_step_max_frac;
  if (tracking_ && tracking != nullptr) {
    const auto position = [&](const Eigen::Vector3d& p) {
      out << ',' << p.x() << ',' << p.y() << ',' << p.z();
    };
    const auto rotation = [&](const Eigen::Matrix3d& R) {
      const Eigen::AngleAxisd aa(R);
      position(aa.angle() * aa.axis());
    };
    position(tracking->ee_ref_pos_m);
    rotation(tracking->ee_ref_R);
    position(tracking->ee_pos_m);
    rotation(tracking->ee_R);
    position(tracking->base_ref_pos_m);
    rotation(tracking->base_ref_R);
    rotation(tracking->base_R);
    for (const Eigen::Vector3d& force : tracking->foot_force_N) {
      out << ',' << force.x() << ',' << force.y() << ',' << force.z();
    }
    for (const Eigen::Vector3d& p : tracking->foot_pos_m)
      out << ',' << p.x() << ',' << p.y() << ',' << p.z();
    out << ',' << tracking->qp_failed_level << ',' << tracking->qp_iterations;
    for (int p = 0; p < tracking->num_levels; ++p) out << ',' << tracking->level_slack[p];
    for (int i = 0; i < 3; ++i) out << ',' << tracking->ee_cmd_twist[i];
    for (int i = 0; i < 3; ++i) out << ',' << tracking->ee_ref_twist[i];
    out << ',' << tracking->ee_refused_m << ',' << tracking->ee_refused_rad << ','
        << tracking->ee_at_boundary << ',' << tracking->payload_est_kg;
    if (loco_) {
      out << ',' << gaitModeCode(tracking->gait_mode);
      for (const auto* flags :
           {&tracking->stance, &tracking->scheduled_touchdown, &loco.foot_contact}) {
        for (bool flag : *flags) out << ',' << flag;
      }
      for (int event : tracking->touchdown_event) out << ',' << event;
      for (int i = 0; i < 3; ++i) out << ',' << tracking->base_vel_cmd[i];
      for (int i = 0; i < 3; ++i) out << ',' << loco.vel_avg[i];
      out << ',' << loco.steady << ',' << tracking->yaw_ref_rad;
      // position() writes any 3-vector as three columns.
      position(tracking->com_ref_pos_m);
      position(tracking->com_ref_vel_m_s);
      position(tracking->com_pos_m);
      position(tracking->com_vel_m_s);
      out << ',' << tracking->zmp_m.x() << ',' << tracking->zmp_m.y();
      out << ',' << tracking->ground_height_m << ',' << tracking->ground_rise_rad << ','
          << tracking->base_speed_limit_m_s;
      for (const Eigen::Vector3d& p : tracking->foothold_m) position(p);
      for (const Eigen::Vector3d& p : tracking->foot_ref_pos_m) position(p);
      out << ',' << armTargetCode(tracking->arm_target);
      position(loco.ee_sim_m);
      out << ',' << loco.ee_dev_m;
      for (double err : loco.ground_normal_err_rad) out << ',' << err;
      for (double slip : loco.stance_slip_m) out << ',' << slip;
    }
  }
  out << '\n';
}

}  // namespace quadarm::app
