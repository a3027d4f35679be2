#pragma once
// mimic_ros_bridge's odometry (docs/ros.md, "Where the robot is"): nav_msgs/Odometry on
// ros_bridge.odom_topic, whose pose in odom_frame (WE: the robot's start, x forward, z up)
// replaces the controller's dead-reckoned pose, so the turn-then-drive Twists steer by where
// the base really is. Messages in another frame, or not finite, are ignored and counted.
// Callbacks run on roscpp's spinner thread (one, started here).

#include <ros/ros.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "ros/ros_options.h"

namespace mimic::ros_bridge {

class OdometryInput {
 public:
  using CorrectPose = std::function<void(const Eigen::Vector2d& p_WE_m, double yaw_rad)>;

  // Subscribes to options.odom_topic (must not be empty) and starts the spinner.
  OdometryInput(const RosBridgeOptions& options, ros::NodeHandle& node, CorrectPose correct);
  ~OdometryInput();  // stops the spinner

  std::int64_t used() const { return used_.load(); }
  std::int64_t ignored() const { return ignored_.load(); }

 private:
  const RosBridgeOptions options_;
  const CorrectPose correct_;
  ros::Subscriber subscriber_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  std::atomic<std::int64_t> used_{0};
  std::atomic<std::int64_t> ignored_{0};
};

}  // namespace mimic::ros_bridge
