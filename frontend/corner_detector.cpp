#include "frontend/corner_detector.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/LU>

#include "frontend/image_patch.h"

namespace mimic::frontend {

namespace {

// Corner refinement re-centres its window on the rounded estimate and solves again; on a
// clean corner the first solve is already exact, so a few rounds suffice.
constexpr int kRefineMaxIterations = 3;
// Below this (relative to the trace squared) the window's gradients are (nearly) parallel:
// an edge, along which the corner is not determined.
constexpr double kMinRelativeDeterminant = 1e-6;

// The gradients below are (I(u+1) - I(u-1)), twice the central difference, so that they stay
// integers; products of two of them carry this factor.
constexpr double kGradientProductScale = 4.0;

// Smaller eigenvalue of the symmetric matrix [a b; b c].
double SmallerEigenvalue(double a, double b, double c) {
  const double half_trace = 0.5 * (a + c);
  const double half_difference = 0.5 * (a - c);
  return half_trace - std::sqrt(half_difference * half_difference + b * b);
}

// The pixels at least margin_px from the image border.
cv::Rect InnerArea(const cv::Size& image_size, int margin_px) {
  const int width = image_size.width - 2 * margin_px;
  const int height = image_size.height - 2 * margin_px;
  if (width <= 0 || height <= 0) return cv::Rect();
  return cv::Rect(margin_px, margin_px, width, height);
}

// Chebyshev distance from a point to the pixel centres covered by the box (0 inside).
double DistanceToBox(const cv::Rect& box, const Eigen::Vector2d& uv) {
  const double du = std::max({box.x - uv.x(), 0.0, uv.x() - (box.x + box.width - 1)});
  const double dv = std::max({box.y - uv.y(), 0.0, uv.y() - (box.y + box.height - 1)});
  return std::max(du, dv);
}

}  // namespace

const char* ToString(DetectionOutcome outcome) {
  switch (outcome) {
    case DetectionOutcome::kDetected:
      return "detected";
    case DetectionOutcome::kNoFreeBox:
      return "no-free-box";
    case DetectionOutcome::kNoCorner:
      return "no-corner";
  }
  return "unknown";
}

double MinEigenvalueAt(const cv::Mat& image, int u_px, int v_px, int window_px) {
  CHECK_EQ(image.type(), CV_8UC1);
  const int half = window_px / 2;
  CHECK(InnerArea(image.size(), half + 1).contains(cv::Point(u_px, v_px)))
      << "window at (" << u_px << ", " << v_px << ") needs gradients outside the image";
  std::int64_t sxx = 0, sxy = 0, syy = 0;
  for (int v = v_px - half; v <= v_px + half; ++v) {
    const uchar* above = image.ptr<uchar>(v - 1);
    const uchar* row = image.ptr<uchar>(v);
    const uchar* below = image.ptr<uchar>(v + 1);
    for (int u = u_px - half; u <= u_px + half; ++u) {
      const int dx = row[u + 1] - row[u - 1];
      const int dy = below[u] - above[u];
      sxx += dx * dx;
      sxy += dx * dy;
      syy += dy * dy;
    }
  }
  const double scale = 1.0 / (kGradientProductScale * window_px * window_px);
  return SmallerEigenvalue(sxx * scale, sxy * scale, syy * scale);
}

std::optional<Eigen::Vector2d> RefineCorner(const cv::Mat& image, int u_px, int v_px, int window_px) {
  CHECK_EQ(image.type(), CV_8UC1);
  const int half = window_px / 2;
  const cv::Rect allowed = InnerArea(image.size(), half + 1);
  int cu = u_px, cv_ = v_px;
  Eigen::Vector2d corner(u_px, v_px);
  for (int iteration = 0; iteration < kRefineMaxIterations; ++iteration) {
    if (!allowed.contains(cv::Point(cu, cv_))) return std::nullopt;
    // Least squares: sum over the window of (g^T (q - p))^2, minimized by
    // q = (sum g g^T)^-1 sum g g^T p (positions relative to the centre, for conditioning).
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (int dv = -half; dv <= half; ++dv) {
      const int v = cv_ + dv;
      const uchar* above = image.ptr<uchar>(v - 1);
      const uchar* row = image.ptr<uchar>(v);
      const uchar* below = image.ptr<uchar>(v + 1);
      for (int du = -half; du <= half; ++du) {
        const int u = cu + du;
        const double gx = row[u + 1] - row[u - 1];
        const double gy = below[u] - above[u];
        const double xx = gx * gx, xy = gx * gy, yy = gy * gy;
        A(0, 0) += xx;
        A(0, 1) += xy;
        A(1, 1) += yy;
        b.x() += xx * du + xy * dv;
        b.y() += xy * du + yy * dv;
      }
    }
    A(1, 0) = A(0, 1);
    const double trace = A.trace();
    if (trace <= 0.0 || A.determinant() < kMinRelativeDeterminant * trace * trace) return std::nullopt;
    corner = Eigen::Vector2d(cu, cv_) + A.inverse() * b;
    if (!corner.allFinite()) return std::nullopt;
    const int next_u = static_cast<int>(std::lround(corner.x()));
    const int next_v = static_cast<int>(std::lround(corner.y()));
    if (next_u == cu && next_v == cv_) break;
    cu = next_u;
    cv_ = next_v;
  }
  return corner;
}

std::optional<Eigen::Vector2d> RefineScoredCorner(const cv::Mat& image, int u_px, int v_px,
                                                  int window_px, double min_eigenvalue_grey2,
                                                  const cv::Rect& allowed_px,
                                                  double* score) {
  const std::optional<Eigen::Vector2d> corner = RefineCorner(image, u_px, v_px, window_px);
  if (!corner) return std::nullopt;
  const cv::Point rounded(static_cast<int>(std::lround(corner->x())),
                          static_cast<int>(std::lround(corner->y())));
  const cv::Rect allowed = allowed_px & InnerArea(image.size(), window_px / 2 + 1);
  if (!allowed.contains(rounded)) return std::nullopt;
  const double rounded_score = MinEigenvalueAt(image, rounded.x, rounded.y, window_px);
  if (rounded_score < min_eigenvalue_grey2) return std::nullopt;
  if (score != nullptr) *score = rounded_score;
  return corner;
}

std::optional<DetectedCorner> FindBestCorner(const cv::Mat& image, const cv::Rect& box_px,
                                             const DetectionOptions& options) {
  CHECK_EQ(image.type(), CV_8UC1) << "detection runs on 8-bit grey images";
  const int window = options.patch_size_px;
  const int half = window / 2;
  // The margin keeps each window, and the pixel around it that its gradients read, inside.
  const int margin = std::max(options.image_margin_px, half + 1);
  const cv::Rect inner = InnerArea(image.size(), margin);
  const cv::Rect centres = box_px & inner;
  if (centres.empty()) return std::nullopt;

  // Gradient products over the centres grown by half a window, as exact integers.
  const int grad_u0 = centres.x - half;
  const int grad_v0 = centres.y - half;
  const int grad_width = centres.width + 2 * half;
  const int grad_height = centres.height + 2 * half;
  std::vector<std::int32_t> xx(static_cast<size_t>(grad_width) * grad_height);
  std::vector<std::int32_t> xy(xx.size()), yy(xx.size());
  for (int r = 0; r < grad_height; ++r) {
    const int v = grad_v0 + r;
    const uchar* above = image.ptr<uchar>(v - 1);
    const uchar* row = image.ptr<uchar>(v);
    const uchar* below = image.ptr<uchar>(v + 1);
    for (int c = 0; c < grad_width; ++c) {
      const int u = grad_u0 + c;
      const int dx = row[u + 1] - row[u - 1];
      const int dy = below[u] - above[u];
      const size_t i = static_cast<size_t>(r) * grad_width + c;
      xx[i] = dx * dx;
      xy[i] = dx * dy;
      yy[i] = dy * dy;
    }
  }
  // Window sums, separably: along rows (sliding), then down columns (sliding).
  std::vector<std::int32_t> hxx(static_cast<size_t>(grad_height) * centres.width);
  std::vector<std::int32_t> hxy(hxx.size()), hyy(hxx.size());
  for (int r = 0; r < grad_height; ++r) {
    const size_t in = static_cast<size_t>(r) * grad_width;
    const size_t out = static_cast<size_t>(r) * centres.width;
    std::int32_t sxx = 0, sxy = 0, syy = 0;
    for (int c = 0; c < window; ++c) {
      sxx += xx[in + c];
      sxy += xy[in + c];
      syy += yy[in + c];
    }
    for (int j = 0; j < centres.width; ++j) {
      if (j > 0) {
        sxx += xx[in + j + window - 1] - xx[in + j - 1];
        sxy += xy[in + j + window - 1] - xy[in + j - 1];
        syy += yy[in + j + window - 1] - yy[in + j - 1];
      }
      hxx[out + j] = sxx;
      hxy[out + j] = sxy;
      hyy[out + j] = syy;
    }
  }
  const double scale = 1.0 / (kGradientProductScale * window * window);
  double best_score = -1.0;
  int best_i = 0, best_j = 0;
  std::vector<std::int32_t> cxx(centres.width, 0), cxy(centres.width, 0), cyy(centres.width, 0);
  for (int r = 0; r < window; ++r) {
    for (int j = 0; j < centres.width; ++j) {
      const size_t k = static_cast<size_t>(r) * centres.width + j;
      cxx[j] += hxx[k];
      cxy[j] += hxy[k];
      cyy[j] += hyy[k];
    }
  }
  for (int i = 0; i < centres.height; ++i) {
    if (i > 0) {
      const size_t add = static_cast<size_t>(i + window - 1) * centres.width;
      const size_t drop = static_cast<size_t>(i - 1) * centres.width;
      for (int j = 0; j < centres.width; ++j) {
        cxx[j] += hxx[add + j] - hxx[drop + j];
        cxy[j] += hxy[add + j] - hxy[drop + j];
        cyy[j] += hyy[add + j] - hyy[drop + j];
      }
    }
    for (int j = 0; j < centres.width; ++j) {
      // The smaller eigenvalue (a + c)/2 - sqrt(((a - c)/2)^2 + b^2) is at most
      // (a + c)/2 - max(|a - c|/2, |b|): most centres are no better than the best so far by
      // that bound, and skip the square root.
      const double a = cxx[j] * scale, b = cxy[j] * scale, c = cyy[j] * scale;
      if (0.5 * (a + c) - std::max(0.5 * std::abs(a - c), std::abs(b)) <= best_score) continue;
      const double score = SmallerEigenvalue(a, b, c);
      if (score > best_score) {
        best_score = score;
        best_i = i;
        best_j = j;
      }
    }
  }
  if (best_score < options.min_eigenvalue_grey2) return std::nullopt;

  int u = centres.x + best_j;
  int v = centres.y + best_i;
  if (options.refine_corner) {
    // The refined centre must stay within the window it came from (else it converged on
    // some other structure) and inside the margins; it may leave the box by up to half a
    // window, which feature_separation_px allows for.
    const cv::Rect around_px(u - half, v - half, window, window);
    double refined_score = 0.0;
    const std::optional<Eigen::Vector2d> corner = RefineScoredCorner(
        image, u, v, window, options.min_eigenvalue_grey2, inner & around_px, &refined_score);
    if (corner) {
      u = static_cast<int>(std::lround(corner->x()));
      v = static_cast<int>(std::lround(corner->y()));
      best_score = refined_score;
    }
  }
  DetectedCorner detected;
  detected.uv_px = Eigen::Vector2d(u, v);
  detected.min_eigenvalue_grey2 = best_score;
  detected.patch = CopyPatch(image, u, v, window);
  return detected;
}

bool IsBoxFree(const cv::Rect& box_px, const std::vector<Eigen::Vector2d>& predicted_uv_px,
               int separation_px) {
  for (const Eigen::Vector2d& uv : predicted_uv_px) {
    if (!uv.allFinite()) continue;
    if (DistanceToBox(box_px, uv) <= separation_px) return false;
  }
  return true;
}

FeatureDetector::FeatureDetector(const DetectionOptions& options)
    : options_(options), rng_(static_cast<std::mt19937::result_type>(options.random_seed)) {}

DetectionResult FeatureDetector::Detect(const cv::Mat& image,
                                        const std::vector<Eigen::Vector2d>& predicted_uv_px) {
  return Detect(image, predicted_uv_px, cv::Rect(0, 0, image.cols, image.rows));
}

DetectionResult FeatureDetector::Detect(const cv::Mat& image,
                                        const std::vector<Eigen::Vector2d>& predicted_uv_px,
                                        const cv::Rect& allowed_px) {
  DetectionResult result;
  const cv::Rect allowed = allowed_px & cv::Rect(0, 0, image.cols, image.rows);
  const int box_width = options_.search_box_width_px;
  const int box_height = options_.search_box_height_px;
  if (allowed.width < box_width || allowed.height < box_height) return result;  // kNoFreeBox
  // mt19937's output sequence is fixed by the standard (unlike the distributions), so the
  // boxes are the same on every platform; the modulo bias is irrelevant here.
  const unsigned u_choices = static_cast<unsigned>(allowed.width - box_width + 1);
  const unsigned v_choices = static_cast<unsigned>(allowed.height - box_height + 1);
  for (int attempt = 0; attempt < options_.max_box_attempts; ++attempt) {
    const int u0 = allowed.x + static_cast<int>(rng_() % u_choices);
    const int v0 = allowed.y + static_cast<int>(rng_() % v_choices);
    const cv::Rect box(u0, v0, box_width, box_height);
    if (!IsBoxFree(box, predicted_uv_px, options_.feature_separation_px)) continue;
    result.box_px = box;
    std::optional<DetectedCorner> corner = FindBestCorner(image, box, options_);
    if (!corner) {
      result.outcome = DetectionOutcome::kNoCorner;
      return result;
    }
    result.outcome = DetectionOutcome::kDetected;
    result.corner = std::move(*corner);
    VLOG(1) << "new corner at (" << result.corner.uv_px.x() << ", " << result.corner.uv_px.y()
            << "), min eigenvalue " << result.corner.min_eigenvalue_grey2;
    return result;
  }
  return result;
}

}  // namespace mimic::frontend
