#pragma once
// The simulator's state log (--state_csv): one row per state period, written as the run goes
// and flushed row by row, so a simulator that is killed leaves every row up to its end.
//
//   #timestamp [ns],x_m,y_m,yaw_rad,v_mps,omega_radps,pan_rad,tilt_rad,moving,mode,
//    target_x_m,target_y_m,client,since_valid_s
//
// Pose in the robot frame WE; timestamps on the steady clock (robot/clock.h); moving and
// client are 0/1 (client: a client has completed its hello); target_* empty without a target;
// since_valid_s: seconds since the last valid message from a client (this one or one that has
// gone), empty before the first, so "how long did the robot move after its operator's last
// word" is read off the log (the robot-link soak, docs/robot.md).

#include <Eigen/Core>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "core/time.h"
#include "robot/robot_model.h"

namespace mimic::tools::robot_sim {

class StateLog {
 public:
  explicit StateLog(const std::string& path);  // throws core::Error if unwritable
  void Append(core::Timestamp_ns t_ns, const robot::RobotModelState& state, bool client,
              std::optional<double> since_valid_s);

 private:
  std::string path_;
  std::ofstream out_;
};

// One row of the state log, read back (the target columns are not kept).
struct StateLogRow {
  core::Timestamp_ns t_ns = 0;  // steady clock
  Eigen::Vector2d p_WE_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double v_mps = 0.0;
  double omega_radps = 0.0;
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  bool moving = false;
  std::string mode;
  bool client = false;
  std::optional<double> since_valid_s;
};

// Reads a state log; throws core::Error naming the file and line on a malformed row.
std::vector<StateLogRow> ReadStateLog(const std::string& path);

}  // namespace mimic::tools::robot_sim
