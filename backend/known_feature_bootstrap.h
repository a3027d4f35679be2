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
#include <limits>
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
  // Known features without a patch file get theirs from the first frame (CutKnownFeature):
  // at the image's corner by their projection from the assumed pose (the Förstner corner of
  // the window there) when it lies farther than corner_tolerance_px and at most
  // corner_search_radius_px from it, else at the projection. The patch then shows the feature
  // itself when the calibration or the assumed pose is off, and the filter measures that error
  // instead of tracking a spot beside the feature as if it were the feature (a focal length
  // 5 % off puts the screen's corners 3.8 px from their projection). Within the tolerance the offset is the corner finder's own error
  // (0.1-0.15 px on the simulator's screen corners), and the projection, exact when the
  // calibration and the pose are, is kept. 0: always at the projection. [px]
  double corner_search_radius_px = 6.0;
  double corner_tolerance_px = 1.0;
  // Not in the paper: a start is verified before it counts (backend/bootstrap_check.h,
  // docs/filter.md "A verified start"). Until then the estimator waits (no state): with patch
  // files the PnP must succeed (wait_for_pnp and max_wait_frames then do not apply: there is
  // no fall-back to the assumed pose); without them, at least min_verified_features known
  // features must have their corner found (within corner_search_radius_px of their
  // projection from the assumed pose) and the pose those corners give (PnP, within
  // max_reprojection_error_px) must lie within max_position_disagreement_m [m] and
  // max_orientation_disagreement_rad [rad] of the assumed one. After the bootstrap, every
  // frame of the first probation_s [s] must match at least probation_min_known_matched known
  // features, or the bootstrap is withdrawn and the estimator waits again. false: the start
  // is taken as it comes (the fall-backs above), with no probation.
  bool verify = true;
  int min_verified_features = 4;
  double max_position_disagreement_m = 0.25;
  double max_orientation_disagreement_rad = 0.005;
  double probation_s = 1.0;
  int probation_min_known_matched = 3;
};

// Where the patch of a known feature without a patch file is cut in the first frame.
struct KnownFeatureCut {
  Eigen::Vector2d uv_px = Eigen::Vector2d::Zero();  // the patch centre (sub-pixel)
  bool at_corner = false;                           // moved from the projection to the corner
  // The corner's distance from the projection; NaN when no corner was found within the
  // search radius (none converged, it scored below the threshold or lay at the image border,
  // the projection was not finite or outside the image, or the radius is 0).
  double corner_offset_px = std::numeric_limits<double>::quiet_NaN();
  // The corner itself, where it was found within the search radius; NaN otherwise.
  Eigen::Vector2d corner_uv_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// The corner is frontend::RefineScoredCorner's over window_px, started at the rounded
// projection (RefineCorner re-centres up to three times, so its reach is about half a window
// beyond the first) and scoring at least min_eigenvalue_grey2 (a corner, not an edge or faint
// texture). Two corners in one window give a point between them; the score check does not
// exclude that. The cut is at it when its offset from `projection_uv_px` exceeds
// options.corner_tolerance_px and is at most options.corner_search_radius_px; at the
// projection otherwise.
KnownFeatureCut CutKnownFeature(const cv::Mat& image, const Eigen::Vector2d& projection_uv_px,
                                const KnownFeatureBootstrapOptions& options, int window_px,
                                double min_eigenvalue_grey2);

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
