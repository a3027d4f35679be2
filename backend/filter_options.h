#pragma once
// Options of the reference EKF (paper Sec. III and IV.A). Defaults are the paper's; the
// config file's `filter:` section overrides them (configs/paper.yaml documents each key).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/config.h"

namespace mimic::backend {

// Standard deviations of the white system noises of Armesto's motion model.
struct ProcessNoiseOptions {
  double sigma_jerk_mps3 = 6.0;             // Q_j = 6.0^2 I
  double sigma_angular_accel_radps2 = 9.0;  // Q_alpha = 9.0^2 I
  double sigma_bias_rate_mps3 = 1.0e-5;     // Q_b' = (1.0e-5)^2 I
  // The step the paper's Q belongs to (its 30 Hz camera period). A step of dt_s uses the noise
  // covariance Q * nominal_period_s / dt_s, so the uncertainty accumulated over a fixed time
  // does not depend on the step rate (backend/motion_model.h, docs/filter.md).
  double nominal_period_s = 1.0 / 30.0;
};

// Standard deviations of the measurement noises.
struct MeasurementNoiseOptions {
  double sigma_orientation = 3.0e-3;  // R_q = (3.0e-3)^2 I, on the quaternion's components
  double sigma_accel_mps2 = 0.5;      // R_a = 0.5^2 I
  double sigma_pixel_px = 1.0;        // R_y = 1.0^2 I
};

// A feature whose world position is known in advance (the screen's corners): it defines W
// and the scale.
struct KnownFeature {
  std::string name;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  std::string patch_file;  // 11x11 grey patch; empty when cut from the first frame instead
};

struct MapManagementOptions {
  int min_attempts_before_deletion = 10;  // judge a feature only after this many attempts
  double min_success_ratio = 0.5;         // delete when successes/attempts falls below this
  double known_feature_sigma_m = 0.0;     // known features enter with this std (0: fixed)
};

struct SensorSwitches {
  bool use_vision = true;
  bool use_orientation = true;
  bool use_accelerometer = true;
};

struct FilterOptions {
  ProcessNoiseOptions process;
  MeasurementNoiseOptions measurement;
  MapManagementOptions map;
  SensorSwitches sensors;
  double gravity_mps2 = 9.81;  // g^W = (0, -gravity, 0)
  // Mounting of the orientation sensor/accelerometer frame S in the interface frame I.
  Eigen::Quaterniond q_IS = Eigen::Quaterniond::Identity();
  // Initial standard deviations of the interface state at bootstrap.
  double initial_sigma_velocity_mps = 0.1;
  double initial_sigma_angular_velocity_radps = 0.1;
  double initial_sigma_accel_mps2 = 1.0;
  double initial_sigma_bias_mps2 = 0.1;
  // The interface's pose at bootstrap, assumed rather than measured until a PnP bootstrap
  // exists: the paper's W has the interface start at the origin facing the screen (I = W).
  // The known features' patches are cut from the first frame where they project from this
  // pose, and R^WO is fixed from it.
  Eigen::Vector3d initial_p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond initial_q_WI = Eigen::Quaterniond::Identity();
  // How far the user may stand from that assumed pose (the known features then correct it).
  double initial_sigma_position_m = 0.0;
  double initial_sigma_orientation_rad = 0.0;
  // R^WO is the mean of R^WI R^IS (R^OS)^-1 over the orientation readings of this window
  // after the bootstrap (R^WI the filter's vision-driven estimate at each reading), during
  // which orientation readings are not applied. 0 is the paper's alignment from one reading,
  // which carries that reading's whole error (InertiaCube3: about 1 deg of yaw) into every
  // later one; 1 s averages ~30 readings while the user stands still at the start.
  double alignment_window_s = 1.0;
  std::vector<KnownFeature> known_features;
};

// Fills and validates the options from the `filter:` section; throws core::Error naming the
// file and key on a wrong type, an out-of-range value or inconsistent values.
FilterOptions LoadFilterOptions(const core::ConfigNode& node);

}  // namespace mimic::backend
