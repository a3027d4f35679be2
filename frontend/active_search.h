#pragma once
// Active search (Davison's MonoSLAM): a feature is looked for only inside the n-sigma ellipse
// of its innovation covariance S around the predicted pixel h. Every integer pixel of the
// ellipse whose patch fits in the image is a candidate; candidates flatter than
// min_patch_stddev are skipped (the texture check); the candidate with the lowest NSSD
// (frontend/nssd.h) wins and is accepted when its NSSD <= max_normalized_ssd. The winner is
// then refined to sub-pixel precision by a parabola through its NSSD and that of its left and
// right (and upper and lower) neighbours.

#include <limits>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "frontend/frontend_options.h"
#include "frontend/patch_template.h"
#include "frontend/predicted_measurement.h"
#include "frontend/search_region.h"

namespace mimic::frontend {

// What run folders record per feature and frame (docs/run-folder.md, tracks.csv).
enum class MatchStatus { kMatched, kFailed, kNotTried };

// Why. A failed search counts as a match attempt; a search not tried does not.
enum class MatchOutcome {
  kMatched,
  kAboveThreshold,        // failed: the best candidate's NSSD exceeds max_normalized_ssd
  kNoTexturedCandidate,   // failed: every candidate was flatter than min_patch_stddev
  kEllipseTooLarge,       // not tried: search area above max_search_area_px2
  kOutsideImage,          // not tried: no candidate pixel has its patch inside the image (or
                          // S is so small that the ellipse holds no integer pixel; S >= R
                          // = 1 px^2 always holds some)
  kInvalidCovariance,     // not tried: S is not finite and positive definite
  kFlatPatch,             // not tried: the feature's own patch is flatter than min_patch_stddev
  kAtImageBorder,         // not tried: the best candidate lies on the image border (a
                          // neighbour's patch would leave the image), where the NSSD minimum
                          // may lie beyond it: the feature is leaving the view and its match
                          // would be pulled inward
};

MatchStatus StatusOf(MatchOutcome outcome);
const char* ToString(MatchStatus status);    // "matched", "failed", "not-tried"
const char* ToString(MatchOutcome outcome);  // e.g. "ellipse-too-large"

struct MatchResult {
  MatchOutcome outcome = MatchOutcome::kOutsideImage;
  // The match: sub-pixel when refined. Also set for kAboveThreshold (the best candidate,
  // unrefined), for display; NaN when no candidate was scored.
  Eigen::Vector2d uv_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  double normalized_ssd = std::numeric_limits<double>::infinity();  // of the best candidate
  int num_candidates = 0;       // candidates scored (textured pixels in the region)
  double search_area_px2 = 0.0; // pixels in the search region (the ellipse's area when too large)

  MatchStatus status() const { return StatusOf(outcome); }
  bool matched() const { return outcome == MatchOutcome::kMatched; }
};

// Searches the n-sigma ellipse of `prediction` (n = options.search_sigma) for `patch`.
// `image` is CV_8UC1 (CHECKed). Not tried when the ellipse's area pi n^2 sqrt(det S) exceeds
// options.max_search_area_px2.
MatchResult SearchEllipse(const cv::Mat& image, const PatchTemplate& patch,
                          const PredictedMeasurement& prediction, const MatchingOptions& options);

// Searches the union of the ellipses of several predictions (the depth particles of one
// partially initialized feature), each pixel once; predictions that are absent (a particle
// that does not project) are ignored. Not tried when the union holds more than
// options.max_search_area_px2 pixels, or when no prediction is present and valid.
MatchResult SearchEllipses(const cv::Mat& image, const PatchTemplate& patch,
                           const std::vector<std::optional<PredictedMeasurement>>& predictions,
                           const MatchingOptions& options);

// The common core: the best candidate of `region` (texture check, threshold, refinement).
MatchResult SearchRegionForPatch(const cv::Mat& image, const PatchTemplate& patch,
                                 const SearchRegion& region, const MatchingOptions& options);

}  // namespace mimic::frontend
