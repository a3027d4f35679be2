#include "tools/simulate/camera_rays.h"

#include <glog/logging.h>

namespace mimic::tools::simulate {

namespace {

// Rotated-grid super-sampling (RGSS): four samples whose x and y offsets are all distinct, so
// near-horizontal and near-vertical edges get four coverage levels instead of two.
constexpr double kRgssNear = 0.125;
constexpr double kRgssFar = 0.375;
constexpr int kGridSide16 = 4;
constexpr double kHalf = 0.5;

}  // namespace

std::vector<Eigen::Vector2d> SamplePattern(int samples_per_pixel) {
  switch (samples_per_pixel) {
    case 1:
      return {Eigen::Vector2d::Zero()};
    case 4:
      return {{-kRgssNear, -kRgssFar}, {kRgssFar, -kRgssNear}, {kRgssNear, kRgssFar}, {-kRgssFar, kRgssNear}};
    case 16: {
      std::vector<Eigen::Vector2d> grid;
      for (int j = 0; j < kGridSide16; ++j) {
        for (int i = 0; i < kGridSide16; ++i) {
          grid.emplace_back((i + kHalf) / kGridSide16 - kHalf, (j + kHalf) / kGridSide16 - kHalf);
        }
      }
      return grid;
    }
    default:
      LOG(FATAL) << "unsupported samples_per_pixel " << samples_per_pixel;
  }
  return {};
}

CameraRays::CameraRays(const core::CameraModel& camera, int samples_per_pixel)
    : width_(camera.width_px()), height_(camera.height_px()), samples_per_pixel_(samples_per_pixel) {
  const std::vector<Eigen::Vector2d> pattern = SamplePattern(samples_per_pixel);
  const size_t n = static_cast<size_t>(width_) * height_ * pattern.size();
  x_I_.reserve(n);
  y_I_.reserve(n);
  z_I_.reserve(n);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      for (const Eigen::Vector2d& offset : pattern) {
        const Eigen::Vector3d ray = camera.Unproject(Eigen::Vector2d(u, v) + offset);
        x_I_.push_back(static_cast<float>(ray.x()));
        y_I_.push_back(static_cast<float>(ray.y()));
        z_I_.push_back(static_cast<float>(ray.z()));
      }
    }
  }
}

}  // namespace mimic::tools::simulate
