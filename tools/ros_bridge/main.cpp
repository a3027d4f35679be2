// mimic_ros_bridge: the robot end of the robot protocol (docs/robot-protocol.md) for a ROS 1
// robot (docs/ros.md). mimic_teleop --robot connects to it as to mimic_robot_sim; the commands
// go out as ROS messages (ros/robot_publisher.h): the base as geometry_msgs/Twist on cmd_vel
// (turn, then drive; steering by the base's odometry when odom_topic is set, else dead
// reckoning) or PoseStamped goals, the head as JointTrajectory or JointState. The
// protocol server's watchdog is the simulator's: a zero Twist on a stop, after heartbeat_timeout_s
// without a valid message, when the client's connection goes (mimic_teleop killed), and at exit.
//
//   mimic_ros_bridge [--listen 127.0.0.1:7420] [--config configs/ros.yaml]
//                    [--robot_config configs/robot_sim.yaml] [--duration_s 0]
//
// Prints "mimic_ros_bridge listening on HOST:PORT" on stdout once it accepts connections. Runs
// until SIGINT or SIGTERM (or --duration_s), then stops the robot (a zero Twist) and exits 0.
// Exit status 2: a bad flag or config, or no ROS master (ROS_MASTER_URI) within
// master_timeout_s; 1: cannot listen.

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <ros/ros.h>

#include <iostream>
#include <cstdint>
#include <memory>
#include <string>

#include "core/error.h"
#include "robot/link_options.h"
#include "ros/odometry_input.h"
#include "ros/robot_publisher.h"
#include "ros/ros_node.h"
#include "ros/ros_options.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/common/stop_signal.h"
#include "tools/robot_sim/robot_server.h"
#include "tools/robot_sim/sim_options.h"

DEFINE_string(listen, "127.0.0.1:7420",
              "address mimic_teleop --robot connects to, HOST:PORT; port 0 = any free port");
DEFINE_string(config, "", "YAML file with a ros_bridge: section (configs/ros.yaml); empty = defaults");
DEFINE_string(robot_config, "",
              "YAML file with a robot_sim: section (configs/robot_sim.yaml): the robot's limits, "
              "the controller and the watchdog; empty = defaults");
DEFINE_double(duration_s, 0.0, "stop after this many seconds; 0 = run until SIGINT or SIGTERM");

namespace {

using namespace mimic;

struct BridgeSetup {
  robot::RobotAddress listen;
  ros_bridge::RosBridgeOptions bridge;
  tools::robot_sim::RobotSimOptions robot;
};

// The flags and files, read and validated once; throws core::Error naming the flag.
BridgeSetup ReadSetup() {
  BridgeSetup s;
  if (FLAGS_duration_s < 0.0) throw core::Error("--duration_s must not be negative");
  std::string error;
  if (!robot::ParseRobotAddress(FLAGS_listen, &s.listen, &error))
    throw core::Error("--listen: " + error);
  try {
    if (!FLAGS_config.empty()) s.bridge = ros_bridge::LoadRosBridgeConfig(FLAGS_config);
  } catch (const core::Error& e) {
    throw core::Error(std::string("--config: ") + e.what());
  }
  try {
    if (!FLAGS_robot_config.empty())
      s.robot = tools::robot_sim::LoadRobotSimConfig(FLAGS_robot_config);
  } catch (const core::Error& e) {
    throw core::Error(std::string("--robot_config: ") + e.what());
  }
  s.robot.robot_name = s.bridge.node.node_name;  // in the hello
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  FLAGS_logtostderr = true;
  if (const auto status = tools::ParseFlags(
          "the robot protocol's robot end for a ROS 1 robot (docs/ros.md)\n"
          "  mimic_ros_bridge [--listen 127.0.0.1:7420] [--config configs/ros.yaml]\n"
          "                   [--robot_config configs/robot_sim.yaml] [--duration_s 0]",
          &argc, &argv)) {
    return *status;
  }
  google::InitGoogleLogging(argv[0]);
  BridgeSetup setup;
  try {
    setup = ReadSetup();
    ros_bridge::StartRosNode(setup.bridge.node, "mimic_ros_bridge");
  } catch (const core::Error& e) {
    std::cerr << "mimic_ros_bridge: " << e.what() << "\n";
    return tools::kExitBadInput;
  }

  tools::InstallStopSignalHandlers();
  ros::NodeHandle node;
  ros_bridge::RosRobotPublisher publisher(setup.bridge, setup.robot.model.head_max_rate_radps,
                                          node);
  tools::robot_sim::RobotServer server(setup.robot, setup.listen, /*state_log=*/nullptr);
  server.SetObserver(&publisher);
  std::unique_ptr<ros_bridge::OdometryInput> odometry;  // none: dead reckoning
  if (!setup.bridge.odom_topic.empty()) {
    odometry = std::make_unique<ros_bridge::OdometryInput>(
        setup.bridge, node, [&server](const Eigen::Vector2d& p_WE_m, double yaw_rad) {
          server.CorrectPose(p_WE_m, yaw_rad);
        });
  }
  try {
    server.Start();
  } catch (const core::Error& e) {
    std::cerr << e.what() << "\n";
    ros_bridge::StopRosNode(setup.bridge.node);
    return tools::kExitFailure;
  }
  std::cout << "mimic_ros_bridge listening on " << setup.listen.host << ":" << server.port()
            << std::endl;

  tools::WaitForStop(FLAGS_duration_s);
  const std::int64_t odometry_used = odometry ? odometry->used() : -1;
  const std::int64_t odometry_ignored = odometry ? odometry->ignored() : 0;
  odometry.reset();
  server.Stop();  // the shutdown stop: a zero Twist
  ros_bridge::StopRosNode(setup.bridge.node);
  const tools::robot_sim::ServerStats server_stats = server.Stats();
  const ros_bridge::RobotPublisherStats stats = publisher.stats();
  LOG(INFO) << "mimic_ros_bridge: " << server_stats.clients << " clients, " << server_stats.acks
            << " acks, " << server_stats.nacks << " nacks, " << server_stats.heartbeat_stops
            << " heartbeat stops, " << server_stats.disconnect_stops << " disconnect stops; "
            << stats.twists << " Twists (" << stats.zero_twists << " zero), " << stats.goals
            << " goals, " << stats.heads << " head commands; odometry "
            << (odometry_used < 0 ? std::string("off (dead reckoning)")
                                  : std::to_string(odometry_used) + " used, " +
                                        std::to_string(odometry_ignored) + " ignored");
  return tools::kExitOk;
}
