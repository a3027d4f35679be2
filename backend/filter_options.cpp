#include "backend/filter_options.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <filesystem>
#include <sstream>
#include <string>

namespace mimic::backend {

using core::Range;

namespace {

// Unit quaternions in configs are written (w, x, y, z); anything this far from unit length
// is a typo rather than rounding.
constexpr double kUnitQuaternionTolerance = 1e-6;
// A camera-inertial offset beyond half a second is a broken clock, not a latency; the
// exposure-pose extrapolation (exposure_pose.h) would not hold over it either.
constexpr double kMaxTimeOffset_s = 0.5;

// A standard deviation is squared into a covariance, multiplied with Jacobians and inverted in
// the gain. Beyond this, in the key's SI unit (1000 km, 10^6 rad/s, ...), no value means
// anything physical, and it keeps squares and products far from double's range: 1e200 passed
// a bare lower bound and overflowed the initial covariance into a CHECK (issue 23).
constexpr double kMaxSigma = 1e6;
Range Sigma() { return Range::Between(0.0, kMaxSigma); }
Range PositiveSigma() { return Range::Between(std::numeric_limits<double>::min(), kMaxSigma); }

// A patch_file may start from the data folder, named like the tests' (tests/test_data.h).
constexpr char kDataDirVariable[] = "${MIMIC_DATA_DIR}";
constexpr char kDataDirEnvironment[] = "MIMIC_DATA_DIR";
constexpr char kDefaultDataDir[] = "../shared/data";  // from the project root, as README says

// The patch file as the estimator opens it: ${MIMIC_DATA_DIR} expanded (the environment
// variable, else ../shared/data from the working directory), and any other relative path
// taken from the config file's folder, so a config and its patches can move together.
std::string ResolvePatchFile(const core::ConfigNode& node, const std::string& key,
                             const std::string& value) {
  namespace fs = std::filesystem;
  std::string path = value;
  const size_t at = path.find(kDataDirVariable);
  bool from_data_dir = false;
  if (at != std::string::npos) {
    if (at != 0) node.Fail(key, std::string(kDataDirVariable) + " may only start the path");
    const char* env = std::getenv(kDataDirEnvironment);
    const std::string data_dir = (env != nullptr && *env != '\0') ? env : kDefaultDataDir;
    path = data_dir + path.substr(std::string(kDataDirVariable).size());
    from_data_dir = true;
  }
  fs::path resolved(path);
  if (!from_data_dir && resolved.is_relative()) {
    resolved = fs::path(node.file()).parent_path() / resolved;
  }
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec)) {
    node.Fail(key, "no such patch file " + resolved.string() +
                       (from_data_dir ? std::string(" (") + kDataDirVariable + " is $" +
                                            kDataDirEnvironment + ", default " + kDefaultDataDir +
                                            " from the working directory)"
                                      : std::string(" (relative paths start at the config file's folder)")));
  }
  return resolved.lexically_normal().string();
}

KnownFeatureBootstrapOptions LoadBootstrap(const core::ConfigNode& node) {
  KnownFeatureBootstrapOptions o;
  o.use_pnp = node.GetBool("use_pnp", o.use_pnp);
  o.search_radius_px = node.GetDouble("search_radius_px", o.search_radius_px, Range::AtLeast(0.0));
  o.max_normalized_ssd =
      node.GetDouble("max_normalized_ssd", o.max_normalized_ssd, Range::Between(0.0, 4.0));
  o.candidates_per_feature =
      node.GetInt("candidates_per_feature", o.candidates_per_feature, Range::AtLeast(1));
  o.min_features = node.GetInt("min_features", o.min_features, Range::AtLeast(4));
  o.max_reprojection_error_px =
      node.GetDouble("max_reprojection_error_px", o.max_reprojection_error_px, Range::Positive());
  o.sigma_pixel_px = node.GetDouble("sigma_pixel_px", o.sigma_pixel_px, PositiveSigma());
  o.wait_for_pnp = node.GetBool("wait_for_pnp", o.wait_for_pnp);
  o.max_wait_frames = node.GetInt("max_wait_frames", o.max_wait_frames, Range::AtLeast(1));
  o.corner_search_radius_px =
      node.GetDouble("corner_search_radius_px", o.corner_search_radius_px, Range::AtLeast(0.0));
  o.corner_tolerance_px = node.GetDouble("corner_tolerance_px", o.corner_tolerance_px, Range::AtLeast(0.0));
  o.verify = node.GetBool("verify", o.verify);
  o.min_verified_features =
      node.GetInt("min_verified_features", o.min_verified_features, Range::AtLeast(4));
  o.max_position_disagreement_m = node.GetDouble(
      "max_position_disagreement_m", o.max_position_disagreement_m, Range::Positive());
  o.max_orientation_disagreement_rad = node.GetDouble(
      "max_orientation_disagreement_rad", o.max_orientation_disagreement_rad, Range::Positive());
  o.probation_s = node.GetDouble("probation_s", o.probation_s, Range::AtLeast(0.0));
  o.probation_min_known_matched =
      node.GetInt("probation_min_known_matched", o.probation_min_known_matched, Range::AtLeast(1));
  if (o.corner_search_radius_px > 0.0 && !(o.corner_tolerance_px < o.corner_search_radius_px)) {
    std::ostringstream message;
    message << "must be below corner_search_radius_px (" << o.corner_search_radius_px
            << "), or no corner is ever cut at";
    node.Fail("corner_tolerance_px", message.str());
  }
  if (o.probation_min_known_matched > o.min_verified_features) {
    node.Fail("probation_min_known_matched",
              "must not exceed min_verified_features (" + std::to_string(o.min_verified_features) +
                  "): a start verified on that many could never pass its probation");
  }
  if (o.verify && !(o.corner_search_radius_px > 0.0)) {
    node.Fail("corner_search_radius_px",
              "must be above 0 with verify: true (the known features' corners are found within it)");
  }
  return o;
}

ProcessNoiseOptions LoadProcess(const core::ConfigNode& node) {
  ProcessNoiseOptions o;
  o.sigma_jerk_mps3 = node.GetDouble("sigma_jerk_mps3", o.sigma_jerk_mps3, PositiveSigma());
  o.sigma_angular_accel_radps2 =
      node.GetDouble("sigma_angular_accel_radps2", o.sigma_angular_accel_radps2, PositiveSigma());
  o.sigma_bias_rate_mps3 =
      node.GetDouble("sigma_bias_rate_mps3", o.sigma_bias_rate_mps3, Sigma());
  o.sigma_point_drift_m_per_sqrt_s = node.GetDouble(
      "sigma_point_drift_m_per_sqrt_s", o.sigma_point_drift_m_per_sqrt_s, Sigma());
  o.sigma_jerk_with_accelerometer_mps3 =
      node.GetDouble("sigma_jerk_with_accelerometer_mps3", o.sigma_jerk_with_accelerometer_mps3,
                     PositiveSigma());
  o.nominal_period_s = node.GetDouble("nominal_period_s", o.nominal_period_s, Range::Positive());
  return o;
}

MeasurementNoiseOptions LoadMeasurement(const core::ConfigNode& node) {
  MeasurementNoiseOptions o;
  o.sigma_orientation = node.GetDouble("sigma_orientation", o.sigma_orientation, PositiveSigma());
  o.sigma_orientation_heading_rad = node.GetDouble(
      "sigma_orientation_heading_rad", o.sigma_orientation_heading_rad, Sigma());
  o.sigma_orientation_tilt_rad = node.GetDouble("sigma_orientation_tilt_rad",
                                                o.sigma_orientation_tilt_rad, Sigma());
  if ((o.sigma_orientation_heading_rad > 0.0) != (o.sigma_orientation_tilt_rad > 0.0)) {
    node.Fail("sigma_orientation_tilt_rad",
              "set both sigma_orientation_heading_rad and sigma_orientation_tilt_rad, or neither");
  }
  o.sigma_accel_mps2 = node.GetDouble("sigma_accel_mps2", o.sigma_accel_mps2, PositiveSigma());
  o.sigma_pixel_px = node.GetDouble("sigma_pixel_px", o.sigma_pixel_px, PositiveSigma());
  o.sigma_gyro_radps = node.GetDouble("sigma_gyro_radps", o.sigma_gyro_radps, PositiveSigma());
  return o;
}

MapManagementOptions LoadMap(const core::ConfigNode& node) {
  MapManagementOptions o;
  o.feature_initialization =
      node.GetString("feature_initialization", "particles", {"particles", "inverse_depth"}) == "particles"
          ? FeatureInitialization::kParticles
          : FeatureInitialization::kInverseDepth;
  o.initial_inverse_depth_per_m = node.GetDouble("initial_inverse_depth_per_m",
                                                 o.initial_inverse_depth_per_m, Range::Positive());
  o.sigma_inverse_depth_per_m =
      node.GetDouble("sigma_inverse_depth_per_m", o.sigma_inverse_depth_per_m, Range::Positive());
  o.max_linearity_index = node.GetDouble("max_linearity_index", o.max_linearity_index, Range::Positive());
  o.retire_unsearchable_after_frames = node.GetInt(
      "retire_unsearchable_after_frames", o.retire_unsearchable_after_frames, Range::AtLeast(0));
  o.min_attempts_before_deletion =
      node.GetInt("min_attempts_before_deletion", o.min_attempts_before_deletion, Range::AtLeast(1));
  o.min_success_ratio = node.GetDouble("min_success_ratio", o.min_success_ratio, Range::Between(0.0, 1.0));
  o.known_feature_sigma_m =
      node.GetDouble("known_feature_sigma_m", o.known_feature_sigma_m, Sigma());
  o.max_point_features = node.GetInt("max_point_features", o.max_point_features, Range::AtLeast(0));
  return o;
}

OutlierOptions LoadOutliers(const core::ConfigNode& node) {
  OutlierOptions o;
  o.chi2_gate = node.GetDouble("chi2_gate", o.chi2_gate, Range::Positive());
  o.one_point_ransac = node.GetBool("one_point_ransac", o.one_point_ransac);
  o.ransac_inlier_threshold_px =
      node.GetDouble("ransac_inlier_threshold_px", o.ransac_inlier_threshold_px, Range::Positive());
  o.ransac_min_matches = node.GetInt("ransac_min_matches", o.ransac_min_matches, Range::AtLeast(2));
  return o;
}

TimeOffsetOptions LoadTimeOffset(const core::ConfigNode& node) {
  TimeOffsetOptions o;
  o.estimate = node.GetBool("estimate", o.estimate);
  o.initial_s = node.GetDouble("initial_s", o.initial_s,
                               Range::Between(-kMaxTimeOffset_s, kMaxTimeOffset_s));
  o.sigma_s = node.GetDouble("sigma_s", o.sigma_s, Range::Between(0.0, kMaxTimeOffset_s));
  o.random_walk_s_per_sqrt_s =
      node.GetDouble("random_walk_s_per_sqrt_s", o.random_walk_s_per_sqrt_s, Sigma());
  o.min_motion_chi2 = node.GetDouble("min_motion_chi2", o.min_motion_chi2, Range::AtLeast(0.0));
  o.rotation_from_gyro = node.GetBool("rotation_from_gyro", o.rotation_from_gyro);
  o.gyro_min_window_s = node.GetDouble("gyro_min_window_s", o.gyro_min_window_s, Range::Positive());
  if (o.estimate && !(o.sigma_s > 0.0)) node.Fail("sigma_s", "must be positive when estimate is true");
  return o;
}

SensorSwitches LoadSwitches(const core::ConfigNode& node) {
  SensorSwitches o;
  o.use_vision = node.GetBool("use_vision", o.use_vision);
  o.use_orientation = node.GetBool("use_orientation", o.use_orientation);
  o.use_accelerometer = node.GetBool("use_accelerometer", o.use_accelerometer);
  o.use_gyroscope = node.GetBool("use_gyroscope", o.use_gyroscope);
  return o;
}

std::vector<KnownFeature> LoadKnownFeatures(const core::ConfigNode& node, const std::string& key) {
  std::vector<KnownFeature> out;
  for (const core::ConfigNode& element : node.Sequence(key)) {
    KnownFeature f;
    f.name = element.RequireString("name");
    f.p_W_m = element.RequireVector("p_W_m", 3);
    f.patch_file = element.GetString("patch_file", "");
    if (!f.patch_file.empty()) f.patch_file = ResolvePatchFile(element, "patch_file", f.patch_file);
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
  if (node.Has("outliers")) o.outliers = LoadOutliers(node.Section("outliers"));
  if (node.Has("time_offset")) o.time_offset = LoadTimeOffset(node.Section("time_offset"));
  if (node.Has("sensors")) o.sensors = LoadSwitches(node.Section("sensors"));
  o.gravity_mps2 = node.GetDouble("gravity_mps2", o.gravity_mps2, Range::Positive());
  o.q_IS = LoadUnitQuaternion(node, "q_IS_wxyz");
  o.initial_sigma_velocity_mps =
      node.GetDouble("initial_sigma_velocity_mps", o.initial_sigma_velocity_mps, Sigma());
  o.initial_sigma_angular_velocity_radps = node.GetDouble(
      "initial_sigma_angular_velocity_radps", o.initial_sigma_angular_velocity_radps, Sigma());
  o.initial_sigma_accel_mps2 =
      node.GetDouble("initial_sigma_accel_mps2", o.initial_sigma_accel_mps2, Sigma());
  o.initial_sigma_bias_mps2 =
      node.GetDouble("initial_sigma_bias_mps2", o.initial_sigma_bias_mps2, Sigma());
  o.initial_p_WI_m = node.GetVector("initial_p_WI_m", o.initial_p_WI_m);
  if (!o.initial_p_WI_m.allFinite()) {
    node.Fail("initial_p_WI_m", "must be 3 finite numbers (x, y, z) in m");
  }
  o.initial_q_WI = LoadUnitQuaternion(node, "initial_q_WI_wxyz");
  o.initial_sigma_position_m =
      node.GetDouble("initial_sigma_position_m", o.initial_sigma_position_m, Sigma());
  o.initial_sigma_orientation_rad = node.GetDouble("initial_sigma_orientation_rad",
                                                   o.initial_sigma_orientation_rad, Sigma());
  o.alignment_window_s = node.GetDouble("alignment_window_s", o.alignment_window_s, Range::AtLeast(0.0));
  o.initial_sigma_alignment_rad = node.GetDouble("initial_sigma_alignment_rad",
                                                 o.initial_sigma_alignment_rad, Sigma());
  if (node.Has("bootstrap")) o.bootstrap = LoadBootstrap(node.Section("bootstrap"));
  if (node.Has("known_features")) o.known_features = LoadKnownFeatures(node, "known_features");
  // A verified start needs what it verifies with: the PnP on patch files, or enough known
  // features without one whose corners can be found; otherwise the run would wait for ever.
  const auto with_patch = std::count_if(o.known_features.begin(), o.known_features.end(),
                                        [](const KnownFeature& f) { return !f.patch_file.empty(); });
  const int corner_features = static_cast<int>(o.known_features.size() - with_patch);
  const bool pnp_start = o.bootstrap.use_pnp && with_patch > 0;
  if (node.Has("known_features") && o.sensors.use_vision && o.bootstrap.verify && !pnp_start &&
      corner_features < o.bootstrap.min_verified_features) {
    node.Fail("bootstrap.verify",
              "a verified start needs bootstrap.use_pnp with patch files, or at least "
              "bootstrap.min_verified_features (" + std::to_string(o.bootstrap.min_verified_features) +
              ") known features without a patch file; the config has " +
              std::to_string(corner_features) + (o.bootstrap.use_pnp ? "" : " and use_pnp: false"));
  }
  return o;
}

}  // namespace mimic::backend
