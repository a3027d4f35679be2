#pragma once
// The start pose from the known features' image positions (PnP), for the estimator's
// bootstrap (docs/filter.md, "Bootstrap").
//
// Each known feature with a patch is searched for in the first frame by normalized SSD
// (frontend/nssd.h, with the matching options' texture check and sub-pixel refinement), over
// the whole image or within `search_radius_px` of its projection from the assumed start pose.
// Each feature keeps up to candidates_per_feature accepted matches. From >= min_features
// matched features, for every combination of one candidate per feature, the pose q^WI, p^W_I
// follows from cv::solvePnP (SQPnP) on the undistorted rays of the camera model
// (core::CameraModel::Unproject), refined by Gauss-Newton on the distorted pixels, so the
// residual and the covariance are those of the camera model the filter uses; the combination
// with the smallest worst reprojection error wins. With J = d(uv)/d(p^W_I, δθ^W) of all matches (q = q(δθ) ⊗ q̂, as the
// filter's InterfaceCovariance), the pose covariance is σ² (JᵀJ)⁻¹.
//
// Pure functions: no files, no state. The estimator loads the patches and turns the result
// into the filter's initial state.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "frontend/active_search.h"
#include "frontend/frontend_options.h"

namespace mimic::backend {

// `filter.bootstrap:` in the config (configs/paper.yaml documents each key).
struct KnownFeatureBootstrapOptions {
  // Measure the start pose by PnP when the known features have patches; false keeps the
  // assumed pose (filter.initial_*) even then.
  bool use_pnp = true;
  // Where a patch is searched: 0 = the whole image; > 0 = the pixels within this radius of the
  // feature's projection from the assumed start pose.
  double search_radius_px = 0.0;
  // A match is accepted at or below this NSSD (in [0, 4]; 0.4 is MonoSLAM's ncc >= 0.8).
  double max_normalized_ssd = 0.4;
  // Accepted matches kept per feature (the best local minima of the NSSD, a patch side
  // apart): the PnP tries every combination of one per feature (candidates^features PnPs)
  // and keeps the pose with the smallest worst reprojection error, so a similar-looking spot
  // that beats the true match does not spoil the bootstrap. 1: the best match only.
  int candidates_per_feature = 3;
  // Matches needed for the PnP (>= 4: 4 points give a unique pose, and 2 residual degrees of
  // freedom that expose one wrong match).
  int min_features = 4;
  // The PnP is rejected when any match lies farther than this from its reprojection.
  double max_reprojection_error_px = 2.0;
  // The standard deviation of a match's pixel position, for the pose covariance σ² (JᵀJ)⁻¹.
  double sigma_pixel_px = 1.0;
  // When the PnP fails on the first frame: false = start from the assumed pose (with a
  // warning); true = try again on each later frame, up to max_wait_frames frames, then assume.
  bool wait_for_pnp = false;
  int max_wait_frames = 30;
};

// One known feature as the bootstrap sees it.
struct KnownFeatureTemplate {
  std::string name;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  cv::Mat patch;  // CV_8UC1, square, odd side
};

// The search of one known feature in the image.
struct KnownFeatureSearch {
  bool searched = false;           // false: no region (projects outside / behind the camera)
  // The match the pose was solved with (the feature's best unless another of its candidates
  // fit better); when the PnP failed, the best one; when not matched, why (and its NSSD).
  frontend::MatchResult match;
};

// A pose from PnP and its quality.
struct KnownFeaturePose {
  bool ok = false;
  std::string failure;  // why not, when !ok
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();
  // Covariance of (p^W_I [m], δθ^W [rad]) with q_WI = q(δθ) ⊗ q̂ (rotation error in W).
  Eigen::Matrix<double, 6, 6> P_pose = Eigen::Matrix<double, 6, 6>::Zero();
  // |uv − Project(pose, p_W)| per correspondence, px, and the largest.
  std::vector<double> reprojection_error_px;
  double max_reprojection_error_px = 0.0;
  int gauss_newton_iterations = 0;
};

// The pose of the camera (I) from >= 4 world points p_W_m and their distorted pixels uv_px.
// Fails (ok = false, with the reason) on fewer than 4 points, a PnP without solution, a point
// behind the solved camera, a singular JᵀJ, or a reprojection error above
// options.max_reprojection_error_px. Points need not be coplanar.
KnownFeaturePose SolveKnownFeaturePose(const core::CameraModel& camera,
                                       const std::vector<Eigen::Vector3d>& p_W_m,
                                       const std::vector<Eigen::Vector2d>& uv_px,
                                       const KnownFeatureBootstrapOptions& options);

struct KnownFeatureBootstrap {
  std::vector<KnownFeatureSearch> searches;  // aligned with the input features
  int num_matched = 0;                       // features with an accepted match
  KnownFeaturePose pose;                     // pose.ok: the start pose was measured
};

// Searches `image` (CV_8UC1, the camera's size) for every feature's patch and solves the pose
// from the accepted matches. `p_WI_assumed_m`, `q_WI_assumed` place the search regions when
// options.search_radius_px > 0 (unused otherwise). `matching` gives the texture check
// (min_patch_stddev) and the sub-pixel refinement; its threshold is replaced by
// options.max_normalized_ssd.
KnownFeatureBootstrap BootstrapFromKnownFeatures(const cv::Mat& image,
                                                 const core::CameraModel& camera,
                                                 const std::vector<KnownFeatureTemplate>& features,
                                                 const Eigen::Vector3d& p_WI_assumed_m,
                                                 const Eigen::Quaterniond& q_WI_assumed,
                                                 const KnownFeatureBootstrapOptions& options,
                                                 const frontend::MatchingOptions& matching);

}  // namespace mimic::backend
