#pragma once
// Options of the reference EKF (paper Sec. III and IV.A). Defaults are the paper's; the
// config file's `filter:` section overrides them (configs/paper.yaml documents each key).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "backend/known_feature_bootstrap.h"
#include "core/config.h"

namespace mimic::backend {

// Standard deviations of the white system noises of Armesto's motion model.
struct ProcessNoiseOptions {
  double sigma_jerk_mps3 = 6.0;             // Q_j = 6.0^2 I
  // Not in the paper: the jerk noise while the accelerometer is measuring. It then observes a
  // at 200 Hz, so the model need not smooth a; the paper's 6 m/s^3 cannot follow its own rapid
  // shake (jerk up to about 2500 m/s^3): the acceleration lags and v, p run off. Vision-only
  // runs keep sigma_jerk_mps3.
  double sigma_jerk_with_accelerometer_mps3 = 100.0;
  double sigma_angular_accel_radps2 = 9.0;  // Q_alpha = 9.0^2 I
  double sigma_bias_rate_mps3 = 1.0e-5;     // Q_b' = (1.0e-5)^2 I
  // Not in the paper (whose map is static): a random walk on each mapped point's position,
  // P_yy += sigma² dt I per prediction [m/√s]. It models the tracker's drift: the patch matched
  // without warping wanders over the surface as the view changes (up to 1 px over hundreds of
  // frames on paper_markers), which no white pixel noise describes, so without it the points'
  // covariance shrinks below their real error and the filter turns overconfident
  // (docs/smoother.md). Known features are left alone. 0: the paper's static map.
  double sigma_point_drift_m_per_sqrt_s = 0.0;
  // The step the paper's Q belongs to (its 30 Hz camera period). A step of dt_s uses the noise
  // covariance Q * nominal_period_s / dt_s, so the uncertainty accumulated over a fixed time
  // does not depend on the step rate (backend/motion_model.h, docs/filter.md).
  double nominal_period_s = 1.0 / 30.0;
};

// Standard deviations of the measurement noises.
struct MeasurementNoiseOptions {
  double sigma_orientation = 3.0e-3;  // R_q = (3.0e-3)^2 I, on the quaternion's components
  // Not in the paper: the orientation sensor's error as a rotation about the vertical
  // (heading) and about the horizontal axes (tilt), as its spec gives it (the paper's Table I:
  // 1 deg and 0.25 deg RMS). Both 0 (default): the isotropic R_q above. When set, R_q is the
  // quaternion form of Σ_θ^W = diag(tilt², heading², tilt²) (y^W is up), orientation_noise.h.
  double sigma_orientation_heading_rad = 0.0;
  double sigma_orientation_tilt_rad = 0.0;
  bool heading_tilt_orientation_noise() const {
    return sigma_orientation_heading_rad > 0.0 && sigma_orientation_tilt_rad > 0.0;
  }
  double sigma_accel_mps2 = 0.5;      // R_a = 0.5^2 I
  double sigma_pixel_px = 1.0;        // R_y = 1.0^2 I
  // Not in the paper (backend/gyro_measurement.h): R_w = sigma^2 I on the gyro's rate in I.
  double sigma_gyro_radps = 0.05;
};

// A feature whose world position is known in advance (the screen's corners): it defines W
// and the scale.
struct KnownFeature {
  std::string name;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  // 11x11 grey patch (PGM/PNG); empty when cut from the first frame instead. As loaded:
  // "${MIMIC_DATA_DIR}" replaced by that environment variable (default ../shared/data, from
  // the working directory), and a relative path taken relative to the config file's folder.
  // The file must exist.
  std::string patch_file;
};

// How a new corner's unknown depth is handled (docs/filter.md "Feature initialization").
enum class FeatureInitialization {
  kParticles,     // the paper's: a 3-D line and particles along it, promoted to a point
  kInverseDepth,  // Civera et al.'s undelayed inverse-depth feature (backend/inverse_depth.h)
};

struct MapManagementOptions {
  FeatureInitialization feature_initialization = FeatureInitialization::kParticles;
  // The inverse-depth feature's prior ρ ~ N(ρ0, σ_ρ²) [1/m], and the linearity index below
  // which it becomes a point (Civera et al. 2008: 0.1).
  double initial_inverse_depth_per_m = 0.5;
  double sigma_inverse_depth_per_m = 0.5;
  double max_linearity_index = 0.1;
  // Not in the paper: a feature in view whose ellipse has been too large to search
  // (frontend.matching.max_search_area_px2) for this many frames in a row is retired, and an
  // unsearchable feature does not keep new corners away from its predicted pixel; 0: never
  // (the paper's map keeps it, and its area).
  int retire_unsearchable_after_frames = 0;
  int min_attempts_before_deletion = 10;  // judge a feature only after this many attempts
  double min_success_ratio = 0.5;         // delete when successes/attempts falls below this
  double known_feature_sigma_m = 0.0;     // known features enter with this std (0: fixed)
  // No new feature is detected while the map holds this many point features plus rays in
  // depth initialization, which bounds the frame time (the update is O(n^2)); 0: unbounded,
  // as in the paper.
  int max_point_features = 0;
};

// The image matches' outlier tests (backend/one_point_ransac.h).
struct OutlierOptions {
  // A match with νᵀ S⁻¹ ν above this is rejected. 16 (4σ): a match of the 3σ search lies in
  // its ellipse up to the sub-pixel step (≤ 0.71 px, with S ≥ R = 1 px²), so the first pass
  // keeps every match the search made and the gate acts in the rescue, against the updated S.
  double chi2_gate = 16.0;
  // Not in the paper: the frame's matches tested together (1-point RANSAC) before the update.
  bool one_point_ransac = false;
  // A match supports a hypothesis when its re-predicted innovation is below this [px].
  double ransac_inlier_threshold_px = 2.0;
  // The joint test needs this many matches to vote; with fewer only the gate applies.
  int ransac_min_matches = 3;
};

// The camera-inertial time offset t_d (backend/ekf_variable.h TimeOffset, exposure_pose.h).
struct TimeOffsetOptions {
  // Not in the paper: estimate t_d online (a state variable from the bootstrap on). Off, the
  // frame is taken to be exposed at its stamp.
  bool estimate = false;
  double initial_s = 0.0;  // the prior mean of t_d [s] (exposure = stamp + t_d)
  // The prior std [s]: a USB camera's latency is 30-100 ms, an AHRS's a few ms, so an unknown
  // offset lies within about ±0.1 s (2σ).
  double sigma_s = 0.05;
  // A random walk of t_d [s/√s] for a drifting clock; 0: a constant offset.
  double random_walk_s_per_sqrt_s = 0.0;
  // An image update changes t_d only when (v, ω) differ from rest: their Mahalanobis norm
  // above this (χ²(6) at 99 %: 16.81; v the state's, ω the gyro's mean over gyro_min_window_s
  // with rotation_from_gyro, else the state's); otherwise t_d is a consider parameter of the
  // update (estimator.cpp ImageConsiderVariables, ekf_update.h).
  double min_motion_chi2 = 16.81;
  // The rotation between exposure and stamp from the gyro's mean rate over that interval
  // (backend/gyro_window.h) instead of the state's ω̂; needs imu0's gyro.
  bool rotation_from_gyro = true;
  // The interval is at least this long [s] (a few gyro samples when t̂_d is near 0).
  double gyro_min_window_s = 0.02;
};

struct SensorSwitches {
  bool use_vision = true;
  bool use_orientation = true;
  bool use_accelerometer = true;
  // Not in the paper: imu0's gyro measures the angular velocity (backend/gyro_measurement.h).
  bool use_gyroscope = true;
};

struct FilterOptions {
  ProcessNoiseOptions process;
  MeasurementNoiseOptions measurement;
  MapManagementOptions map;
  OutlierOptions outliers;
  TimeOffsetOptions time_offset;
  SensorSwitches sensors;
  double gravity_mps2 = 9.81;  // g^W = (0, -gravity, 0)
  // Mounting of the orientation sensor/accelerometer frame S in the interface frame I.
  Eigen::Quaterniond q_IS = Eigen::Quaterniond::Identity();
  // Initial standard deviations of the interface state at bootstrap.
  double initial_sigma_velocity_mps = 0.1;
  double initial_sigma_angular_velocity_radps = 0.1;
  double initial_sigma_accel_mps2 = 1.0;
  double initial_sigma_bias_mps2 = 0.1;
  // The interface's pose at bootstrap where it is not measured (no known feature has a patch
  // file, or the PnP of `bootstrap` failed): the paper's W has the interface start at the
  // origin facing the screen (I = W). Patches of known features without a patch file are cut
  // from the first frame where they project from the start pose, and R^WO is fixed from it.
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
  // Not in the paper: after the window, R^WO keeps being estimated as a correction δθ in the
  // state (backend/ekf_variable.h SensorAlignment) with this initial std per axis [rad]. The
  // window's mean still carries the vision pose's error of those first readings (about 0.4 deg
  // of yaw on paper_markers), which, fixed, biases every later orientation measurement.
  // 0: R^WO stays fixed after the window (the paper).
  double initial_sigma_alignment_rad = 0.01;
  // The PnP bootstrap on the known features' patches (backend/known_feature_bootstrap.h).
  KnownFeatureBootstrapOptions bootstrap;
  std::vector<KnownFeature> known_features;
};

// Fills and validates the options from the `filter:` section; throws core::Error naming the
// file and key on a wrong type, an out-of-range value or inconsistent values.
FilterOptions LoadFilterOptions(const core::ConfigNode& node);

}  // namespace mimic::backend
