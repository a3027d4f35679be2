// configs/paper.yaml carries the paper's parameters, and the loader rejects what is wrong.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"

namespace mimic::tools {
namespace {

using ::testing::HasSubstr;

constexpr char kPaperConfig[] = "configs/paper.yaml";  // tests run from the project root

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ErrorLoading(const std::string& path) {
  try {
    LoadAppConfig(path);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(PaperConfig, HoldsThePapersParameters) {
  const AppConfig config = LoadAppConfig(kPaperConfig);
  // Sec. IV.A: system and measurement noise.
  EXPECT_DOUBLE_EQ(config.filter.process.sigma_jerk_mps3, 6.0);
  EXPECT_DOUBLE_EQ(config.filter.process.sigma_angular_accel_radps2, 9.0);
  EXPECT_DOUBLE_EQ(config.filter.process.sigma_bias_rate_mps3, 1.0e-5);
  EXPECT_DOUBLE_EQ(config.filter.measurement.sigma_orientation, 3.0e-3);
  EXPECT_DOUBLE_EQ(config.filter.measurement.sigma_accel_mps2, 0.5);
  EXPECT_DOUBLE_EQ(config.filter.measurement.sigma_pixel_px, 1.0);
  // Sec. IV.A: the screen corners, with x^W to the user's left (docs/design.md).
  ASSERT_EQ(config.filter.known_features.size(), 4u);
  const double half_width_m = 1.22 / 2.0;
  const double half_height_m = 0.91 / 2.0;
  for (const auto& f : config.filter.known_features) {
    EXPECT_DOUBLE_EQ(std::abs(f.p_W_m.x()), half_width_m) << f.name;
    EXPECT_DOUBLE_EQ(std::abs(f.p_W_m.y()), half_height_m) << f.name;
    EXPECT_DOUBLE_EQ(f.p_W_m.z(), 2.0) << f.name;
  }
  // Sec. III: depth initialization.
  EXPECT_EQ(config.frontend.depth_init.num_particles, 100);
  EXPECT_DOUBLE_EQ(config.frontend.depth_init.min_depth_m, 0.5);
  EXPECT_DOUBLE_EQ(config.frontend.depth_init.max_depth_m, 5.0);
  EXPECT_EQ(config.frontend.detection.patch_size_px, 11);
  EXPECT_DOUBLE_EQ(config.frontend.matching.search_sigma, 3.0);
  // Sec. IV.C: robot policy (32 and 16 frames at 30 Hz).
  EXPECT_NEAR(config.robot.move_period_s, 32.0 / 30.0, 1e-6);
  EXPECT_NEAR(config.robot.head_period_s, 16.0 / 30.0, 1e-6);
  EXPECT_DOUBLE_EQ(config.robot.min_longitudinal_move_m, 0.2);
  EXPECT_DOUBLE_EQ(config.robot.min_lateral_move_m, 0.8);
  EXPECT_DOUBLE_EQ(config.robot.max_speed_mps, 0.3);
  EXPECT_EQ(config.robot.p_W_WE_m, Eigen::Vector3d(-1.5, -1.5, 0.0));
}

TEST(PaperConfig, DefaultsInCodeEqualThePaperFile) {
  // An empty file gives the code's defaults; they must be the values paper.yaml documents,
  // so that a missing key never changes behaviour.
  test::ScopedTempDir dir("app_config_defaults");
  const std::string empty = dir.Join("empty.yaml");
  std::ofstream(empty) << "%YAML:1.0\nfilter:\n  gravity_mps2: 9.81\n";
  const AppConfig defaults = LoadAppConfig(empty);
  const AppConfig paper = LoadAppConfig(kPaperConfig);
  EXPECT_EQ(defaults.filter.process.sigma_jerk_mps3, paper.filter.process.sigma_jerk_mps3);
  EXPECT_EQ(defaults.filter.measurement.sigma_orientation, paper.filter.measurement.sigma_orientation);
  EXPECT_EQ(defaults.frontend.matching.max_normalized_ssd, paper.frontend.matching.max_normalized_ssd);
  EXPECT_EQ(defaults.frontend.depth_init.max_std_over_mean, paper.frontend.depth_init.max_std_over_mean);
  EXPECT_EQ(defaults.filter.map.min_success_ratio, paper.filter.map.min_success_ratio);
  EXPECT_NEAR(defaults.robot.move_period_s, paper.robot.move_period_s, 1e-6);
  EXPECT_EQ(defaults.robot.tilt_max_rad, paper.robot.tilt_max_rad);
  EXPECT_EQ(defaults.ahrs.kp_per_s, paper.ahrs.kp_per_s);
  EXPECT_EQ(defaults.ahrs.ki_per_s2, paper.ahrs.ki_per_s2);
  EXPECT_EQ(defaults.ahrs.accel_trust_fraction, paper.ahrs.accel_trust_fraction);
  EXPECT_EQ(defaults.smoother.start_prior.sigma_focal_scale,
            paper.smoother.start_prior.sigma_focal_scale);
  EXPECT_EQ(defaults.smoother.consistency.min_calibration_information,
            paper.smoother.consistency.min_calibration_information);
}

TEST(PaperConfig, MisspeltKeyIsRejectedByName) {
  test::ScopedTempDir dir("app_config_typo");
  std::string text = ReadAll(kPaperConfig);
  const std::string key = "sigma_jerk_mps3:";
  text.replace(text.find(key), key.size(), "sigma_jerck_mps3:");
  const std::string path = dir.Join("typo.yaml");
  std::ofstream(path) << text;
  const std::string message = ErrorLoading(path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("filter.process_noise.sigma_jerck_mps3"));
}

TEST(PaperConfig, InconsistentValuesAreRejectedByName) {
  test::ScopedTempDir dir("app_config_range");
  std::string text = ReadAll(kPaperConfig);
  const std::string key = "max_depth_m: 5.0";
  text.replace(text.find(key), key.size(), "max_depth_m: 0.4");
  const std::string path = dir.Join("range.yaml");
  std::ofstream(path) << text;
  EXPECT_THAT(ErrorLoading(path), HasSubstr("frontend.depth_init.max_depth_m"));
}

// The calibration's focal-length σ is a relative error in [0, 1]; a negative one is refused.
TEST(PaperConfig, FocalScaleSigmaOutOfRangeIsRejectedByName) {
  test::ScopedTempDir dir("app_config_focal");
  std::string text = ReadAll(kPaperConfig);
  const std::string key = "sigma_focal_scale: 0.002";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "sigma_focal_scale: -0.01");
  const std::string path = dir.Join("focal.yaml");
  std::ofstream(path) << text;
  EXPECT_THAT(ErrorLoading(path), HasSubstr("smoother.sigma_focal_scale"));
}

}  // namespace
}  // namespace mimic::tools
