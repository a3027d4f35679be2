#pragma once
// mimic's frames as ROS names them (docs/ros.md, "Frames"). ROS (REP-103) is x forward, y left,
// z up; mimic's world W is y up, z forward (toward the screen), x = y x z (the user's left), and
// the interface I has the same axes in its own body (x left, y up, z along the optical axis).
// So the same axis permutation takes both to ROS:
//   x_ROS = z_W, y_ROS = x_W, z_ROS = y_W                        (R_ROS_W, a proper rotation)
// and the interface's ROS body frame B (x forward = z^I, y left = x^I, z up = y^I) is
//   R_I_B = R_ROS_W^T.
// The published pose of B in the ROS world frame is therefore
//   p_ROS_B = R_ROS_W p_WI,   R_ROS_B = R_ROS_W R_WI R_ROS_W^T.
// The same permutation maps W's horizontal plane onto the robot's (x^WE, y^WE) = (z^W, x^W),
// the command policy's move target (docs/robot.md, "Frames").

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mimic::ros_bridge {

// R_ROS_W: rotates W-vectors into the ROS world frame (z up).
inline Eigen::Matrix3d R_ROS_W() {
  Eigen::Matrix3d R;
  R << 0.0, 0.0, 1.0,  //
      1.0, 0.0, 0.0,   //
      0.0, 1.0, 0.0;
  return R;
}

struct RosPose {
  Eigen::Vector3d p_ROS_B_m;
  Eigen::Quaterniond q_ROS_B;
};

// The interface's pose (p_WI, q_WI) as the pose of its ROS body frame in the ROS world frame.
inline RosPose InterfacePoseInRos(const Eigen::Vector3d& p_WI_m, const Eigen::Quaterniond& q_WI) {
  const Eigen::Matrix3d R = R_ROS_W();
  RosPose pose;
  pose.p_ROS_B_m = R * p_WI_m;
  pose.q_ROS_B = Eigen::Quaterniond(R * q_WI.toRotationMatrix() * R.transpose());
  pose.q_ROS_B.normalize();
  return pose;
}

// The robot's frame WE in the ROS world frame. WE (x forward = z^W, y left = x^W, z up = y^W)
// has the ROS world frame's axes, so the rotation is the identity; its origin is p_W_WE
// rotated (docs/robot.md, "Frames": the robot starts 1.5 m to the user's right, on the floor).
inline Eigen::Vector3d RobotOriginInRos(const Eigen::Vector3d& p_W_WE_m) {
  return R_ROS_W() * p_W_WE_m;
}

// A map point y^W in the ROS world frame.
inline Eigen::Vector3d PointInRos(const Eigen::Vector3d& p_W_m) { return R_ROS_W() * p_W_m; }

}  // namespace mimic::ros_bridge
