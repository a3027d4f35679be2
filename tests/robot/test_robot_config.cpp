// The robot layer's configuration: the `robot:` section of configs/paper.yaml (policy and link)
// and configs/robot_sim.yaml (the simulator), their defaults, and errors that name the key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "robot/link_options.h"
#include "robot/policy_options.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"
#include "tools/robot_sim/sim_options.h"

namespace mimic::robot {
namespace {

using ::testing::HasSubstr;

constexpr char kPaperConfig[] = "configs/paper.yaml";  // tests run from the project root
constexpr char kRobotSimConfig[] = "configs/robot_sim.yaml";

// The error of loading the `robot:` section `body` (indented under "robot:").
std::string RobotSectionError(const std::string& body) {
  test::ScopedTempDir dir("robot_config_error");
  const std::string path = dir.Join("c.yaml");
  std::ofstream(path) << "%YAML:1.0\nrobot:\n" << body;
  try {
    tools::LoadAppConfig(path);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

std::string RobotSimError(const std::string& body) {
  test::ScopedTempDir dir("robot_sim_config_error");
  const std::string path = dir.Join("s.yaml");
  std::ofstream(path) << "%YAML:1.0\nrobot_sim:\n" << body;
  try {
    tools::robot_sim::LoadRobotSimConfig(path);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(RobotConfig, PaperFileHoldsTheLinkAndEqualsTheCodeDefaults) {
  const tools::AppConfig paper = tools::LoadAppConfig(kPaperConfig);
  const PolicyOptions d;
  const PolicyOptions& p = paper.robot;
  // 32/30 and 16/30 s, written with 7 decimals (kRateTolerance_ns absorbs the rounding).
  EXPECT_NEAR(p.move_period_s, d.move_period_s, 1e-6);
  EXPECT_NEAR(p.head_period_s, d.head_period_s, 1e-6);
  EXPECT_EQ(p.min_longitudinal_move_m, d.min_longitudinal_move_m);
  EXPECT_EQ(p.min_lateral_move_m, d.min_lateral_move_m);
  EXPECT_EQ(p.max_speed_mps, d.max_speed_mps);
  EXPECT_EQ(p.doubtful_speed_scale, d.doubtful_speed_scale);
  EXPECT_EQ(p.doubtful_speed_scale, 0.5);
  EXPECT_EQ(p.pan_min_rad, d.pan_min_rad);
  EXPECT_EQ(p.pan_max_rad, d.pan_max_rad);
  EXPECT_EQ(p.tilt_min_rad, d.tilt_min_rad);
  EXPECT_EQ(p.tilt_max_rad, d.tilt_max_rad);
  EXPECT_EQ(p.p_W_WE_m, d.p_W_WE_m);
  EXPECT_EQ(p.max_target_abs_m, d.max_target_abs_m);
  EXPECT_EQ(p.resume_after_fault_s, d.resume_after_fault_s);
  EXPECT_EQ(p.link.address, d.link.address);
  EXPECT_EQ(p.link.address, "tcp://127.0.0.1:7420");
  EXPECT_EQ(p.link.connect_timeout_s, d.link.connect_timeout_s);
  EXPECT_EQ(p.link.reconnect_min_s, d.link.reconnect_min_s);
  EXPECT_EQ(p.link.reconnect_max_s, d.link.reconnect_max_s);
  EXPECT_EQ(p.link.heartbeat_period_s, d.link.heartbeat_period_s);
  EXPECT_EQ(p.link.response_timeout_s, d.link.response_timeout_s);
  EXPECT_EQ(p.link.shutdown_timeout_s, d.link.shutdown_timeout_s);
  EXPECT_EQ(p.link.estimator_timeout_s, d.link.estimator_timeout_s);
  EXPECT_EQ(p.link.max_write_buffer_bytes, d.link.max_write_buffer_bytes);
}

TEST(RobotConfig, PolicyAndSimulatedRobotAgreeOnTheLimits) {
  // The policy's limits must lie within what the robot accepts, or its commands would be refused.
  const tools::AppConfig paper = tools::LoadAppConfig(kPaperConfig);
  const tools::robot_sim::RobotSimOptions sim =
      tools::robot_sim::LoadRobotSimConfig(kRobotSimConfig);
  EXPECT_EQ(LimitsExceeding(PolicyCommandLimits(paper.robot), RobotModel(sim.model).limits()), "");
  // The heartbeat comfortably inside the robot's timeout.
  EXPECT_LT(2.0 * paper.robot.link.heartbeat_period_s, sim.heartbeat_timeout_s);
}

TEST(RobotConfig, LinkErrorsNameTheKey) {
  EXPECT_THAT(
      RobotSectionError("  link:\n    address: \"udp://1.2.3.4:5\"\n"),
      HasSubstr("robot.link.address': address 'udp://1.2.3.4:5': only tcp:// is supported"));
  EXPECT_THAT(RobotSectionError("  link:\n    address: \"tcp://localhost\"\n"),
              HasSubstr("missing ':PORT'"));
  EXPECT_THAT(RobotSectionError("  link:\n    address: \"tcp://localhost:0\"\n"),
              HasSubstr("port 0"));
  EXPECT_THAT(RobotSectionError("  link:\n    heartbeat_period_s: 1.5\n"),
              HasSubstr("robot.link.heartbeat_period_s': must be below response_timeout_s"));
  EXPECT_THAT(RobotSectionError("  link:\n    reconnect_min_s: 3.0\n"),
              HasSubstr("robot.link.reconnect_max_s"));
  EXPECT_THAT(RobotSectionError("  link:\n    shutdown_timeout_s: -1.0\n"),
              HasSubstr("robot.link.shutdown_timeout_s"));
  EXPECT_THAT(RobotSectionError("  link:\n    retries: 3\n"),
              HasSubstr("unknown key 'robot.link.retries'"));
  EXPECT_THAT(RobotSectionError("  max_target_abs_m: 0.0\n"), HasSubstr("robot.max_target_abs_m"));
}

TEST(RobotConfig, DoubtfulSpeedScaleMustLieInZeroToOne) {
  // 0 would be a stop (the inconsistent verdict's), above 1 faster than a trusted estimate.
  for (const char* bad : {"0.0", "-0.2", "1.5"}) {
    EXPECT_THAT(RobotSectionError(std::string("  doubtful_speed_scale: ") + bad + "\n"),
                HasSubstr("'robot.doubtful_speed_scale'"))
        << bad;
  }
  EXPECT_THAT(RobotSectionError("  doubtful_speed_scale: 0.0\n"), HasSubstr("must be above 0"));
  EXPECT_THAT(RobotSectionError("  doubtful_speed_scale: 1.5\n"), HasSubstr("out of range [0, 1]"));
  // The bounds' inside loads, 1 (no slowing) included.
  for (const char* good : {"0.25", "1.0"}) {
    EXPECT_EQ(RobotSectionError(std::string("  doubtful_speed_scale: ") + good + "\n"), "") << good;
  }
}

TEST(RobotConfig, AddressesParse) {
  RobotAddress a;
  std::string error;
  ASSERT_TRUE(ParseRobotAddress("tcp://127.0.0.1:7420", &a, &error)) << error;
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 7420);
  ASSERT_TRUE(ParseRobotAddress("localhost:0", &a, &error)) << error;
  EXPECT_EQ(a.port, 0);
  ASSERT_TRUE(ParseRobotAddress("tcp://[::1]:9", &a, &error)) << error;
  EXPECT_EQ(a.host, "::1");
  EXPECT_EQ(FormatRobotAddress(a), "tcp://[::1]:9");
  EXPECT_FALSE(ParseRobotAddress("tcp://:80", &a, &error));
  EXPECT_THAT(error, HasSubstr("missing host"));
  EXPECT_FALSE(ParseRobotAddress("host:65536", &a, &error));
  EXPECT_FALSE(ParseRobotAddress("host:http", &a, &error));
  EXPECT_FALSE(ParseRobotAddress("[::1]9", &a, &error));
}

TEST(RobotSimConfig, FileEqualsTheCodeDefaults) {
  const tools::robot_sim::RobotSimOptions f = tools::robot_sim::LoadRobotSimConfig(kRobotSimConfig);
  const tools::robot_sim::RobotSimOptions d;
  EXPECT_EQ(f.robot_name, d.robot_name);
  EXPECT_EQ(f.step_s, d.step_s);
  EXPECT_EQ(f.state_period_s, d.state_period_s);
  EXPECT_EQ(f.heartbeat_timeout_s, d.heartbeat_timeout_s);
  EXPECT_EQ(f.max_send_buffer_bytes, d.max_send_buffer_bytes);
  EXPECT_EQ(f.max_read_bytes_per_tick, d.max_read_bytes_per_tick);
  EXPECT_EQ(f.hello_timeout_s, d.hello_timeout_s);
  EXPECT_EQ(f.max_pending_connections, d.max_pending_connections);
  EXPECT_EQ(f.model.max_speed_mps, d.model.max_speed_mps);
  EXPECT_EQ(f.model.max_speed_mps, 0.3);
  EXPECT_EQ(f.model.max_accel_mps2, d.model.max_accel_mps2);
  EXPECT_EQ(f.model.max_decel_mps2, d.model.max_decel_mps2);
  EXPECT_EQ(f.model.max_turn_rate_radps, d.model.max_turn_rate_radps);
  EXPECT_EQ(f.model.max_turn_accel_radps2, d.model.max_turn_accel_radps2);
  EXPECT_EQ(f.model.heading_tolerance_rad, d.model.heading_tolerance_rad);
  EXPECT_EQ(f.model.replan_heading_rad, d.model.replan_heading_rad);
  EXPECT_EQ(f.model.heading_gain_per_s, d.model.heading_gain_per_s);
  EXPECT_EQ(f.model.arrival_tolerance_m, d.model.arrival_tolerance_m);
  EXPECT_EQ(f.model.max_target_abs_m, d.model.max_target_abs_m);
  EXPECT_EQ(f.model.pan_min_rad, d.model.pan_min_rad);
  EXPECT_EQ(f.model.pan_max_rad, d.model.pan_max_rad);
  EXPECT_EQ(f.model.tilt_min_rad, d.model.tilt_min_rad);
  EXPECT_EQ(f.model.tilt_max_rad, d.model.tilt_max_rad);
  EXPECT_EQ(f.model.head_max_rate_radps, d.model.head_max_rate_radps);
  EXPECT_LE(f.state_period_s, 0.1);  // the protocol's 10 Hz
}

TEST(RobotSimConfig, ErrorsNameTheKey) {
  EXPECT_THAT(RobotSimError("  state_period_s: 0.2\n"), HasSubstr("robot_sim.state_period_s"));
  EXPECT_THAT(RobotSimError("  step_s: 0.08\n"),
              HasSubstr("robot_sim.step_s': must not exceed state_period_s"));
  EXPECT_THAT(RobotSimError("  base:\n    max_speed_mps: 0\n"),
              HasSubstr("robot_sim.base.max_speed_mps"));
  EXPECT_THAT(RobotSimError("  base:\n    replan_heading_rad: 0.01\n"),
              HasSubstr("robot_sim.base.replan_heading_rad"));
  EXPECT_THAT(RobotSimError("  head:\n    pan_min_rad: 1.0\n    pan_max_rad: 0.5\n"),
              HasSubstr("robot_sim.head.pan_max_rad"));
  EXPECT_THAT(RobotSimError("  head:\n    max_rate: 1.0\n"),
              HasSubstr("unknown key 'robot_sim.head.max_rate'"));
  EXPECT_THAT(RobotSimError("  wheels: 2\n"), HasSubstr("unknown key 'robot_sim.wheels'"));
}

}  // namespace
}  // namespace mimic::robot
