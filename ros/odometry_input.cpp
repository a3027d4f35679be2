#include "ros/odometry_input.h"

#include <glog/logging.h>
#include <nav_msgs/Odometry.h>

#include <cmath>

namespace mimic::ros_bridge {

namespace {
// Odometry arrives at tens of Hz and only its latest pose matters.
constexpr int kOdometryQueue = 10;
}  // namespace

OdometryInput::OdometryInput(const RosBridgeOptions& options, ros::NodeHandle& node,
                             CorrectPose correct)
    : options_(options), correct_(std::move(correct)) {
  subscriber_ = node.subscribe<nav_msgs::Odometry>(
      options_.odom_topic, kOdometryQueue, [this](const nav_msgs::Odometry::ConstPtr& m) {
        const auto& p = m->pose.pose.position;
        const auto& q = m->pose.pose.orientation;
        // The yaw about z of a rotation (x, y, z, w); a base's odometry is planar.
        const double yaw_rad =
            std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
        if (m->header.frame_id != options_.odom_frame || !std::isfinite(p.x) ||
            !std::isfinite(p.y) || !std::isfinite(yaw_rad)) {
          LOG_FIRST_N(WARNING, 1) << "mimic_ros_bridge: odometry in frame '"
                                  << m->header.frame_id << "' (expected '" << options_.odom_frame
                                  << "') or not finite: ignored";
          ++ignored_;
          return;
        }
        correct_(Eigen::Vector2d(p.x, p.y), yaw_rad);
        ++used_;
      });
  spinner_ = std::make_unique<ros::AsyncSpinner>(1);
  spinner_->start();
}

OdometryInput::~OdometryInput() { spinner_->stop(); }

}  // namespace mimic::ros_bridge
