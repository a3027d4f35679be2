#pragma once
// The simulator's state log (--state_csv): one row per state period, written as the run goes
// and flushed row by row, so a simulator that is killed leaves every row up to its end.
//
//   #timestamp [ns],x_m,y_m,yaw_rad,v_mps,omega_radps,pan_rad,tilt_rad,moving,mode,
//    target_x_m,target_y_m,client
//
// Pose in the robot frame WE; timestamps on the steady clock (robot/clock.h); moving and
// client are 0/1 (client: a client has completed its hello); target_* empty without a target.

#include <fstream>
#include <string>

#include "core/time.h"
#include "robot/robot_model.h"

namespace mimic::tools::robot_sim {

class StateLog {
 public:
  explicit StateLog(const std::string& path);  // throws core::Error if unwritable
  void Append(core::Timestamp_ns t_ns, const robot::RobotModelState& state, bool client);

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace mimic::tools::robot_sim
