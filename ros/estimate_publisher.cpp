#include "ros/estimate_publisher.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <glog/logging.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <string>

#include "ros/frames.h"

namespace mimic::ros_bridge {

namespace {

// How often the subscribers are counted while waiting for one.
constexpr double kSubscriberPollPeriod_s = 0.02;

// The diagnostics' level for the policy's verdict: OK while tracking, WARN when the robot is
// slowed or held, ERROR when it is stopped for the estimate.
std::uint8_t DiagnosticLevel(robot::EstimateHealth health) {
  using H = robot::EstimateHealth;
  switch (health) {
    case H::kTracking: return diagnostic_msgs::DiagnosticStatus::OK;
    case H::kDoubtful:
    case H::kVerifyingBootstrap:
    case H::kWaitingForKnownFeatures: return diagnostic_msgs::DiagnosticStatus::WARN;
    case H::kTrackingLost:
    case H::kFilterUnhealthy:
    case H::kInconsistent: return diagnostic_msgs::DiagnosticStatus::ERROR;
  }
  return diagnostic_msgs::DiagnosticStatus::ERROR;
}

diagnostic_msgs::KeyValue KeyValue(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  return kv;
}

}  // namespace

RosEstimatePublisher::RosEstimatePublisher(const RosEstimateOptions& options,
                                           ros::NodeHandle& node)
    : options_(options) {
  const int q = options_.node.publisher_queue_size;
  pose_ = node.advertise<geometry_msgs::PoseStamped>(options_.pose_topic, q);
  path_ = node.advertise<nav_msgs::Path>(options_.path_topic, q);
  map_ = node.advertise<sensor_msgs::PointCloud2>(options_.map_topic, q);
  diagnostics_ = node.advertise<diagnostic_msgs::DiagnosticArray>(options_.diagnostics_topic, q);
  tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  static_tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  WaitForSubscriber();
  thread_ = std::thread([this] { Run(); });
}

RosEstimatePublisher::~RosEstimatePublisher() { Close(); }

void RosEstimatePublisher::WaitForSubscriber() {
  if (options_.wait_for_subscriber_s <= 0.0) return;
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(options_.wait_for_subscriber_s);
  while (pose_.getNumSubscribers() == 0 && ros::WallTime::now() < deadline)
    ros::WallDuration(kSubscriberPollPeriod_s).sleep();
  LOG(INFO) << "mimic_teleop --ros: " << pose_.getNumSubscribers() << " subscriber(s) of "
            << options_.pose_topic;
}

void RosEstimatePublisher::OnFrame(const tools::teleop::FrameView& view) {
  const backend::FrameResult& result = *view.result;
  if (!result.bootstrapped) {
    // No estimate: trajectory.tum holds the assumed start pose here, which is no estimate.
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.frames_without_state;
    return;
  }
  Frame frame;
  frame.frame_index = view.frame_index;
  frame.t_ns = result.t_ns;
  frame.p_WI_m = result.p_WI_m;
  frame.q_WI = result.q_WI;
  frame.health = view.health;
  frame.features_measured = result.features_measured;
  frame.with_path = view.frame_index % options_.path_every_frames == 0;
  frame.with_diagnostics = view.frame_index % options_.diagnostics_every_frames == 0 ||
                           view.health != robot::EstimateHealth::kTracking;
  if (view.frame_index % options_.map_every_frames == 0) {
    frame.with_map = true;
    for (const backend::MapPointReport& point : view.estimator->MapPoints())
      frame.map_W_m.push_back(point.p_W_m);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (static_cast<int>(queue_.size()) >= options_.queue_capacity) {
      queue_.pop_front();
      ++stats_.frames_dropped;
    }
    queue_.push_back(std::move(frame));
    ++stats_.frames_queued;
  }
  wake_.notify_one();
}

void RosEstimatePublisher::PublishRobotFrame(const Eigen::Vector3d& p_W_WE_m) {
  const Eigen::Vector3d p_ROS_WE_m = RobotOriginInRos(p_W_WE_m);
  geometry_msgs::TransformStamped transform;
  transform.header.stamp = ros::Time::now();
  transform.header.frame_id = options_.world_frame;
  transform.child_frame_id = options_.robot_frame;
  transform.transform.translation.x = p_ROS_WE_m.x();
  transform.transform.translation.y = p_ROS_WE_m.y();
  transform.transform.translation.z = p_ROS_WE_m.z();
  transform.transform.rotation.w = 1.0;  // WE has the ROS world frame's axes
  static_tf_->sendTransform(transform);
}

void RosEstimatePublisher::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

EstimatePublisherStats RosEstimatePublisher::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void RosEstimatePublisher::Run() {
  while (true) {
    Frame frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;  // closing, and everything queued went out
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    Publish(frame);
  }
}

void RosEstimatePublisher::Publish(const Frame& frame) {
  if (frame.t_ns < 0) {
    LOG_FIRST_N(WARNING, 1) << "mimic_teleop --ros: a frame stamped before 1970 cannot be a "
                               "ros::Time; not published";
    return;
  }
  ros::Time stamp;
  stamp.fromNSec(static_cast<std::uint64_t>(frame.t_ns));
  const RosPose pose = InterfacePoseInRos(frame.p_WI_m, frame.q_WI);

  geometry_msgs::PoseStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = options_.world_frame;
  msg.pose.position.x = pose.p_ROS_B_m.x();
  msg.pose.position.y = pose.p_ROS_B_m.y();
  msg.pose.position.z = pose.p_ROS_B_m.z();
  msg.pose.orientation.x = pose.q_ROS_B.x();
  msg.pose.orientation.y = pose.q_ROS_B.y();
  msg.pose.orientation.z = pose.q_ROS_B.z();
  msg.pose.orientation.w = pose.q_ROS_B.w();
  pose_.publish(msg);

  geometry_msgs::TransformStamped transform;
  transform.header = msg.header;
  transform.child_frame_id = options_.interface_frame;
  transform.transform.translation.x = msg.pose.position.x;
  transform.transform.translation.y = msg.pose.position.y;
  transform.transform.translation.z = msg.pose.position.z;
  transform.transform.rotation = msg.pose.orientation;
  tf_->sendTransform(transform);

  path_poses_.push_back(msg);
  while (static_cast<int>(path_poses_.size()) > options_.path_max_poses) path_poses_.pop_front();
  std::int64_t paths = 0;
  if (frame.with_path) {
    nav_msgs::Path path;
    path.header = msg.header;
    path.poses.assign(path_poses_.begin(), path_poses_.end());
    path_.publish(path);
    paths = 1;
  }
  if (frame.with_map) PublishMap(frame, stamp);
  if (frame.with_diagnostics) PublishDiagnostics(frame, stamp);

  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.poses_published;
  stats_.paths_published += paths;
  if (frame.with_map) ++stats_.maps_published;
  if (frame.with_diagnostics) ++stats_.diagnostics_published;
}

void RosEstimatePublisher::PublishMap(const Frame& frame, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = stamp;
  cloud.header.frame_id = options_.world_frame;
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(frame.map_W_m.size());
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x");
  sensor_msgs::PointCloud2Iterator<float> y(cloud, "y");
  sensor_msgs::PointCloud2Iterator<float> z(cloud, "z");
  for (const Eigen::Vector3d& p_W_m : frame.map_W_m) {
    const Eigen::Vector3d p_ROS_m = PointInRos(p_W_m);
    *x = static_cast<float>(p_ROS_m.x());
    *y = static_cast<float>(p_ROS_m.y());
    *z = static_cast<float>(p_ROS_m.z());
    ++x;
    ++y;
    ++z;
  }
  map_.publish(cloud);
}

void RosEstimatePublisher::PublishDiagnostics(const Frame& frame, const ros::Time& stamp) {
  diagnostic_msgs::DiagnosticStatus status;
  status.level = DiagnosticLevel(frame.health);
  status.name = "mimic: estimate";
  status.hardware_id = options_.interface_frame;
  status.message = robot::EstimateHealthName(frame.health);
  status.values.push_back(KeyValue("frame", std::to_string(frame.frame_index)));
  status.values.push_back(KeyValue("features_measured", std::to_string(frame.features_measured)));
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = stamp;
  array.status.push_back(status);
  diagnostics_.publish(array);
}

}  // namespace mimic::ros_bridge
