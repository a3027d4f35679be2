#include "frontend/search_region.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace mimic::frontend {

namespace {

// Relative asymmetry tolerated in S (the filter symmetrizes, but rounding remains).
constexpr double kSymmetryTolerance = 1e-9;
constexpr double kPi = 3.14159265358979323846;

// Appends the runs of one ellipse, clipped to `area`, to `runs` (unsorted).
void AppendEllipseRuns(const PredictedMeasurement& prediction, double n_sigma,
                       const cv::Rect& area, std::vector<PixelRun>* runs) {
  CHECK(IsValidInnovationCovariance(prediction.S_px2)) << "S =\n" << prediction.S_px2;
  const Eigen::Matrix2d P = prediction.S_px2.inverse();  // (a b; b c)
  const double a = P(0, 0), b = 0.5 * (P(0, 1) + P(1, 0)), c = P(1, 1);
  const double n2 = n_sigma * n_sigma;
  const double hu = prediction.h_px.x();
  const double hv = prediction.h_px.y();
  // The ellipse spans |v - hv| <= n sqrt(S_vv) (where the row's quadratic in u has roots).
  const double half_height_px = n_sigma * std::sqrt(prediction.S_px2(1, 1));
  const int v_first = std::max(area.y, static_cast<int>(std::ceil(hv - half_height_px)));
  const int v_last = std::min(area.y + area.height - 1, static_cast<int>(std::floor(hv + half_height_px)));
  const int u_min = area.x;
  const int u_max = area.x + area.width - 1;
  for (int v = v_first; v <= v_last; ++v) {
    // a du^2 + 2 b dv du + c dv^2 <= n^2, solved for du.
    const double dv = v - hv;
    const double discriminant = b * b * dv * dv - a * (c * dv * dv - n2);
    if (discriminant < 0.0) continue;
    const double root = std::sqrt(discriminant);
    const double du_low = (-b * dv - root) / a;
    const double du_high = (-b * dv + root) / a;
    const int u_begin = std::max(u_min, static_cast<int>(std::ceil(hu + du_low)));
    const int u_last = std::min(u_max, static_cast<int>(std::floor(hu + du_high)));
    if (u_begin > u_last) continue;
    runs->push_back({v, u_begin, u_last + 1});
  }
}

}  // namespace

bool IsValidInnovationCovariance(const Eigen::Matrix2d& S_px2) {
  if (!S_px2.allFinite()) return false;
  const double scale = S_px2.cwiseAbs().maxCoeff();
  if (std::abs(S_px2(0, 1) - S_px2(1, 0)) > kSymmetryTolerance * scale) return false;
  return S_px2(0, 0) > 0.0 && S_px2(1, 1) > 0.0 && S_px2.determinant() > 0.0;
}

double EllipseAreaPx2(const Eigen::Matrix2d& S_px2, double n_sigma) {
  return kPi * n_sigma * n_sigma * std::sqrt(S_px2.determinant());
}

double MahalanobisSquared(const PredictedMeasurement& prediction, const Eigen::Vector2d& uv_px) {
  const Eigen::Vector2d nu = uv_px - prediction.h_px;
  return nu.dot(prediction.S_px2.inverse() * nu);
}

SearchRegion::SearchRegion(std::vector<PixelRun> runs) : runs_(std::move(runs)) {
  for (const PixelRun& run : runs_) num_pixels_ += run.u_end_px - run.u_begin_px;
}

SearchRegion SearchRegion::FromEllipse(const PredictedMeasurement& prediction, double n_sigma,
                                       const cv::Rect& centre_area) {
  std::vector<PixelRun> runs;
  AppendEllipseRuns(prediction, n_sigma, centre_area, &runs);
  return SearchRegion(std::move(runs));  // one run per row, already in order
}

SearchRegion SearchRegion::FromEllipses(const std::vector<PredictedMeasurement>& predictions,
                                        double n_sigma, const cv::Rect& centre_area) {
  std::vector<PixelRun> runs;
  for (const PredictedMeasurement& p : predictions) AppendEllipseRuns(p, n_sigma, centre_area, &runs);
  std::sort(runs.begin(), runs.end(), [](const PixelRun& x, const PixelRun& y) {
    return x.v_px != y.v_px ? x.v_px < y.v_px : x.u_begin_px < y.u_begin_px;
  });
  std::vector<PixelRun> merged;
  for (const PixelRun& run : runs) {
    if (!merged.empty() && merged.back().v_px == run.v_px && run.u_begin_px <= merged.back().u_end_px) {
      merged.back().u_end_px = std::max(merged.back().u_end_px, run.u_end_px);
    } else {
      merged.push_back(run);
    }
  }
  return SearchRegion(std::move(merged));
}

cv::Rect SearchRegion::BoundingRect() const {
  if (runs_.empty()) return cv::Rect();
  int u_begin = runs_.front().u_begin_px, u_end = runs_.front().u_end_px;
  for (const PixelRun& run : runs_) {
    u_begin = std::min(u_begin, run.u_begin_px);
    u_end = std::max(u_end, run.u_end_px);
  }
  const int v_first = runs_.front().v_px;  // runs are sorted by row
  const int v_last = runs_.back().v_px;
  return cv::Rect(u_begin, v_first, u_end - u_begin, v_last - v_first + 1);
}

bool SearchRegion::Contains(int u_px, int v_px) const {
  for (const PixelRun& run : runs_) {
    if (run.v_px == v_px && u_px >= run.u_begin_px && u_px < run.u_end_px) return true;
  }
  return false;
}

}  // namespace mimic::frontend
