// CsvLog's trotting columns: present for a trotting stack only, one value per header column, and
// each named column holds the value put into the diagnostics or the trotting metrics' tick.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "quadarm/app/csv_log.h"

namespace quadarm::app {
namespace {

const std::string kModels = QUADARM_MODELS_DIR;

const model::RobotModel& robot() {
  static const model::RobotModel model(kModels + "/quadarm.xml");
  return model;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

struct Table {
  std::vector<std::string> header, row;
  double at(const std::string& column) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == column) return std::stod(row.at(i));
    }
    ADD_FAILURE() << "no column " << column;
    return 0.0;
  }
  bool has(const std::string& column) const {
    for (const std::string& h : header) {
      if (h == column) return true;
    }
    return false;
  }
};

// Opens a log on diagnostics that read `at_open`, then writes one row after the controller's first
// tick changed them to `at_first_tick` (the log holds the controller's live object), and reads the
// file back.
Table writeOneRow(const control::TrackingDiagnostics& at_open,
                  const control::TrackingDiagnostics& at_first_tick, const LocoTick& loco) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("csv_log_test_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  control::TrackingDiagnostics tracking = at_open;
  {
    CsvLog log(path, robot(), &tracking);
    tracking = at_first_tick;
    log.write(control::RobotState{}, control::JointCommand{},
              control::JointCommand::JointVector::Zero(), 1.0, &tracking, LimitTick{}, loco);
    log.commit();
  }
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::filesystem::remove(path);
  return {split(header), split(row)};
}

TEST(CsvLogTest, ATrottingStackGetsItsColumnsWithTheirValues) {
  control::TrackingDiagnostics tracking;
  tracking.loco = true;
  tracking.gait_mode = "Trotting";
  tracking.stance = {true, false, false, true};
  tracking.scheduled_touchdown = {false, false, false, true};
  tracking.base_vel_cmd = {0.5, -0.1, 0.3};
  tracking.com_ref_pos_m = {1.0, 2.0, 0.45};
  tracking.com_vel_m_s = {0.4, 0.0, -0.02};
  tracking.zmp_m = {0.9, 2.1};
  tracking.ground_height_m = 0.37;
  tracking.ground_rise_rad = 0.33;
  tracking.base_speed_limit_m_s = 0.3;
  tracking.foothold_m[2] = {0.7, 0.2, 0.01};
  tracking.foot_ref_pos_m[1] = {0.3, -0.2, 0.08};
  tracking.arm_target = "heading";
  tracking.ee_ref_pos_m = {1.5, -0.25, 0.6};
  LocoTick loco;
  loco.ee_sim_m = {1.51, -0.24, 0.62};
  loco.ee_dev_m = 0.0245;
  loco.vel_avg = {0.45, 0.02, 0.25};
  loco.steady = true;
  loco.foot_contact = {true, false, true, true};
  const Table t = writeOneRow(tracking, tracking, loco);
  EXPECT_EQ(t.row.size(), t.header.size());
  EXPECT_EQ(t.at("gait_mode"), 1.0);
  EXPECT_EQ(t.at("stance_FL"), 1.0);
  EXPECT_EQ(t.at("stance_FR"), 0.0);
  EXPECT_EQ(t.at("scheduled_touchdown_HR"), 1.0);
  EXPECT_EQ(t.at("contact_FR"), 0.0);
  EXPECT_EQ(t.at("contact_HL"), 1.0);
  EXPECT_EQ(t.at("base_cmd_vy_m_s"), -0.1);
  EXPECT_EQ(t.at("base_cmd_wz_rad_s"), 0.3);
  EXPECT_EQ(t.at("base_avg_vx_m_s"), 0.45);
  EXPECT_EQ(t.at("base_avg_wz_rad_s"), 0.25);
  EXPECT_EQ(t.at("vel_steady"), 1.0);
  EXPECT_EQ(t.at("com_ref_z_m"), 0.45);
  EXPECT_EQ(t.at("com_vz_m_s"), -0.02);
  EXPECT_EQ(t.at("zmp_y_m"), 2.1);
  EXPECT_EQ(t.at("ground_est_z_m"), 0.37);
  EXPECT_EQ(t.at("ground_est_rise_rad"), 0.33);
  EXPECT_EQ(t.at("base_speed_limit_m_s"), 0.3);
  EXPECT_EQ(t.at("foothold_HL_x_m"), 0.7);
  EXPECT_EQ(t.at("foot_ref_FR_z_m"), 0.08);
  // The arm's target is the tracking block's ee_ref_*, not repeated.
  EXPECT_EQ(t.at("arm_target"), 2.0);
  EXPECT_EQ(t.at("ee_ref_y_m"), -0.25);
  EXPECT_FALSE(t.has("ee_target_x_m"));
  EXPECT_EQ(t.at("ee_sim_x_m"), 1.51);
  EXPECT_EQ(t.at("ee_sim_z_m"), 0.62);
  EXPECT_EQ(t.at("ee_dev_m"), 0.0245);
}

TEST(CsvLogTest, TheHeaderFollowsWhatTheFirstTickReported) {
  // A trotting stack that says `loco` only from its first tick on.
  control::TrackingDiagnostics first_tick;
  first_tick.loco = true;
  first_tick.gait_mode = "Stopping";
  const Table t = writeOneRow(control::TrackingDiagnostics{}, first_tick, LocoTick{});
  EXPECT_EQ(t.row.size(), t.header.size());
  EXPECT_EQ(t.at("gait_mode"), 2.0);
  EXPECT_EQ(t.at("arm_target"), -1.0);  // a stack that says nothing of its arm
}

TEST(CsvLogTest, OtherControllersHaveNoTrottingColumns) {
  const control::TrackingDiagnostics tracking;  // loco false: a manipulation stack
  const Table t = writeOneRow(tracking, tracking, LocoTick{});
  EXPECT_EQ(t.row.size(), t.header.size());
  EXPECT_TRUE(t.has("ee_at_boundary"));
  EXPECT_TRUE(t.has("payload_est_kg"));
  EXPECT_TRUE(t.has("hqp_iterations"));
  EXPECT_FALSE(t.has("gait_mode"));
  EXPECT_FALSE(t.has("com_x_m"));
  EXPECT_FALSE(t.has("arm_target"));
  EXPECT_FALSE(t.has("ee_dev_m"));
}

}  // namespace
}  // namespace quadarm::app
