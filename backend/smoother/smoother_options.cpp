#include "backend/smoother/smoother_options.h"

#include "backend/orientation_noise.h"
#include "core/rotation.h"

namespace mimic::backend::smoother {
namespace {

using core::Range;

KeyframeSelectionOptions LoadKeyframes(const core::ConfigNode& node, KeyframeSelectionOptions o) {
  o.min_parallax_px = node.GetDouble("min_parallax_px", o.min_parallax_px, Range::AtLeast(0.0));
  o.min_interval_s = node.GetDouble("min_interval_s", o.min_interval_s, Range::AtLeast(0.0));
  o.max_interval_s = node.GetDouble("max_interval_s", o.max_interval_s, Range::AtLeast(0.0));
  if (o.max_interval_s < o.min_interval_s) {
    node.Fail("max_interval_s", "must not be below min_interval_s");
  }
  return o;
}

SolverOptions LoadSolver(const core::ConfigNode& node, SolverOptions o) {
  o.max_iterations = node.GetInt("max_iterations", o.max_iterations, Range::AtLeast(1));
  o.max_solve_time_s = node.GetDouble("max_solve_time_s", o.max_solve_time_s, Range::Positive());
  o.num_threads = node.GetInt("num_threads", o.num_threads, Range::AtLeast(1));
  return o;
}

}  // namespace

Eigen::Quaterniond AlignmentForSmoother(const SmootherOptions& o, const Eigen::Quaterniond& q_WO) {
  return o.alignment_yaw_only ? core::RotationAboutVertical(q_WO) : q_WO.normalized();
}

SmootherOptions LoadSmootherOptions(const core::ConfigNode& node, const FilterOptions& filter) {
  SmootherOptions o;
  o.window_keyframes = node.GetInt("window_keyframes", o.window_keyframes, Range::AtLeast(2));
  if (node.Has("keyframes")) o.keyframes = LoadKeyframes(node.Section("keyframes"), o.keyframes);
  if (node.Has("solver")) o.solver = LoadSolver(node.Section("solver"), o.solver);
  o.noise.huber_sigma = node.GetDouble("huber_sigma", o.noise.huber_sigma, Range::Positive());
  o.marginalization_eigenvalue_floor = node.GetDouble(
      "marginalization_eigenvalue_floor", o.marginalization_eigenvalue_floor, Range::Positive());
  o.min_observations = node.GetInt("min_observations", o.min_observations, Range::AtLeast(2));
  o.queue_capacity = node.GetInt("queue_capacity", o.queue_capacity, Range::AtLeast(1));
  o.alignment_yaw_only = node.GetBool("alignment_yaw_only", o.alignment_yaw_only);
  o.start_prior.min_sigma_position_m = node.GetDouble(
      "min_start_sigma_position_m", o.start_prior.min_sigma_position_m, Range::Positive());
  o.start_prior.min_sigma_orientation_rad = node.GetDouble(
      "min_start_sigma_orientation_rad", o.start_prior.min_sigma_orientation_rad, Range::Positive());
  o.start_prior.sigma_focal_scale = node.GetDouble(
      "sigma_focal_scale", o.start_prior.sigma_focal_scale, Range::Between(0.0, 1.0));
  if (node.Has("consistency")) {
    const core::ConfigNode c = node.Section("consistency");
    ConsistencyOptions& m = o.consistency;
    m.window_keyframes = c.GetInt("window_keyframes", m.window_keyframes, Range::AtLeast(1));
    m.nis_window_s = c.GetDouble("nis_window_s", m.nis_window_s, Range::Positive());
    m.doubtful_probability =
        c.GetDouble("doubtful_probability", m.doubtful_probability, Range::Between(0.5, 1.0));
    m.inconsistent_probability = c.GetDouble("inconsistent_probability",
                                             m.inconsistent_probability, Range::Between(0.5, 1.0));
    if (!(m.inconsistent_probability >= m.doubtful_probability) || m.inconsistent_probability >= 1.0) {
      c.Fail("inconsistent_probability", "must lie in [doubtful_probability, 1)");
    }
    m.min_window_keyframes =
        c.GetInt("min_window_keyframes", m.min_window_keyframes, Range::AtLeast(1));
    m.check_features = c.GetBool("check_features", m.check_features);
    m.min_feature_observations =
        c.GetInt("min_feature_observations", m.min_feature_observations, Range::AtLeast(2));
    m.min_calibration_information = c.GetDouble(
        "min_calibration_information", m.min_calibration_information, Range::Between(0.0, 1.0));
  }

  return WithFilterNoise(o, filter);
}

SmootherOptions WithFilterNoise(SmootherOptions o, const FilterOptions& filter) {
  // The residuals weigh each measurement as the filter does.
  o.noise.sigma_pixel_px = filter.measurement.sigma_pixel_px;
  o.noise.orientation_covariance_W_rad2 = OrientationErrorCovariance_W(filter.measurement);
  o.noise.sigma_accel_mps2 = filter.measurement.sigma_accel_mps2;
  o.noise.sigma_bias_rate_mps3 = filter.process.sigma_bias_rate_mps3;
  o.noise.sigma_gyro_radps = filter.measurement.sigma_gyro_radps;
  o.noise.gravity_mps2 = filter.gravity_mps2;
  o.noise.use_orientation = filter.sensors.use_orientation;
  o.noise.use_accelerometer = filter.sensors.use_accelerometer;
  o.noise.use_gyroscope = filter.sensors.use_gyroscope;
  o.start_prior.sigma_velocity_mps = filter.initial_sigma_velocity_mps;
  o.start_prior.sigma_bias_mps2 = filter.initial_sigma_bias_mps2;
  o.start_prior.sigma_alignment_rad = filter.initial_sigma_alignment_rad;
  return o;
}

RefineOptions LoadRefineOptions(const core::ConfigNode& node) {
  RefineOptions o;
  if (node.Has("keyframes")) o.keyframes = LoadKeyframes(node.Section("keyframes"), o.keyframes);
  if (node.Has("solver")) o.solver = LoadSolver(node.Section("solver"), o.solver);
  o.point_prior_sigma_m =
      node.GetDouble("point_prior_sigma_m", o.point_prior_sigma_m, Range::AtLeast(0.0));
  o.min_triangulation_angle_deg = node.GetDouble(
      "min_triangulation_angle_deg", o.min_triangulation_angle_deg, Range::Between(0.0, 90.0));
  o.max_reprojection_rms_sigma = node.GetDouble("max_reprojection_rms_sigma",
                                                o.max_reprojection_rms_sigma, Range::Positive());
  o.max_point_sigma_m = node.GetDouble("max_point_sigma_m", o.max_point_sigma_m, Range::Positive());
  return o;
}

}  // namespace mimic::backend::smoother
