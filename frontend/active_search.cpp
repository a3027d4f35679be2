#include "frontend/active_search.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "frontend/image_patch.h"
#include "frontend/window_sums.h"

namespace mimic::frontend {

namespace {

// The parabola's vertex is trusted only within half a pixel of the best integer candidate:
// farther, a neighbour would have scored better and been the best itself.
constexpr double kMaxSubpixelOffsetPx = 0.5;

// Offset of the vertex of the parabola through (-1, s_minus), (0, s_0), (+1, s_plus); 0 when
// the three points are not convex (no minimum) or a neighbour is undefined.
double ParabolaVertexOffset(double s_minus, double s_0, double s_plus) {
  if (!std::isfinite(s_minus) || !std::isfinite(s_plus)) return 0.0;
  const double curvature = s_minus - 2.0 * s_0 + s_plus;
  if (curvature <= 0.0) return 0.0;
  const double offset = 0.5 * (s_minus - s_plus) / curvature;
  return std::clamp(offset, -kMaxSubpixelOffsetPx, kMaxSubpixelOffsetPx);
}

// NSSD at (u, v), or +infinity when the patch there does not fit in the image.
double ScoreOrInfinity(const cv::Mat& image, const PatchTemplate& patch, int u, int v) {
  if (!PatchFitsInImage(image.size(), u, v, patch.size_px())) return std::numeric_limits<double>::infinity();
  return patch.ScoreAt(image, u, v).normalized_ssd;
}

}  // namespace

MatchStatus StatusOf(MatchOutcome outcome) {
  switch (outcome) {
    case MatchOutcome::kMatched:
      return MatchStatus::kMatched;
    case MatchOutcome::kAboveThreshold:
    case MatchOutcome::kNoTexturedCandidate:
      return MatchStatus::kFailed;
    case MatchOutcome::kEllipseTooLarge:
    case MatchOutcome::kOutsideImage:
    case MatchOutcome::kInvalidCovariance:
    case MatchOutcome::kFlatPatch:
    case MatchOutcome::kAtImageBorder:
      return MatchStatus::kNotTried;
  }
  return MatchStatus::kNotTried;
}

const char* ToString(MatchStatus status) {
  switch (status) {
    case MatchStatus::kMatched:
      return "matched";
    case MatchStatus::kFailed:
      return "failed";
    case MatchStatus::kNotTried:
      return "not-tried";
  }
  return "unknown";
}

const char* ToString(MatchOutcome outcome) {
  switch (outcome) {
    case MatchOutcome::kMatched:
      return "matched";
    case MatchOutcome::kAboveThreshold:
      return "above-threshold";
    case MatchOutcome::kNoTexturedCandidate:
      return "no-textured-candidate";
    case MatchOutcome::kEllipseTooLarge:
      return "ellipse-too-large";
    case MatchOutcome::kOutsideImage:
      return "outside-image";
    case MatchOutcome::kInvalidCovariance:
      return "invalid-covariance";
    case MatchOutcome::kFlatPatch:
      return "flat-patch";
    case MatchOutcome::kAtImageBorder:
      return "at-image-border";
  }
  return "unknown";
}

MatchResult SearchRegionForPatch(const cv::Mat& image, const PatchTemplate& patch,
                                 const SearchRegion& region, const MatchingOptions& options) {
  CHECK_EQ(image.type(), CV_8UC1) << "active search runs on 8-bit grey images";
  MatchResult result;
  result.search_area_px2 = region.num_pixels();
  // A patch that would fail the texture check itself (or is flat: no normalized form).
  if (patch.stddev_grey() <= 0.0 || patch.stddev_grey() < options.min_patch_stddev) {
    result.outcome = MatchOutcome::kFlatPatch;
    return result;
  }
  if (region.empty()) {
    result.outcome = MatchOutcome::kOutsideImage;
    return result;
  }
  // Per candidate only the cross term with the template is computed: the candidate's mean
  // and spread come from window sums over the region, and candidates are ranked by
  // n_cov |n_cov| / n_var (PatchTemplate::NCovariance), compared by cross-multiplying so
  // that the loop has no division or square root; the winner's NSSD is computed afterwards.
  const WindowSums window_sums(image, region.BoundingRect(), patch.size_px());
  const double n = static_cast<double>(patch.pixel_count());
  // stddev >= s  <=>  n^2 var >= (s n)^2.
  const double min_n_var = options.min_patch_stddev * options.min_patch_stddev * n * n;
  int best_u = 0, best_v = 0;
  double best_numerator = 0.0, best_denominator = 0.0;  // denominator 0: no candidate yet
  std::vector<std::int32_t> cross;
  for (const PixelRun& run : region.runs()) {
    const int v = run.v_px;
    patch.CrossSumsOfRun(image, v, run.u_begin_px, run.u_end_px, &cross);
    for (int u = run.u_begin_px; u < run.u_end_px; ++u) {
      const std::int64_t image_sum = window_sums.sum(u, v);
      const std::int64_t n_var = patch.ImageNVariance(image_sum, window_sums.sum_sq(u, v));
      if (n_var <= 0 || static_cast<double>(n_var) < min_n_var) continue;  // texture check
      ++result.num_candidates;
      const double n_cov = static_cast<double>(patch.NCovariance(image_sum, cross[u - run.u_begin_px]));
      const double numerator = n_cov * std::abs(n_cov);
      const double denominator = static_cast<double>(n_var);
      if (best_denominator == 0.0 || numerator * best_denominator > best_numerator * denominator) {
        best_numerator = numerator;
        best_denominator = denominator;
        best_u = u;
        best_v = v;
      }
    }
  }
  if (result.num_candidates == 0) {
    result.outcome = MatchOutcome::kNoTexturedCandidate;
    return result;
  }
  result.normalized_ssd = patch.ScoreAt(image, best_u, best_v).normalized_ssd;
  result.uv_px = Eigen::Vector2d(best_u, best_v);
  // Before the threshold: a feature leaving the view is not failing, whatever its score.
  const cv::Size size = image.size();
  const int side_px = patch.size_px();
  if (!PatchFitsInImage(size, best_u - 1, best_v, side_px) || !PatchFitsInImage(size, best_u + 1, best_v, side_px) ||
      !PatchFitsInImage(size, best_u, best_v - 1, side_px) || !PatchFitsInImage(size, best_u, best_v + 1, side_px)) {
    result.outcome = MatchOutcome::kAtImageBorder;
    return result;
  }
  if (result.normalized_ssd > options.max_normalized_ssd) {
    result.outcome = MatchOutcome::kAboveThreshold;
    return result;
  }
  result.outcome = MatchOutcome::kMatched;
  if (options.refine_subpixel) {
    // Neighbours may lie outside the region: they are only used to shape the parabola.
    const double s_0 = result.normalized_ssd;
    result.uv_px.x() += ParabolaVertexOffset(ScoreOrInfinity(image, patch, best_u - 1, best_v), s_0,
                                             ScoreOrInfinity(image, patch, best_u + 1, best_v));
    result.uv_px.y() += ParabolaVertexOffset(ScoreOrInfinity(image, patch, best_u, best_v - 1), s_0,
                                             ScoreOrInfinity(image, patch, best_u, best_v + 1));
  }
  return result;
}

MatchResult SearchEllipse(const cv::Mat& image, const PatchTemplate& patch,
                          const PredictedMeasurement& prediction, const MatchingOptions& options) {
  MatchResult result;
  if (!IsValidInnovationCovariance(prediction.S_px2) || !prediction.h_px.allFinite()) {
    result.outcome = MatchOutcome::kInvalidCovariance;
    return result;
  }
  const double area_px2 = EllipseAreaPx2(prediction.S_px2, options.search_sigma);
  if (area_px2 > options.max_search_area_px2) {
    result.outcome = MatchOutcome::kEllipseTooLarge;
    result.search_area_px2 = area_px2;
    return result;
  }
  const SearchRegion region = SearchRegion::FromEllipse(
      prediction, options.search_sigma, PatchCentreArea(image.size(), patch.size_px()));
  return SearchRegionForPatch(image, patch, region, options);
}

MatchResult SearchEllipses(const cv::Mat& image, const PatchTemplate& patch,
                           const std::vector<std::optional<PredictedMeasurement>>& predictions,
                           const MatchingOptions& options) {
  std::vector<PredictedMeasurement> valid;
  valid.reserve(predictions.size());
  for (const auto& p : predictions) {
    if (p && p->h_px.allFinite() && IsValidInnovationCovariance(p->S_px2)) valid.push_back(*p);
  }
  MatchResult result;
  if (valid.empty()) {
    result.outcome = MatchOutcome::kInvalidCovariance;
    return result;
  }
  // The union's pixel count, not the sum of the areas: along a ray the ellipses overlap.
  const SearchRegion region = SearchRegion::FromEllipses(
      valid, options.search_sigma, PatchCentreArea(image.size(), patch.size_px()));
  if (region.num_pixels() > options.max_search_area_px2) {
    result.outcome = MatchOutcome::kEllipseTooLarge;
    result.search_area_px2 = region.num_pixels();
    return result;
  }
  return SearchRegionForPatch(image, patch, region, options);
}

}  // namespace mimic::frontend
