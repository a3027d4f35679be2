#include "frontend/patch_normal.h"

#include <cmath>
#include <optional>

#include <glog/logging.h>

#include "frontend/image_patch.h"
#include "frontend/nssd.h"
#include "frontend/patch_template.h"

namespace mimic::frontend {

namespace {

// Below this length n is taken as vertical (the cross product with y^W vanishes).
constexpr double kMinAxisNorm = 1e-6;
// The neighbourhood around the match each hypothesis may take its best score in.
constexpr int kScoreRadiusPx = 1;

// A unit vector orthogonal to n, horizontal (orthogonal to W's vertical y) unless n is itself
// vertical, so that azimuth 0 means the same direction for every feature.
Eigen::Vector3d HorizontalAxisOrthogonalTo(const Eigen::Vector3d& n) {
  const Eigen::Vector3d up_W = Eigen::Vector3d::UnitY();
  Eigen::Vector3d axis = up_W.cross(n);
  if (axis.norm() < kMinAxisNorm) axis = Eigen::Vector3d::UnitX().cross(n);
  return axis.normalized();
}

}  // namespace

PatchNormal::PatchNormal(const Eigen::Vector3d& n0_W, const MatchingOptions& options) {
  const Eigen::Vector3d n0 = n0_W.normalized();
  // e1_W, e2_W span the plane orthogonal to n0; azimuth 0 is e1_W (horizontal).
  const Eigen::Vector3d e1_W = HorizontalAxisOrthogonalTo(n0);
  const Eigen::Vector3d e2_W = n0.cross(e1_W);
  hypotheses_W_.push_back(n0);
  for (int ring = 1; ring <= options.warp_normal_rings; ++ring) {
    const double tilt_rad = options.warp_normal_max_tilt_rad * ring / options.warp_normal_rings;
    for (int k = 0; k < options.warp_normal_azimuths; ++k) {
      const double azimuth_rad = 2.0 * EIGEN_PI * k / options.warp_normal_azimuths;
      const Eigen::Vector3d across_W = std::cos(azimuth_rad) * e1_W + std::sin(azimuth_rad) * e2_W;
      hypotheses_W_.push_back(std::cos(tilt_rad) * n0 + std::sin(tilt_rad) * across_W);
    }
  }
  score_sums_.assign(hypotheses_W_.size(), 0.0);
}

void PatchNormal::AddScores(const std::vector<double>& normalized_ssd) {
  CHECK_EQ(normalized_ssd.size(), score_sums_.size()) << "one score per normal hypothesis";
  for (size_t k = 0; k < score_sums_.size(); ++k) score_sums_[k] += normalized_ssd[k];
  // The first lowest sum: an exact tie goes to the lower index, n0 first.
  best_index_ = 0;
  for (size_t k = 1; k < score_sums_.size(); ++k) {
    if (score_sums_[k] < score_sums_[best_index_]) best_index_ = static_cast<int>(k);
  }
}

std::vector<double> ScoreNormals(const PatchNormal& normal, const PatchReference& reference,
                                 const core::CameraModel& camera, const Eigen::Vector3d& p_W_m,
                                 const CameraPose& T_WI, const cv::Mat& image,
                                 const Eigen::Vector2d& uv_px, int size_px) {
  const int u_px = static_cast<int>(std::lround(uv_px.x()));
  const int v_px = static_cast<int>(std::lround(uv_px.y()));
  // The neighbourhood's patches must all fit.
  if (!PatchFitsInImage(image.size(), u_px - kScoreRadiusPx, v_px - kScoreRadiusPx, size_px) ||
      !PatchFitsInImage(image.size(), u_px + kScoreRadiusPx, v_px + kScoreRadiusPx, size_px)) {
    return {};
  }
  const WarpProbe probe = MakeWarpProbe(camera, T_WI, uv_px, WarpStepPx(size_px));
  // A missing warp scores as badly as a patch can.
  std::vector<double> scores(normal.hypotheses_W().size(), kMaxNormalizedSsd);
  bool any = false;
  for (size_t k = 0; k < scores.size(); ++k) {
    const std::optional<cv::Mat> warped =
        WarpPatch(reference, camera, p_W_m, normal.hypotheses_W()[k], probe, size_px);
    if (!warped) continue;
    any = true;
    const PatchTemplate patch(*warped);
    for (int dv = -kScoreRadiusPx; dv <= kScoreRadiusPx; ++dv) {
      for (int du = -kScoreRadiusPx; du <= kScoreRadiusPx; ++du) {
        scores[k] = std::min(scores[k], patch.ScoreAt(image, u_px + du, v_px + dv).normalized_ssd);
      }
    }
  }
  if (!any) return {};
  return scores;
}

}  // namespace mimic::frontend
