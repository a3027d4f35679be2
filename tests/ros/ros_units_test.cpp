// Unit tests of the ROS bridge's pure parts (label `ros`; built only with -DMIMIC_WITH_ROS=ON):
// the frame change W -> ROS (ros/frames.h) against axes written out by hand from
// docs/design.md and REP-103, and configs/ros.yaml's loading (ros/ros_options.h).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "ros/frames.h"
#include "ros/ros_options.h"
#include "tests/error_of.h"
#include "tests/test_data.h"

namespace mimic::ros_bridge {
namespace {

constexpr double kTol = 1e-12;

TEST(RosFrames, TheRotationIsProperAndSendsWsAxesWhereREP103WantsThem) {
  const Eigen::Matrix3d R = R_ROS_W();
  EXPECT_NEAR(R.determinant(), 1.0, kTol);
  EXPECT_TRUE((R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), kTol));
  // W: z toward the screen (forward), x the user's left, y up; ROS: x forward, y left, z up.
  EXPECT_TRUE((R * Eigen::Vector3d(0, 0, 1)).isApprox(Eigen::Vector3d(1, 0, 0), kTol));
  EXPECT_TRUE((R * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(0, 1, 0), kTol));
  EXPECT_TRUE((R * Eigen::Vector3d(0, 1, 0)).isApprox(Eigen::Vector3d(0, 0, 1), kTol));
}

TEST(RosFrames, TheStartPoseIsTheIdentityAndStepsForwardAreAlongX) {
  const RosPose start = InterfacePoseInRos(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  EXPECT_NEAR(std::abs(start.q_ROS_B.w()), 1.0, kTol);
  // One metre toward the screen, 0.5 m to the user's left, 0.2 m up.
  const RosPose moved =
      InterfacePoseInRos(Eigen::Vector3d(0.5, 0.2, 1.0), Eigen::Quaterniond::Identity());
  EXPECT_TRUE(moved.p_ROS_B_m.isApprox(Eigen::Vector3d(1.0, 0.5, 0.2), kTol));
}

TEST(RosFrames, TheUserTurningLeftIsAPositiveYawAboutZUp) {
  // Turning left is a positive rotation about +y^W (up): the interface's forward axis z^I swings
  // toward +x^W, the user's left (right-hand rule: z -> x about y).
  const double angle_rad = 0.3;
  const Eigen::Quaterniond q_WI(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()));
  const RosPose pose = InterfacePoseInRos(Eigen::Vector3d::Zero(), q_WI);
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(std::abs(pose.q_ROS_B.dot(yaw)), 1.0, kTol);
  // Its forward axis (body x) points forward-left in ROS.
  const Eigen::Vector3d forward = pose.q_ROS_B * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(forward.y(), std::sin(angle_rad), kTol);
  EXPECT_NEAR(forward.x(), std::cos(angle_rad), kTol);
}

TEST(RosFrames, TheRobotStartsToTheUsersRightOnTheFloor) {
  // docs/robot.md: p_W_WE = (-1.5, -1.5, 0), 1.5 m to the user's right (-x^W), 1.5 m below
  // the shoulder (-y^W): in ROS 1.5 m to the right (-y) and 1.5 m down (-z).
  EXPECT_TRUE(RobotOriginInRos(Eigen::Vector3d(-1.5, -1.5, 0.0))
                  .isApprox(Eigen::Vector3d(0.0, -1.5, -1.5), kTol));
}

TEST(RosFrames, MapPointsUseTheSameRotation) {
  EXPECT_TRUE(PointInRos(Eigen::Vector3d(1, 2, 3)).isApprox(Eigen::Vector3d(3, 1, 2), kTol));
}

std::string WriteConfig(const test::ScopedTempDir& dir, const std::string& text) {
  const std::string path = dir.Join("ros.yaml");
  std::ofstream(path) << "%YAML:1.0\n" << text;
  return path;
}

TEST(RosOptions, TheShippedConfigHoldsTheCodesDefaults) {
  const RosBridgeOptions bridge = LoadRosBridgeConfig("configs/ros.yaml");
  const RosBridgeOptions bridge_default;
  EXPECT_EQ(bridge.node.node_name, bridge_default.node.node_name);
  EXPECT_EQ(bridge.base_command, bridge_default.base_command);
  EXPECT_EQ(bridge.cmd_vel_topic, bridge_default.cmd_vel_topic);
  EXPECT_EQ(bridge.twist_period_s, bridge_default.twist_period_s);
  EXPECT_EQ(bridge.odom_topic, bridge_default.odom_topic);
  EXPECT_EQ(bridge.head_command, bridge_default.head_command);
  EXPECT_EQ(bridge.tilt_sign, bridge_default.tilt_sign);
  EXPECT_EQ(bridge.node.publisher_queue_size, bridge_default.node.publisher_queue_size);
  const RosEstimateOptions estimate = LoadRosEstimateConfig("configs/ros.yaml");
  const RosEstimateOptions estimate_default;
  EXPECT_EQ(estimate.world_frame, estimate_default.world_frame);
  EXPECT_EQ(estimate.interface_frame, estimate_default.interface_frame);
  EXPECT_EQ(estimate.queue_capacity, estimate_default.queue_capacity);
  EXPECT_EQ(estimate.node.publisher_queue_size, estimate_default.node.publisher_queue_size);
  EXPECT_EQ(estimate.wait_for_subscriber_s, estimate_default.wait_for_subscriber_s);
}

TEST(RosOptions, BadValuesAreRefusedNamingTheKey) {
  test::ScopedTempDir dir("ros_options");
  const auto bridge_error = [&](const std::string& text) {
    const std::string path = WriteConfig(dir, text);
    return test::ErrorOf([&] { LoadRosBridgeConfig(path); });
  };
  EXPECT_NE(bridge_error("ros_bridge:\n  base_command: fly\n").find("base_command"),
            std::string::npos);
  EXPECT_NE(bridge_error("ros_bridge:\n  tilt_sign: 0.5\n").find("tilt_sign"), std::string::npos);
  EXPECT_NE(bridge_error("ros_bridge:\n  cmd_vel_topic: ''\n").find("cmd_vel_topic"),
            std::string::npos);
  EXPECT_NE(bridge_error("ros_bridge:\n  twist_period_s: 0\n").find("twist_period_s"),
            std::string::npos);
  EXPECT_NE(bridge_error("ros_bridge:\n  cmd_vel: x\n").find("cmd_vel"), std::string::npos);
  // The other program's section is passed over, not refused.
  EXPECT_EQ(bridge_error("ros_estimate:\n  queue_capacity: 5\n"), "");
  const std::string path =
      WriteConfig(dir, "ros_estimate:\n  world_frame: a\n  interface_frame: a\n");
  EXPECT_NE(test::ErrorOf([&] { LoadRosEstimateConfig(path); }).find("interface_frame"),
            std::string::npos);
}

}  // namespace
}  // namespace mimic::ros_bridge
