#pragma once
// The integer pixels searched for a patch: those inside the n-sigma ellipse
//   (u - h)^T S^-1 (u - h) <= n^2
// of one prediction (or of the union of several), restricted to the centres whose patch fits
// in the image. Stored as runs of consecutive columns per row, so the search visits exactly
// these pixels and no bounding box.

#include <vector>

#include <opencv2/core.hpp>

#include "frontend/predicted_measurement.h"

namespace mimic::frontend {

// True when S is finite, symmetric (to a relative 1e-9) and positive definite.
bool IsValidInnovationCovariance(const Eigen::Matrix2d& S_px2);

// Area of the n-sigma ellipse, pi n^2 sqrt(det S), in px^2. Requires a valid S.
double EllipseAreaPx2(const Eigen::Matrix2d& S_px2, double n_sigma);

// Mahalanobis distance squared of uv from the prediction, (uv - h)^T S^-1 (uv - h).
double MahalanobisSquared(const PredictedMeasurement& prediction, const Eigen::Vector2d& uv_px);

struct PixelRun {
  int v_px = 0;
  int u_begin_px = 0;  // first column
  int u_end_px = 0;    // one past the last column
};

class SearchRegion {
 public:
  SearchRegion() = default;

  // Pixels of the n-sigma ellipse of `prediction` inside `centre_area` (e.g.
  // PatchCentreArea of the image). Requires a valid S.
  static SearchRegion FromEllipse(const PredictedMeasurement& prediction, double n_sigma,
                                  const cv::Rect& centre_area);
  // Union of the ellipses (each pixel once). Requires valid S for all.
  static SearchRegion FromEllipses(const std::vector<PredictedMeasurement>& predictions,
                                   double n_sigma, const cv::Rect& centre_area);

  // Runs sorted by row then column, disjoint and not adjacent within a row.
  const std::vector<PixelRun>& runs() const { return runs_; }
  int num_pixels() const { return num_pixels_; }
  bool empty() const { return num_pixels_ == 0; }
  bool Contains(int u_px, int v_px) const;
  // The smallest rectangle holding every pixel (empty for an empty region).
  cv::Rect BoundingRect() const;

 private:
  explicit SearchRegion(std::vector<PixelRun> runs);
  std::vector<PixelRun> runs_;
  int num_pixels_ = 0;
};

}  // namespace mimic::frontend
