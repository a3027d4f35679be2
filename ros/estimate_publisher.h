#pragma once
// mimic_teleop --ros (docs/ros.md): the estimate published to ROS, as a stage of the
// teleoperation pipeline (an observer of tools/teleop/teleop_loop.h, like the operator page).
// Per camera frame with a state: the interface's pose as geometry_msgs/PoseStamped and as TF
// world_frame -> interface_frame; every path_every_frames the nav_msgs/Path so far; every
// map_every_frames the map as sensor_msgs/PointCloud2 (x, y, z, float32); every
// diagnostics_every_frames the health as diagnostic_msgs/DiagnosticArray. All in ROS's z-up
// frames (ros/frames.h). Stamps are the camera frame's timestamp.
//
// The loop's thread only copies the frame's pose (and the map on map frames) into a bounded
// queue; a publisher thread builds and publishes the messages. A full queue drops the oldest
// frame (counted): ROS never slows the estimator.

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/time.h"
#include "robot/command_policy.h"
#include "ros/ros_options.h"
#include "tools/teleop/teleop_loop.h"

namespace mimic::ros_bridge {

struct EstimatePublisherStats {
  std::int64_t frames_queued = 0;
  std::int64_t frames_dropped = 0;  // the queue was full (the oldest went)
  std::int64_t poses_published = 0;
  std::int64_t paths_published = 0;
  std::int64_t maps_published = 0;
  std::int64_t diagnostics_published = 0;
  std::int64_t frames_without_state = 0;  // waiting for the known features: nothing published
};

class RosEstimatePublisher {
 public:
  // Advertises the topics on `node`, waits for a subscriber when configured to, and starts the
  // publisher thread.
  RosEstimatePublisher(const RosEstimateOptions& options, ros::NodeHandle& node);
  ~RosEstimatePublisher();  // Close()
  RosEstimatePublisher(const RosEstimatePublisher&) = delete;
  RosEstimatePublisher& operator=(const RosEstimatePublisher&) = delete;

  // The loop's thread: copies and queues; never waits for ROS.
  void OnFrame(const tools::teleop::FrameView& view);
  // The static transform world_frame -> robot_frame, for the robot's start p_W_WE (the config's
  // robot.p_W_WE_m). Latched: later subscribers get it too.
  void PublishRobotFrame(const Eigen::Vector3d& p_W_WE_m);
  // Publishes what is queued, then ends the thread. Idempotent.
  void Close();

  EstimatePublisherStats stats() const;

 private:
  struct Frame {
    int frame_index = 0;
    core::Timestamp_ns t_ns = 0;
    Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();
    robot::EstimateHealth health = robot::EstimateHealth::kTracking;
    int features_measured = 0;
    bool with_map = false;
    std::vector<Eigen::Vector3d> map_W_m;
    bool with_diagnostics = false;
    bool with_path = false;
  };

  // Waits (at most wait_for_subscriber_s) for a subscriber of the pose topic.
  void WaitForSubscriber();
  void Run();
  void Publish(const Frame& frame);
  void PublishMap(const Frame& frame, const ros::Time& stamp);
  void PublishDiagnostics(const Frame& frame, const ros::Time& stamp);

  const RosEstimateOptions options_;
  ros::Publisher pose_;
  ros::Publisher path_;
  ros::Publisher map_;
  ros::Publisher diagnostics_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_;

  mutable std::mutex mutex_;  // guards queue_, closing_, stats_
  std::condition_variable wake_;
  std::deque<Frame> queue_;
  bool closing_ = false;
  EstimatePublisherStats stats_;

  // The publisher thread's own.
  std::deque<geometry_msgs::PoseStamped> path_poses_;
  std::thread thread_;
};

}  // namespace mimic::ros_bridge
