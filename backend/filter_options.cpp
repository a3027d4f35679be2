#include "backend/filter_options.h"

#include <cmath>

namespace mimic::backend {

using core::Range;

namespace {

// Unit quaternions in configs are written (w, x, y, z); anything this far from unit length
// is a typo rather than rounding.
constexpr double kUnitQuaternionTolerance = 1e-6;

ProcessNoiseOptions LoadProcess(const core::ConfigNode& node) {
  ProcessNoiseOptions o;
  o.sigma_jerk_mps3 = node.GetDouble("sigma_jerk_mps3", o.sigma_jerk_mps3, Range::Positive());
  o.sigma_angular_accel_radps2 =
      node.GetDouble("sigma_angular_accel_radps2", o.sigma_angular_accel_radps2, Range::Positive());
  o.sigma_bias_rate_mps3 =
      node.GetDouble("sigma_bias_rate_mps3", o.sigma_bias_rate_mps3, Range::AtLeast(0.0));
  o.nominal_period_s = node.GetDouble("nominal_period_s", o.nominal_period_s, Range::Positive());
  return o;
}

MeasurementNoiseOptions LoadMeasurement(const core::ConfigNode& node) {
  MeasurementNoiseOptions o;
  o.sigma_orientation = node.GetDouble("sigma_orientation", o.sigma_orientation, Range::Positive());
  o.sigma_accel_mps2 = node.GetDouble("sigma_accel_mps2", o.sigma_accel_mps2, Range::Positive());
  o.sigma_pixel_px = node.GetDouble("sigma_pixel_px", o.sigma_pixel_px, Range::Positive());
  return o;
}

MapManagementOptions LoadMap(const core::ConfigNode& node) {
  MapManagementOptions o;
  o.min_attempts_before_deletion =
      node.GetInt("min_attempts_before_deletion", o.min_attempts_before_deletion, Range::AtLeast(1));
  o.min_success_ratio = node.GetDouble("min_success_ratio", o.min_success_ratio, Range::Between(0.0, 1.0));
  o.known_feature_sigma_m =
      node.GetDouble("known_feature_sigma_m", o.known_feature_sigma_m, Range::AtLeast(0.0));
  return o;
}

SensorSwitches LoadSwitches(const core::ConfigNode& node) {
  SensorSwitches o;
  o.use_vision = node.GetBool("use_vision", o.use_vision);
  o.use_orientation = node.GetBool("use_orientation", o.use_orientation);
  o.use_accelerometer = node.GetBool("use_accelerometer", o.use_accelerometer);
  return o;
}

std::vector<KnownFeature> LoadKnownFeatures(const core::ConfigNode& node, const std::string& key) {
  std::vector<KnownFeature> out;
  for (const core::ConfigNode& element : node.Sequence(key)) {
    KnownFeature f;
    f.name = element.RequireString("name");
    f.p_W_m = element.RequireVector("p_W_m", 3);
    f.patch_file = element.GetString("patch_file", "");
    out.push_back(f);
  }
  return out;
}

Eigen::Quaterniond LoadUnitQuaternion(const core::ConfigNode& node, const std::string& key) {
  const Eigen::VectorXd wxyz = node.GetVector(key, Eigen::Vector4d(1.0, 0.0, 0.0, 0.0));
  if (std::abs(wxyz.norm() - 1.0) > kUnitQuaternionTolerance) {
    node.Fail(key, "must be a unit quaternion (w, x, y, z)");
  }
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

}  // namespace

FilterOptions LoadFilterOptions(const core::ConfigNode& node) {
  FilterOptions o;
  if (node.Has("process_noise")) o.process = LoadProcess(node.Section("process_noise"));
  if (node.Has("measurement_noise")) o.measurement = LoadMeasurement(node.Section("measurement_noise"));
  if (node.Has("map")) o.map = LoadMap(node.Section("map"));
  if (node.Has("sensors")) o.sensors = LoadSwitches(node.Section("sensors"));
  o.gravity_mps2 = node.GetDouble("gravity_mps2", o.gravity_mps2, Range::Positive());
  o.q_IS = LoadUnitQuaternion(node, "q_IS_wxyz");
  o.initial_sigma_velocity_mps =
      node.GetDouble("initial_sigma_velocity_mps", o.initial_sigma_velocity_mps, Range::AtLeast(0.0));
  o.initial_sigma_angular_velocity_radps = node.GetDouble(
      "initial_sigma_angular_velocity_radps", o.initial_sigma_angular_velocity_radps, Range::AtLeast(0.0));
  o.initial_sigma_accel_mps2 =
      node.GetDouble("initial_sigma_accel_mps2", o.initial_sigma_accel_mps2, Range::AtLeast(0.0));
  o.initial_sigma_bias_mps2 =
      node.GetDouble("initial_sigma_bias_mps2", o.initial_sigma_bias_mps2, Range::AtLeast(0.0));
  o.initial_p_WI_m = node.GetVector("initial_p_WI_m", o.initial_p_WI_m);
  if (!o.initial_p_WI_m.allFinite()) {
    node.Fail("initial_p_WI_m", "must be 3 finite numbers (x, y, z) in m");
  }
  o.initial_q_WI = LoadUnitQuaternion(node, "initial_q_WI_wxyz");
  o.initial_sigma_position_m =
      node.GetDouble("initial_sigma_position_m", o.initial_sigma_position_m, Range::AtLeast(0.0));
  o.initial_sigma_orientation_rad = node.GetDouble("initial_sigma_orientation_rad",
                                                   o.initial_sigma_orientation_rad, Range::AtLeast(0.0));
  o.alignment_window_s = node.GetDouble("alignment_window_s", o.alignment_window_s, Range::AtLeast(0.0));
  if (node.Has("known_features")) o.known_features = LoadKnownFeatures(node, "known_features");
  return o;
}

}  // namespace mimic::backend
