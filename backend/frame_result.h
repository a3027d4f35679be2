#pragma once
// What the estimator reports for one camera frame: the pose and its covariance, what happened
// to each feature, the filter's health and where the time went. The teleoperation tool turns
// a sequence of these into the run folder (docs/run-folder.md); an overlay would draw them.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "backend/state_health.h"
#include "core/time.h"

namespace mimic::backend {

// Per feature and frame (the paper's Fig. 5 colours: measured red, failed blue, not tried
// green). kInitializing: a ray in depth initialization; its search result is in matched_uv_px.
// kRejected: found by the image search, but the outlier tests rejected the match
// (backend/one_point_ransac.h); matched_uv_px holds it, and it did not enter the update.
enum class FeatureTrackStatus { kMeasured, kFailed, kNotTried, kInitializing, kRejected };
const char* ToString(FeatureTrackStatus status);

struct FeatureReport {
  int id = 0;
  bool known = false;
  FeatureTrackStatus status = FeatureTrackStatus::kNotTried;
  // The prediction h and its innovation covariance S (for a ray: of its most likely depth);
  // NaN when the feature is behind the camera.
  Eigen::Vector2d predicted_uv_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Matrix2d S_px2 = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  // The match; NaN when not matched.
  Eigen::Vector2d matched_uv_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool matched() const { return matched_uv_px.allFinite(); }
};

// Wall time of each step of the per-frame loop.
struct StageTimes {
  double predict_ms = 0.0;
  double select_ms = 0.0;
  double measure_ms = 0.0;
  double update_ms = 0.0;
  double map_ms = 0.0;
  double total_ms() const { return predict_ms + select_ms + measure_ms + update_ms + map_ms; }
};

// Σ νᵀS⁻¹ν and Σ dim ν over the filter's updates of one sensor stream: χ²(dof) when the filter
// is consistent (the consistency monitor tests it over a window).
struct NisSum {
  double nis = 0.0;
  int dof = 0;
  int updates = 0;
  void Add(double update_nis, int update_dof);
  void Add(const NisSum& other);
};

// Per stream: the camera (a frame's stacked feature update), the orientation sensor, and the
// inertial unit (accelerometer and gyro, one stacked update per sample).
struct InnovationTally {
  NisSum image;
  NisSum orientation;
  NisSum inertial;
  void Add(const InnovationTally& other);
};

// Where the estimator stands with its start (docs/filter.md, "A verified start").
enum class BootstrapStage {
  kWaiting,    // no state: the known features are not (or no longer) in view as required
  kProbation,  // tracking, within the first bootstrap.probation_s after the bootstrap
  kVerified,   // tracking, the probation passed (or there is none: bootstrap.verify false)
};

// The camera-inertial time offset t_d (filter.time_offset.estimate), its estimate and std.
struct TimeOffsetEstimate {
  double t_d_s = 0.0;
  double sigma_s = 0.0;
};

struct FrameResult {
  core::Timestamp_ns t_ns = 0;
  bool bootstrapped = false;  // false: no state yet (the pose below is the assumed start)
  BootstrapStage bootstrap_stage = BootstrapStage::kWaiting;
  // While waiting: what is missing (known features not found, the PnP's failure, or why this
  // frame withdrew the bootstrap); empty otherwise.
  std::string bootstrap_missing;
  bool bootstrap_withdrawn = false;  // this frame withdrew the bootstrap (and now waits)
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d P_p_W_m2 = Eigen::Matrix3d::Zero();
  // Orientation error as a rotation vector in W, q_true = q(dθ^W) ⊗ q_est (docs/run-folder.md).
  Eigen::Matrix3d P_theta_W_rad2 = Eigen::Matrix3d::Zero();
  // Their cross covariance, E[dp dθ^Wᵀ] [m rad]: the pose's 6x6 covariance is
  // [P_p, P_p_theta; P_p_thetaᵀ, P_theta]. Heading and sideways position are strongly
  // correlated when the features lie at one depth, so the two blocks alone misjudge errors.
  Eigen::Matrix3d P_p_theta_W = Eigen::Matrix3d::Zero();
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();   // velocity
  Eigen::Vector3d b_W_mps2 = Eigen::Vector3d::Zero();  // world-frame accelerometer bias
  std::optional<TimeOffsetEstimate> time_offset;        // when the filter estimates it
  // The updates applied since the previous frame's result (this frame's image update included).
  InnovationTally innovations;
  std::vector<FeatureReport> features;
  int features_in_map = 0;    // point features in the state, known ones included
  int features_measured = 0;  // point features matched and used in this frame's update
  int features_initializing = 0;
  HealthReport health;
  StageTimes times;
};

}  // namespace mimic::backend
