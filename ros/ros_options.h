#pragma once
// The ROS 1 bridge's options (docs/ros.md): configs/ros.yaml documents every key, with its unit
// and the default, which is also the default here. `ros_bridge:` is mimic_ros_bridge's (the
// robot end: commands to a ROS robot); `ros_estimate:` is mimic_teleop --ros's (the estimate
// published to ROS). Each is read once, validated, and passed down; nothing here reads flags.

#include <string>

#include "core/config.h"

namespace mimic::ros_bridge {

// How a move target reaches the base.
enum class BaseCommand {
  kTwist,  // geometry_msgs/Twist on cmd_vel: the bridge's controller turns, then drives
  kGoal,   // geometry_msgs/PoseStamped goals (move_base_simple/goal); stops still zero cmd_vel
};
// How a head target reaches the pan/tilt joints.
enum class HeadCommand {
  kJointTrajectory,  // trajectory_msgs/JointTrajectory, one point
  kJointState,       // sensor_msgs/JointState, the positions
};

// What both programs' nodes have.
struct RosNodeOptions {
  std::string node_name;
  int publisher_queue_size = 100;  // roscpp's outgoing queue per topic [messages]
  double master_timeout_s = 3.0;   // the ROS master must answer within this [s], else exit 2
  // At exit, after the last message (the bridge: its final zero Twist): time for roscpp,
  // which sends from its own thread, to hand it to the subscribers [s].
  double shutdown_linger_s = 0.2;
};

struct RosBridgeOptions {
  RosNodeOptions node{"mimic_ros_bridge", 100};
  BaseCommand base_command = BaseCommand::kTwist;
  std::string cmd_vel_topic = "cmd_vel";
  std::string goal_topic = "move_base_simple/goal";
  // With goals, a stop also cancels every goal here (actionlib_msgs/GoalID, empty id: all).
  std::string cancel_topic = "move_base/cancel";
  // The robot frame WE as ROS names it (REP-105: the robot's start, x forward, z up).
  std::string odom_frame = "odom";
  double twist_period_s = 0.05;  // a Twist this often while the base has a target (20 Hz)
  // nav_msgs/Odometry of the base, in odom_frame; each message replaces the controller's pose.
  // Empty: dead reckoning (the controller integrates the velocities it commanded).
  std::string odom_topic;
  HeadCommand head_command = HeadCommand::kJointTrajectory;
  std::string head_topic = "head_controller/command";
  std::string pan_joint = "head_pan_joint";
  std::string tilt_joint = "head_tilt_joint";
  // The tilt joint's position is tilt_sign * tilt, tilt positive looking up (the protocol's):
  // -1 for a joint about +y (REP-103: a positive pitch looks down).
  double tilt_sign = -1.0;
};

struct RosEstimateOptions {
  RosNodeOptions node{"mimic_teleop", 1000};
  // REP-105: the world-fixed frame, z up; W rotated (docs/ros.md, "Frames").
  std::string world_frame = "map";
  // The interface I with REP-103 axes (x forward = z^I, y left = x^I, z up = y^I).
  std::string interface_frame = "mimic_interface";
  // The robot's frame WE (REP-105 odom: its start), published once as a static transform
  // world_frame -> robot_frame from the config's robot.p_W_WE_m; must match the bridge's
  // ros_bridge.odom_frame.
  std::string robot_frame = "odom";
  std::string pose_topic = "mimic/pose";
  std::string path_topic = "mimic/path";
  std::string map_topic = "mimic/map";
  std::string diagnostics_topic = "/diagnostics";
  int path_every_frames = 10;         // the Path is published every N frames
  int path_max_poses = 10000;         // the Path keeps at most this many poses (oldest dropped)
  int map_every_frames = 10;          // the map's PointCloud2 every N frames
  int diagnostics_every_frames = 30;  // a DiagnosticArray every N frames (1 Hz at 30 Hz)
  int queue_capacity = 256;  // frames waiting for the publisher thread; beyond: dropped, counted
  // At start, before the first frame: wait at most this long for a subscriber of pose_topic
  // (a recorder that must miss nothing, as the test's); 0: do not wait [s].
  double wait_for_subscriber_s = 0.0;
};

// The sections (each key optional); throw core::Error naming the file and key.
RosBridgeOptions LoadRosBridgeOptions(const core::ConfigNode& node);
RosEstimateOptions LoadRosEstimateOptions(const core::ConfigNode& node);

// Opens `path`, reads its section `section` ("ros_bridge" or "ros_estimate"), passes over the
// other one and rejects unknown keys.
RosBridgeOptions LoadRosBridgeConfig(const std::string& path);
RosEstimateOptions LoadRosEstimateConfig(const std::string& path);

}  // namespace mimic::ros_bridge
