#include "ros/ros_options.h"

namespace mimic::ros_bridge {

using core::Range;

namespace {

constexpr char kBridgeSection[] = "ros_bridge";
constexpr char kEstimateSection[] = "ros_estimate";

// A topic or frame name: roscpp would abort on some malformed names later; refuse empty ones
// here, where the key can be named.
std::string Name(const core::ConfigNode& node, const std::string& key, const std::string& value) {
  const std::string name = node.GetString(key, value);
  if (name.empty()) node.Fail(key, "must not be empty");
  return name;
}

// The keys both sections have.
RosNodeOptions LoadNodeOptions(const core::ConfigNode& node, RosNodeOptions o) {
  o.node_name = Name(node, "node_name", o.node_name);
  o.publisher_queue_size =
      node.GetInt("publisher_queue_size", o.publisher_queue_size, Range::AtLeast(1));
  o.master_timeout_s = node.GetDouble("master_timeout_s", o.master_timeout_s, Range::Positive());
  o.shutdown_linger_s =
      node.GetDouble("shutdown_linger_s", o.shutdown_linger_s, Range::Between(0.0, 5.0));
  return o;
}

}  // namespace

RosBridgeOptions LoadRosBridgeOptions(const core::ConfigNode& node) {
  RosBridgeOptions o;
  o.node = LoadNodeOptions(node, o.node);
  o.base_command = node.GetString("base_command", "twist", {"twist", "goal"}) == "goal"
                       ? BaseCommand::kGoal
                       : BaseCommand::kTwist;
  o.cmd_vel_topic = Name(node, "cmd_vel_topic", o.cmd_vel_topic);
  o.goal_topic = Name(node, "goal_topic", o.goal_topic);
  o.cancel_topic = Name(node, "cancel_topic", o.cancel_topic);
  o.odom_frame = Name(node, "odom_frame", o.odom_frame);
  o.odom_topic = node.GetString("odom_topic", o.odom_topic);
  o.twist_period_s = node.GetDouble("twist_period_s", o.twist_period_s, Range::Between(0.001, 0.5));
  o.head_command =
      node.GetString("head_command", "joint_trajectory", {"joint_trajectory", "joint_state"}) ==
              "joint_state"
          ? HeadCommand::kJointState
          : HeadCommand::kJointTrajectory;
  o.head_topic = Name(node, "head_topic", o.head_topic);
  o.pan_joint = Name(node, "pan_joint", o.pan_joint);
  o.tilt_joint = Name(node, "tilt_joint", o.tilt_joint);
  o.tilt_sign = node.GetDouble("tilt_sign", o.tilt_sign);
  if (o.tilt_sign != 1.0 && o.tilt_sign != -1.0) node.Fail("tilt_sign", "must be 1 or -1");
  return o;
}

RosEstimateOptions LoadRosEstimateOptions(const core::ConfigNode& node) {
  RosEstimateOptions o;
  o.node = LoadNodeOptions(node, o.node);
  o.world_frame = Name(node, "world_frame", o.world_frame);
  o.interface_frame = Name(node, "interface_frame", o.interface_frame);
  if (o.world_frame == o.interface_frame) node.Fail("interface_frame", "must differ from world_frame");
  o.robot_frame = Name(node, "robot_frame", o.robot_frame);
  if (o.robot_frame == o.world_frame || o.robot_frame == o.interface_frame)
    node.Fail("robot_frame", "must differ from world_frame and interface_frame");
  o.pose_topic = Name(node, "pose_topic", o.pose_topic);
  o.path_topic = Name(node, "path_topic", o.path_topic);
  o.map_topic = Name(node, "map_topic", o.map_topic);
  o.diagnostics_topic = Name(node, "diagnostics_topic", o.diagnostics_topic);
  o.path_every_frames = node.GetInt("path_every_frames", o.path_every_frames, Range::AtLeast(1));
  o.path_max_poses = node.GetInt("path_max_poses", o.path_max_poses, Range::AtLeast(1));
  o.map_every_frames = node.GetInt("map_every_frames", o.map_every_frames, Range::AtLeast(1));
  o.diagnostics_every_frames =
      node.GetInt("diagnostics_every_frames", o.diagnostics_every_frames, Range::AtLeast(1));
  o.wait_for_subscriber_s =
      node.GetDouble("wait_for_subscriber_s", o.wait_for_subscriber_s, Range::Between(0.0, 60.0));
  o.queue_capacity = node.GetInt("queue_capacity", o.queue_capacity, Range::AtLeast(1));
  return o;
}

namespace {

template <typename Options>
Options LoadSection(const std::string& path, const char* section, const char* other,
                    Options (*load)(const core::ConfigNode&)) {
  const core::ConfigFile file = core::ConfigFile::Open(path);
  const core::ConfigNode root = file.Root();
  Options options;
  if (root.Has(section)) options = load(root.Section(section));
  root.PassOver(other);  // the other tool's section, validated when it runs
  file.CheckAllKeysUsed();
  return options;
}

}  // namespace

RosBridgeOptions LoadRosBridgeConfig(const std::string& path) {
  return LoadSection(path, kBridgeSection, kEstimateSection, &LoadRosBridgeOptions);
}

RosEstimateOptions LoadRosEstimateConfig(const std::string& path) {
  return LoadSection(path, kEstimateSection, kBridgeSection, &LoadRosEstimateOptions);
}

}  // namespace mimic::ros_bridge
