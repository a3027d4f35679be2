#include "frontend/patch_normal.h"

#include <cmath>
#include <optional>

#include <glog/logging.h>

#include "frontend/image_patch.h"
#include "frontend/patch_template.h"

namespace mimic::frontend {

namespace {

// The NSSD of uncorrelated patches is 2, of inverted ones 4: a missing warp scores as badly as
// a patch can.
constexpr double kWorstNormalizedSsd = 4.0;
constexpr double kPi = 3.14159265358979323846;

// A unit vector orthogonal to n, horizontal (orthogonal to W's vertical y) unless n is itself
// vertical, so that azimuth 0 means the same direction for every feature.
Eigen::Vector3d HorizontalAxisOrthogonalTo(const Eigen::Vector3d& n) {
  const Eigen::Vector3d up_W = Eigen::Vector3d::UnitY();
  Eigen::Vector3d axis = up_W.cross(n);
  if (axis.norm() < 1e-6) axis = Eigen::Vector3d::UnitX().cross(n);
  return axis.normalized();
}

}  // namespace

PatchNormal::PatchNormal(const Eigen::Vector3d& n0_W, const MatchingOptions& options) {
  const Eigen::Vector3d n0 = n0_W.normalized();
  const Eigen::Vector3d e1 = HorizontalAxisOrthogonalTo(n0);
  const Eigen::Vector3d e2 = n0.cross(e1);
  hypotheses_W_.push_back(n0);
  for (int ring = 1; ring <= options.warp_normal_rings; ++ring) {
    const double tilt_rad = options.warp_normal_max_tilt_rad * ring / options.warp_normal_rings;
    for (int k = 0; k < options.warp_normal_azimuths; ++k) {
      const double azimuth_rad = 2.0 * kPi * k / options.warp_normal_azimuths;
      const Eigen::Vector3d across = std::cos(azimuth_rad) * e1 + std::sin(azimuth_rad) * e2;
      hypotheses_W_.push_back(std::cos(tilt_rad) * n0 + std::sin(tilt_rad) * across);
    }
  }
  score_sums_.assign(hypotheses_W_.size(), 0.0);
}

void PatchNormal::AddScores(const std::vector<double>& normalized_ssd) {
  CHECK_EQ(normalized_ssd.size(), score_sums_.size()) << "one score per normal hypothesis";
  for (size_t k = 0; k < score_sums_.size(); ++k) score_sums_[k] += normalized_ssd[k];
  for (size_t k = 0; k < score_sums_.size(); ++k) {
    if (score_sums_[k] < score_sums_[best_index_]) best_index_ = static_cast<int>(k);
  }
}

std::vector<double> ScoreNormals(const PatchNormal& normal, const PatchReference& reference,
                                 const core::CameraModel& camera, const Eigen::Vector3d& p_W_m,
                                 const CameraPose& T_WC, const cv::Mat& image,
                                 const Eigen::Vector2d& uv_px, int size_px) {
  const int u_px = static_cast<int>(std::lround(uv_px.x()));
  const int v_px = static_cast<int>(std::lround(uv_px.y()));
  // The 3x3 neighbourhood's patches must all fit.
  if (!PatchFitsInImage(image.size(), u_px - 1, v_px - 1, size_px) ||
      !PatchFitsInImage(image.size(), u_px + 1, v_px + 1, size_px)) {
    return {};
  }
  const WarpProbe probe = MakeWarpProbe(camera, T_WC, uv_px, std::max(1, size_px / 2));
  std::vector<double> scores(normal.hypotheses_W().size(), kWorstNormalizedSsd);
  bool any = false;
  for (size_t k = 0; k < scores.size(); ++k) {
    const std::optional<cv::Mat> warped =
        WarpPatch(reference, camera, p_W_m, normal.hypotheses_W()[k], probe, size_px);
    if (!warped) continue;
    any = true;
    const PatchTemplate patch(*warped);
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        scores[k] = std::min(scores[k], patch.ScoreAt(image, u_px + du, v_px + dv).normalized_ssd);
      }
    }
  }
  if (!any) return {};
  return scores;
}

}  // namespace mimic::frontend
