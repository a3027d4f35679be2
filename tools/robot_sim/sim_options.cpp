#include "tools/robot_sim/sim_options.h"

namespace mimic::tools::robot_sim {

using core::Range;

namespace {
// The protocol promises state at 10 Hz or more (docs/robot-protocol.md).
constexpr double kMaxStatePeriod_s = 0.1;
constexpr int kMinSendBufferBytes = 4096;
}  // namespace

RobotSimOptions LoadRobotSimOptions(const core::ConfigNode& node) {
  RobotSimOptions o;
  o.model = robot::LoadRobotModelOptions(node);
  o.step_s = node.GetDouble("step_s", o.step_s, Range::Positive());
  o.state_period_s =
      node.GetDouble("state_period_s", o.state_period_s, Range::Between(0.0, kMaxStatePeriod_s));
  o.heartbeat_timeout_s =
      node.GetDouble("heartbeat_timeout_s", o.heartbeat_timeout_s, Range::Positive());
  o.max_send_buffer_bytes = node.GetInt("max_send_buffer_bytes", o.max_send_buffer_bytes,
                                        Range::AtLeast(kMinSendBufferBytes));
  o.max_read_bytes_per_tick =
      node.GetInt("max_read_bytes_per_tick", o.max_read_bytes_per_tick, Range::AtLeast(1));
  o.hello_timeout_s = node.GetDouble("hello_timeout_s", o.hello_timeout_s, Range::Positive());
  o.max_pending_connections =
      node.GetInt("max_pending_connections", o.max_pending_connections, Range::AtLeast(1));
  o.robot_name = node.GetString("robot_name", o.robot_name);
  if (o.state_period_s <= 0.0) node.Fail("state_period_s", "must be positive");
  if (o.step_s > o.state_period_s) node.Fail("step_s", "must not exceed state_period_s");
  return o;
}

RobotSimOptions LoadRobotSimConfig(const std::string& path) {
  const core::ConfigFile file = core::ConfigFile::Open(path);
  const core::ConfigNode root = file.Root();
  RobotSimOptions options;
  if (root.Has("robot_sim")) options = LoadRobotSimOptions(root.Section("robot_sim"));
  file.CheckAllKeysUsed();
  return options;
}

}  // namespace mimic::tools::robot_sim
