#pragma once
// Detection of new features (MonoSLAM's AutoInitialiseFeature): pick a search box that holds
// no predicted feature, find the best Shi-Tomasi corner in it, and cut its patch.
//
// Shi-Tomasi score of a candidate centre (u, v): the smaller eigenvalue of the structure
// tensor averaged over the patch window centred there,
//   M = (1/n) sum_window [gx^2 gx gy; gx gy gy^2],  gx = (I(u+1,v) - I(u-1,v)) / 2, gy alike,
// in (grey levels / px)^2. This is SceneLib's find_best_patch_inside_region divided by n, so
// SceneLib's acceptance score of 20000 over 11x11 px is min_eigenvalue_grey2 = 165.
//
// A box-window score is flat near a corner (every window holding both edges scores about the
// same), so its best window sits a few pixels off the corner. With refine_corner the patch is
// re-centred on the corner found by RefineCorner (rounded to the nearest pixel, since a
// patch is cut at an integer centre), when that stays inside the window and the margins and
// still scores above the threshold. The centre may then lie up to half a patch outside the
// box, so a new corner keeps at least feature_separation_px - patch_size_px / 2 (5 px with
// the defaults) from every predicted feature.

#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "frontend/frontend_options.h"

namespace mimic::frontend {

struct DetectedCorner {
  Eigen::Vector2d uv_px = Eigen::Vector2d::Zero();  // the patch centre (integer pixel)
  double min_eigenvalue_grey2 = 0.0;                // Shi-Tomasi score there
  cv::Mat patch;                                    // CV_8UC1 copy, patch_size_px square
};

enum class DetectionOutcome {
  kDetected,
  kNoFreeBox,   // every box tried held a predicted feature (or the image is smaller than a box)
  kNoCorner,    // the free box holds no corner scoring min_eigenvalue_grey2 or more
};
const char* ToString(DetectionOutcome outcome);

struct DetectionResult {
  DetectionOutcome outcome = DetectionOutcome::kNoFreeBox;
  cv::Rect box_px;          // the box searched (empty for kNoFreeBox), for display
  DetectedCorner corner;    // valid for kDetected
  bool detected() const { return outcome == DetectionOutcome::kDetected; }
};

// The Shi-Tomasi score (above) of the window_px square window centred at (u_px, v_px); the
// window and one pixel around it must lie inside the image (CHECKed).
double MinEigenvalueAt(const cv::Mat& image, int u_px, int v_px, int window_px);

// The best-scoring centre among the pixels of `box_px` at least image_margin_px from the
// border (the first in raster order on ties), refined as above, or nullopt when it scores
// below min_eigenvalue_grey2 or no pixel qualifies. Cost: one pass over the box grown by half
// a patch, plus a few passes over one window to refine.
std::optional<DetectedCorner> FindBestCorner(const cv::Mat& image, const cv::Rect& box_px,
                                             const DetectionOptions& options);

// The sub-pixel corner near (u_px, v_px) (Foerstner; the step cv::cornerSubPix iterates,
// with an unweighted window): the point q minimizing sum_window (g_p^T (q - p))^2, i.e. where
// the window's gradients g_p, seen from their pixels p, all point across. On an ideal corner
// of two straight edges it is exact. The window is re-centred on the rounded estimate up to
// three times. nullopt when the window holds no corner (parallel gradients: an edge, or no
// gradients) or would leave the image.
std::optional<Eigen::Vector2d> RefineCorner(const cv::Mat& image, int u_px, int v_px, int window_px);

// RefineCorner, kept only where it found a corner: its rounded pixel lies inside `allowed_px`
// (and far enough from the border for a window's gradients) and the window_px window centred
// there scores at least min_eigenvalue_grey2 (RefineCorner also converges where gradients
// merely point across, as on a curved edge). The sub-pixel corner, with that score in *score
// when given; nullopt otherwise.
std::optional<Eigen::Vector2d> RefineScoredCorner(const cv::Mat& image, int u_px, int v_px,
                                                  int window_px, double min_eigenvalue_grey2,
                                                  const cv::Rect& allowed_px,
                                                  double* score = nullptr);

// True when no predicted feature lies within separation_px of the box (Chebyshev distance).
bool IsBoxFree(const cv::Rect& box_px, const std::vector<Eigen::Vector2d>& predicted_uv_px,
               int separation_px);

class FeatureDetector {
 public:
  // Seeds the box placement with options.random_seed: the same calls give the same boxes.
  explicit FeatureDetector(const DetectionOptions& options);

  // Places up to max_box_attempts boxes uniformly at random inside `allowed_px` (clipped to
  // the image; default the whole image), takes the first with no predicted feature within
  // feature_separation_px, and returns its best corner. `predicted_uv_px` should hold every
  // feature of the map predicted in front of the camera, including partially initialized
  // ones. SceneLib restricts `allowed_px` to where the image centre is predicted to be a few
  // frames ahead; the estimator may pass that region.
  DetectionResult Detect(const cv::Mat& image, const std::vector<Eigen::Vector2d>& predicted_uv_px);
  DetectionResult Detect(const cv::Mat& image, const std::vector<Eigen::Vector2d>& predicted_uv_px,
                         const cv::Rect& allowed_px);

  const DetectionOptions& options() const { return options_; }

 private:
  DetectionOptions options_;
  std::mt19937 rng_;
};

}  // namespace mimic::frontend
