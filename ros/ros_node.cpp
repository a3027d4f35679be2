#include "ros/ros_node.h"

#include <glog/logging.h>
#include <ros/ros.h>

#include <chrono>
#include <thread>

#include "core/error.h"
#include "core/number_format.h"

namespace mimic::ros_bridge {

namespace {
// How often the master is asked while waiting for it.
constexpr auto kMasterPollPeriod = std::chrono::milliseconds(100);
}  // namespace

void StartRosNode(const RosNodeOptions& options, const std::string& what) {
  const double master_timeout_s = options.master_timeout_s;
  ros::init(ros::M_string{}, options.node_name, ros::init_options::NoSigintHandler);
  // Every master call (check, advertise) gives up after this instead of retrying forever.
  ros::master::setRetryTimeout(ros::WallDuration(master_timeout_s));
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(master_timeout_s);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() >= deadline) {
      throw core::Error(what + ": the ROS master at " + ros::master::getURI() +
                        " (ROS_MASTER_URI) did not answer within " +
                        core::FormatExact(master_timeout_s) + " s (master_timeout_s)");
    }
    std::this_thread::sleep_for(kMasterPollPeriod);
  }
  ros::start();
  LOG(INFO) << what << ": ROS node " << ros::this_node::getName() << " on master "
            << ros::master::getURI();
}

void StopRosNode(const RosNodeOptions& options) {
  if (!ros::isStarted()) return;
  std::this_thread::sleep_for(std::chrono::duration<double>(options.shutdown_linger_s));
  ros::shutdown();
}

}  // namespace mimic::ros_bridge
