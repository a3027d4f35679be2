// mimic_robot_sim: a robot server for the robot protocol (docs/robot-protocol.md) that simulates
// a two-wheel differential base and a pan/tilt head (docs/robot.md).
//
//   mimic_robot_sim [--listen 127.0.0.1:7420] [--config configs/robot_sim.yaml]
//                   [--state_csv FILE] [--duration_s 0]
//
// Prints "mimic_robot_sim listening on HOST:PORT" on stdout once it accepts connections (with
// --listen HOST:0 the system picks the port). Runs until SIGINT or SIGTERM (or --duration_s),
// then stops the robot and exits 0. Exit status 2: a bad flag or config; 1: cannot listen.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <iostream>
#include <memory>

#include "core/error.h"
#include "robot/link_options.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/common/stop_signal.h"
#include "tools/robot_sim/robot_server.h"
#include "tools/robot_sim/sim_options.h"

DEFINE_string(listen, "127.0.0.1:7420",
              "address to listen on, HOST:PORT (or tcp://HOST:PORT); port 0 = any free port");
DEFINE_string(config, "",
              "YAML file with a robot_sim: section (configs/robot_sim.yaml); empty = built-in "
              "defaults, which are that file's values");
DEFINE_string(state_csv, "", "write the robot's state to this CSV file, one row per state period");
DEFINE_double(duration_s, 0.0, "stop after this many seconds; 0 = run until SIGINT or SIGTERM");

int main(int argc, char** argv) {
  using namespace mimic;
  FLAGS_logtostderr = true;
  if (const auto status = tools::ParseFlags(
          "a simulated robot (two-wheel base, pan/tilt head) speaking the robot protocol\n"
          "  mimic_robot_sim [--listen 127.0.0.1:7420] [--config configs/robot_sim.yaml]\n"
          "                  [--state_csv FILE] [--duration_s 0]",
          &argc, &argv)) {
    return *status;
  }
  google::InitGoogleLogging(argv[0]);
  if (FLAGS_duration_s < 0.0) {
    std::cerr << "mimic_robot_sim: --duration_s must not be negative\n";
    return tools::kExitBadInput;
  }
  robot::RobotAddress listen;
  std::string error;
  if (!robot::ParseRobotAddress(FLAGS_listen, &listen, &error)) {
    std::cerr << "mimic_robot_sim: --listen: " << error << "\n";
    return tools::kExitBadInput;
  }
  tools::robot_sim::RobotSimOptions options;
  try {
    if (!FLAGS_config.empty()) options = tools::robot_sim::LoadRobotSimConfig(FLAGS_config);
  } catch (const core::Error& e) {
    std::cerr << "mimic_robot_sim: --config: " << e.what() << "\n";
    return tools::kExitBadInput;
  }

  std::unique_ptr<tools::robot_sim::StateLog> state_log;
  try {
    if (!FLAGS_state_csv.empty())
      state_log = std::make_unique<tools::robot_sim::StateLog>(FLAGS_state_csv);
  } catch (const core::Error& e) {
    std::cerr << "mimic_robot_sim: --state_csv: " << e.what() << "\n";
    return tools::kExitBadInput;
  }

  tools::InstallStopSignalHandlers();
  tools::robot_sim::RobotServer server(options, listen, std::move(state_log));
  try {
    server.Start();
  } catch (const core::Error& e) {
    // The address was valid but cannot be had (in use, not local): the run fails.
    std::cerr << e.what() << "\n";
    return tools::kExitFailure;
  }
  std::cout << "mimic_robot_sim listening on " << listen.host << ":" << server.port() << std::endl;

  tools::WaitForStop(FLAGS_duration_s);
  server.Stop();
  const tools::robot_sim::ServerStats stats = server.Stats();
  LOG(INFO) << "mimic_robot_sim: " << stats.connections << " connections, " << stats.acks
            << " acks, " << stats.nacks << " nacks, " << stats.heartbeat_stops
            << " heartbeat stops, " << stats.states_sent << " states sent";
  return tools::kExitOk;
}
