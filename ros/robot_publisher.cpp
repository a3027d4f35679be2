#include "ros/robot_publisher.h"

#include <actionlib_msgs/GoalID.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <glog/logging.h>
#include <sensor_msgs/JointState.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <algorithm>
#include <cmath>

namespace mimic::ros_bridge {

RosRobotPublisher::RosRobotPublisher(const RosBridgeOptions& options, double head_max_rate_radps,
                                     ros::NodeHandle& node)
    : options_(options), head_max_rate_radps_(head_max_rate_radps) {
  const int q = options_.node.publisher_queue_size;
  cmd_vel_ = node.advertise<geometry_msgs::Twist>(options_.cmd_vel_topic, q);
  if (options_.base_command == BaseCommand::kGoal) {
    goal_ = node.advertise<geometry_msgs::PoseStamped>(options_.goal_topic, q);
    cancel_ = node.advertise<actionlib_msgs::GoalID>(options_.cancel_topic, q);
  }
  if (options_.head_command == HeadCommand::kJointTrajectory) {
    head_ = node.advertise<trajectory_msgs::JointTrajectory>(options_.head_topic, q);
  } else {
    head_ = node.advertise<sensor_msgs::JointState>(options_.head_topic, q);
  }
}

void RosRobotPublisher::OnCommand(const robot::RobotCommand& command,
                                  const robot::RobotModelState& state) {
  if (command.kind == robot::CommandKind::kHead) {
    PublishHead(command, state);
  } else if (command.kind == robot::CommandKind::kMove &&
             options_.base_command == BaseCommand::kGoal) {
    PublishGoal(command, state);
  }
  // Twist mode: the model took the target; OnStep publishes its velocities from now on.
}

void RosRobotPublisher::OnStop(tools::robot_sim::StopCause cause,
                               const robot::RobotModelState& /*state*/) {
  PublishTwist(0.0, 0.0);
  if (options_.base_command == BaseCommand::kGoal) {
    cancel_.publish(actionlib_msgs::GoalID());  // empty id and stamp 0: cancel every goal
    ++cancels_;
  }
  VLOG(1) << "mimic_ros_bridge: stop (" << tools::robot_sim::StopCauseName(cause)
          << "): zero Twist on " << options_.cmd_vel_topic;
}

void RosRobotPublisher::OnStep(const robot::RobotModelState& state, core::Timestamp_ns now_ns) {
  if (options_.base_command != BaseCommand::kTwist) return;
  if (!state.has_target) {
    // Arrived (or stopped): one zero Twist ends the motion, then silence while standing.
    if (last_twist_nonzero_) PublishTwist(0.0, 0.0);
    return;
  }
  if (now_ns < next_twist_ns_) return;
  next_twist_ns_ = now_ns + core::SecondsToNanoseconds(options_.twist_period_s);
  PublishTwist(state.v_mps, state.omega_radps);
}

void RosRobotPublisher::PublishTwist(double v_mps, double omega_radps) {
  geometry_msgs::Twist twist;  // REP-103 base_link: x forward, rotation about z up (left +)
  twist.linear.x = v_mps;
  twist.angular.z = omega_radps;
  cmd_vel_.publish(twist);
  last_twist_nonzero_ = v_mps != 0.0 || omega_radps != 0.0;
  ++twists_;
  if (!last_twist_nonzero_) ++zero_twists_;
}

void RosRobotPublisher::PublishGoal(const robot::RobotCommand& move,
                                    const robot::RobotModelState& state) {
  geometry_msgs::PoseStamped goal;
  goal.header.stamp = ros::Time::now();
  goal.header.frame_id = options_.odom_frame;  // WE: the robot's start, x forward, z up
  goal.pose.position.x = move.x_m;
  goal.pose.position.y = move.y_m;
  // Facing along the way there, so a planner does not turn at the goal; the current heading
  // when the target is where the robot is.
  const double dx = move.x_m - state.p_WE_m.x();
  const double dy = move.y_m - state.p_WE_m.y();
  const double yaw_rad = std::hypot(dx, dy) > 0.0 ? std::atan2(dy, dx) : state.yaw_rad;
  goal.pose.orientation.z = std::sin(yaw_rad / 2.0);
  goal.pose.orientation.w = std::cos(yaw_rad / 2.0);
  goal_.publish(goal);
  ++goals_;
}

void RosRobotPublisher::PublishHead(const robot::RobotCommand& head,
                                    const robot::RobotModelState& state) {
  const double pan_rad = head.pan_rad;
  const double tilt_joint_rad = options_.tilt_sign * head.tilt_rad;
  if (options_.head_command == HeadCommand::kJointTrajectory) {
    trajectory_msgs::JointTrajectory trajectory;
    trajectory.header.stamp = ros::Time::now();
    trajectory.joint_names = {options_.pan_joint, options_.tilt_joint};
    trajectory_msgs::JointTrajectoryPoint point;
    point.positions = {pan_rad, tilt_joint_rad};
    // Reached at the head's rate limit, as the simulator's head would (each axis at once).
    const double travel_rad = std::max(std::abs(head.pan_rad - state.pan_rad),
                                       std::abs(head.tilt_rad - state.tilt_rad));
    point.time_from_start = ros::Duration(travel_rad / head_max_rate_radps_);
    trajectory.points.push_back(point);
    head_.publish(trajectory);
  } else {
    sensor_msgs::JointState joints;
    joints.header.stamp = ros::Time::now();
    joints.name = {options_.pan_joint, options_.tilt_joint};
    joints.position = {pan_rad, tilt_joint_rad};
    head_.publish(joints);
  }
  ++heads_;
}

RobotPublisherStats RosRobotPublisher::stats() const {
  RobotPublisherStats s;
  s.twists = twists_.load();
  s.zero_twists = zero_twists_.load();
  s.goals = goals_.load();
  s.cancels = cancels_.load();
  s.heads = heads_.load();
  return s;
}

}  // namespace mimic::ros_bridge
