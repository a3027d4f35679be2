#pragma once
// This process as a ROS 1 node (roscpp): started once, after the options are validated, and
// only when the master answers, so that an unreachable master is a clear error (exit 2), not a
// hang in roscpp's first advertise, which waits for the master forever.

#include <string>

#include "ros/ros_options.h"

namespace mimic::ros_bridge {

// ros::init as node options.node_name without roscpp's SIGINT handler (the tools handle their
// signals), then waits at most options.master_timeout_s for the master (ROS_MASTER_URI).
// Throws core::Error starting with `what` (the program or flag) and naming the master's URI
// when it does not answer.
void StartRosNode(const RosNodeOptions& options, const std::string& what);

// Waits options.shutdown_linger_s (roscpp sends from its own thread: the last messages leave),
// then shuts the node down. Idempotent.
void StopRosNode(const RosNodeOptions& options);

}  // namespace mimic::ros_bridge
