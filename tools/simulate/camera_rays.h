#pragma once
// The rays of a camera's pixels in the interface frame I, computed once: for each pixel, the
// sample positions of the anti-aliasing pattern, unprojected through the camera model (lens
// distortion included, so a rendered image is what that lens would see).

#include <Eigen/Core>
#include <vector>

#include "core/camera.h"

namespace mimic::tools::simulate {

// Sub-pixel offsets (px, relative to the pixel centre) of the anti-aliasing pattern with
// `samples_per_pixel` samples (1, 4 or 16; CHECKed).
std::vector<Eigen::Vector2d> SamplePattern(int samples_per_pixel);

class CameraRays {
 public:
  CameraRays(const core::CameraModel& camera, int samples_per_pixel);

  int width() const { return width_; }
  int height() const { return height_; }
  int samples_per_pixel() const { return samples_per_pixel_; }
  int num_rays() const { return static_cast<int>(x_I_.size()); }
  // Ray of sample s of pixel (u, v) at index (v * width + u) * samples_per_pixel + s, in I and
  // scaled to z = 1, stored as three arrays (x, y, z) so the tracer's loops vectorize.
  const float* x_I() const { return x_I_.data(); }
  const float* y_I() const { return y_I_.data(); }
  const float* z_I() const { return z_I_.data(); }

 private:
  int width_;
  int height_;
  int samples_per_pixel_;
  std::vector<float> x_I_, y_I_, z_I_;
};

}  // namespace mimic::tools::simulate
