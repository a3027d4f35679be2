#pragma once
// mimic_ros_bridge's robot end (docs/ros.md): what the robot protocol server
// (tools/robot_sim/robot_server.h) tells its robot, published to a ROS robot.
//
// - Base, Twist mode: the server's robot model is the controller. It takes the move target as
//   the simulator does (brake, turn on the spot, drive, steering, within the speed and
//   acceleration limits), and its commanded forward speed and turn rate go out as
//   geometry_msgs/Twist on cmd_vel every twist_period_s while it has a target. Without one
//   (stopped, or arrived) the Twist is zero: braking is the base's own job.
// - Base, goal mode: each move target goes out once as a geometry_msgs/PoseStamped goal in the
//   odom frame, facing along the way from where the robot is.
// - The robot's pose behind both is the model's: dead-reckoned (it integrates the velocities it
//   commanded), and replaced by each odometry message when ros_bridge.odom_topic is set
//   (ros/odometry_input.h).
// - Head: each head target goes out once as trajectory_msgs/JointTrajectory (one point, reached
//   at the head's rate limit) or sensor_msgs/JointState, on the configured joint names.
// - Every stop (the client's stop, its heartbeat silence, its disconnection, the bridge's
//   shutdown) publishes a zero Twist at once, in both modes; with goals, also a cancel of every
//   goal (actionlib_msgs/GoalID with an empty id).
// Runs on the server's thread; roscpp's publish only queues (it sends from its own thread).

#include <ros/ros.h>

#include <atomic>
#include <cstdint>

#include "robot/robot_model.h"
#include "ros/ros_options.h"
#include "tools/robot_sim/robot_server.h"

namespace mimic::ros_bridge {

struct RobotPublisherStats {
  std::int64_t twists = 0;       // every Twist published
  std::int64_t zero_twists = 0;  // of them, zero ones
  std::int64_t goals = 0;
  std::int64_t cancels = 0;
  std::int64_t heads = 0;
};

class RosRobotPublisher : public tools::robot_sim::RobotServerObserver {
 public:
  // Advertises the topics on `node`. `head_max_rate_radps`: the head's rate limit, for the
  // trajectory point's time.
  RosRobotPublisher(const RosBridgeOptions& options, double head_max_rate_radps,
                    ros::NodeHandle& node);

  void OnCommand(const robot::RobotCommand& command, const robot::RobotModelState& state) override;
  void OnStop(tools::robot_sim::StopCause cause, const robot::RobotModelState& state) override;
  void OnStep(const robot::RobotModelState& state, core::Timestamp_ns now_ns) override;

  RobotPublisherStats stats() const;

 private:
  void PublishTwist(double v_mps, double omega_radps);
  void PublishGoal(const robot::RobotCommand& move, const robot::RobotModelState& state);
  void PublishHead(const robot::RobotCommand& head, const robot::RobotModelState& state);

  const RosBridgeOptions options_;
  const double head_max_rate_radps_;
  ros::Publisher cmd_vel_;
  ros::Publisher goal_;
  ros::Publisher cancel_;
  ros::Publisher head_;

  // The server thread's own.
  core::Timestamp_ns next_twist_ns_ = 0;
  bool last_twist_nonzero_ = false;

  std::atomic<std::int64_t> twists_{0};
  std::atomic<std::int64_t> zero_twists_{0};
  std::atomic<std::int64_t> goals_{0};
  std::atomic<std::int64_t> cancels_{0};
  std::atomic<std::int64_t> heads_{0};
};

}  // namespace mimic::ros_bridge
