#include "frontend/patch_warp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glog/logging.h>

namespace mimic::frontend {

namespace {

// The pixel of the detection image that the ray d_W from the current camera sees on the plane.
std::optional<Eigen::Vector2d> MapToDetection(const PatchReference& reference,
                                              const core::CameraModel& camera,
                                              const Eigen::Vector3d& p_W_m,
                                              const Eigen::Vector3d& n_W, const CameraPose& T_WI,
                                              const Eigen::Vector3d& d_W) {
  const double lambda = n_W.dot(p_W_m - T_WI.p_WI_m) / n_W.dot(d_W);
  // A ray parallel to the plane gives an infinite λ, one that meets it behind the camera a
  // negative λ: either way the plane is not in front of this pixel.
  if (!std::isfinite(lambda) || lambda <= 0.0) return std::nullopt;
  const Eigen::Vector3d X_W_m = T_WI.p_WI_m + lambda * d_W;
  const Eigen::Vector3d y_I0_m = reference.T_WI0.R_WI.transpose() * (X_W_m - reference.T_WI0.p_WI_m);
  Eigen::Vector2d uv0_px;
  if (!camera.Project(y_I0_m, &uv0_px)) return std::nullopt;
  return uv0_px;
}

}  // namespace

PatchReference MakePatchReference(const cv::Mat& image, const Eigen::Vector2d& uv_px,
                                  int region_size_px, const CameraPose& T_WI0) {
  CHECK_EQ(image.type(), CV_8UC1) << "patch references are cut from 8-bit grey images";
  const cv::Rect image_rect(0, 0, image.cols, image.rows);
  const cv::Point centre(static_cast<int>(std::lround(uv_px.x())),
                         static_cast<int>(std::lround(uv_px.y())));
  CHECK(image_rect.contains(centre)) << "corner (" << uv_px.transpose() << ") outside the image";
  const int half_px = region_size_px / 2;
  const cv::Rect wanted(centre.x - half_px, centre.y - half_px, region_size_px, region_size_px);
  const cv::Rect kept = wanted & image_rect;
  PatchReference reference;
  reference.region = image(kept).clone();
  reference.origin_px = kept.tl();
  reference.uv_px = uv_px;
  reference.T_WI0 = T_WI0;
  return reference;
}

WarpProbe MakeWarpProbe(const core::CameraModel& camera, const CameraPose& T_WI,
                        const Eigen::Vector2d& uv_px, double step_px) {
  WarpProbe probe;
  probe.T_WI = T_WI;
  probe.step_px = step_px;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector2d step = step_px * Eigen::Vector2d::Unit(axis);
    probe.d_W[2 * axis] = T_WI.R_WI * camera.Unproject(uv_px + step);
    probe.d_W[2 * axis + 1] = T_WI.R_WI * camera.Unproject(uv_px - step);
  }
  return probe;
}

std::optional<Eigen::Matrix2d> WarpJacobian(const PatchReference& reference,
                                            const core::CameraModel& camera,
                                            const Eigen::Vector3d& p_W_m,
                                            const Eigen::Vector3d& n_W, const WarpProbe& probe) {
  const double side_now = n_W.dot(probe.T_WI.p_WI_m - p_W_m);
  const double side_at_detection = n_W.dot(reference.T_WI0.p_WI_m - p_W_m);
  if (!(side_now * side_at_detection > 0.0)) return std::nullopt;
  Eigen::Matrix2d A;
  for (int axis = 0; axis < 2; ++axis) {
    const auto plus = MapToDetection(reference, camera, p_W_m, n_W, probe.T_WI, probe.d_W[2 * axis]);
    const auto minus = MapToDetection(reference, camera, p_W_m, n_W, probe.T_WI, probe.d_W[2 * axis + 1]);
    if (!plus || !minus) return std::nullopt;
    A.col(axis) = (*plus - *minus) / (2.0 * probe.step_px);
  }
  if (!A.allFinite()) return std::nullopt;
  return A;
}

std::optional<cv::Mat> WarpTemplate(const PatchReference& reference, const Eigen::Matrix2d& A,
                                    int size_px) {
  CHECK(size_px > 0 && size_px % 2 == 1) << "templates have an odd side, got " << size_px;
  const double half_px = size_px / 2;
  const cv::Mat& region = reference.region;
  // The reference's centre in region coordinates.
  const Eigen::Vector2d centre(reference.uv_px.x() - reference.origin_px.x,
                               reference.uv_px.y() - reference.origin_px.y);
  // The map is affine, so the samples' extremes are those of the template's corners: all
  // samples need their bilinear neighbours inside the region when the corners do.
  for (const double du : {-half_px, half_px}) {
    for (const double dv : {-half_px, half_px}) {
      const Eigen::Vector2d s = centre + A * Eigen::Vector2d(du, dv);
      if (!(s.x() >= 0.0 && s.y() >= 0.0 && s.x() <= region.cols - 1 && s.y() <= region.rows - 1)) {
        return std::nullopt;
      }
    }
  }
  // Template pixel (col, row) samples the region at centre + A ((col, row) − half), bilinear;
  // along a row the sample point steps by A's first column.
  const Eigen::Vector2d step_col = A.col(0);
  const Eigen::Vector2d step_row = A.col(1);
  Eigen::Vector2d row_start = centre - A * Eigen::Vector2d(half_px, half_px);
  const int last_col = region.cols - 1;
  const int last_row = region.rows - 1;
  cv::Mat out(size_px, size_px, CV_8UC1);
  for (int row = 0; row < size_px; ++row, row_start += step_row) {
    Eigen::Vector2d s = row_start;
    std::uint8_t* out_row = out.ptr<std::uint8_t>(row);
    for (int col = 0; col < size_px; ++col, s += step_col) {
      // The corners' check bounds every sample to the region; the clamps absorb rounding, and
      // x1 / y1 stay on the last column / row for a sample exactly on it (weight 0 beyond).
      const int x0 = std::clamp(static_cast<int>(s.x()), 0, last_col);
      const int y0 = std::clamp(static_cast<int>(s.y()), 0, last_row);
      const int x1 = std::min(x0 + 1, last_col);
      const int y1 = std::min(y0 + 1, last_row);
      const double fx = s.x() - x0;
      const double fy = s.y() - y0;
      const std::uint8_t* top = region.ptr<std::uint8_t>(y0);
      const std::uint8_t* bottom = region.ptr<std::uint8_t>(y1);
      const double upper = top[x0] + fx * (top[x1] - top[x0]);
      const double lower = bottom[x0] + fx * (bottom[x1] - bottom[x0]);
      out_row[col] = cv::saturate_cast<std::uint8_t>(upper + fy * (lower - upper));
    }
  }
  return out;
}

std::optional<cv::Mat> WarpPatch(const PatchReference& reference, const core::CameraModel& camera,
                                 const Eigen::Vector3d& p_W_m, const Eigen::Vector3d& n_W,
                                 const WarpProbe& probe, int size_px) {
  const auto A = WarpJacobian(reference, camera, p_W_m, n_W, probe);
  if (!A) return std::nullopt;
  return WarpTemplate(reference, *A, size_px);
}

}  // namespace mimic::frontend
