#pragma once
// Options of mimic_robot_sim, from the `robot_sim:` section of its own config file
// (configs/robot_sim.yaml documents each key). The teleoperation config (configs/paper.yaml)
// describes the interface, this one the robot, so they are separate files.

#include <string>

#include "core/config.h"
#include "robot/robot_model.h"

namespace mimic::tools::robot_sim {

struct RobotSimOptions {
  robot::RobotModelOptions model;
  double step_s = 0.01;               // the simulation's fixed time step
  double state_period_s = 0.05;       // a state message and a state CSV row this often (20 Hz)
  double heartbeat_timeout_s = 0.5;   // the robot stops when its client is silent this long
  int max_send_buffer_bytes = 65536;  // to a client that does not read; beyond it, disconnect
  int max_read_bytes_per_tick = 65536;  // read from each connection per loop, the rest waits
  double hello_timeout_s = 2.0;  // a new connection must say hello this soon, or is closed
  int max_pending_connections = 4;  // connections without a hello yet; a newer closes the oldest
  std::string robot_name = "mimic_robot_sim";  // in the hello
};

// The `robot_sim:` section; throws core::Error naming the file and key.
RobotSimOptions LoadRobotSimOptions(const core::ConfigNode& node);

// Opens `path`, reads its `robot_sim:` section and rejects unknown keys.
RobotSimOptions LoadRobotSimConfig(const std::string& path);

}  // namespace mimic::tools::robot_sim
