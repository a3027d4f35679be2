#include "tools/simulate/renderer.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "tools/simulate/random.h"

namespace mimic::tools::simulate {

namespace {

// Image motion during an exposure is measured on a grid of kMotionGrid x kMotionGrid pixels
// (the scene points seen there at mid-exposure), along kMotionSteps pieces of the exposure,
// so that a back-and-forth motion within one exposure is counted with its full path.
constexpr int kMotionGrid = 5;
constexpr int kMotionSteps = 8;
constexpr double kHalf = 0.5;
constexpr float kMaxGrey = 255.0f;

}  // namespace

Renderer::Renderer(const Scene& scene, const core::CameraModel& camera, const RenderOptions& options)
    : scene_(scene), camera_(camera), options_(options), rays_(camera, options.samples_per_pixel) {}

void Renderer::Accumulate(const Pose& pose, float weight, cv::Mat* accumulator) const {
  const int spp = rays_.samples_per_pixel();
  const int pixels = rays_.width() * rays_.height();
  sample_radiance_.resize(static_cast<size_t>(pixels) * spp);
  scene_.TraceRadiance(pose.R_WI, pose.p_WI_m, rays_.x_I(), rays_.y_I(), rays_.z_I(), rays_.num_rays(),
                       sample_radiance_.data());
  const float scale = weight / static_cast<float>(spp);
  float* out = accumulator->ptr<float>();
  const float* in = sample_radiance_.data();
  for (int p = 0; p < pixels; ++p) {
    float sum = 0.0f;
    for (int s = 0; s < spp; ++s) sum += in[s];
    out[p] += scale * sum;
    in += spp;
  }
}

cv::Mat Renderer::RenderInstant(const Pose& pose) const {
  cv::Mat image = cv::Mat::zeros(rays_.height(), rays_.width(), CV_32FC1);
  Accumulate(pose, 1.0f, &image);
  return image;
}

FrameRenderInfo Renderer::PlanExposure(const PoseFunction& pose_at, double t_s) const {
  FrameRenderInfo info;
  if (options_.exposure_s <= 0.0) return info;
  // The scene points at the grid pixels at mid-exposure.
  const Pose mid = pose_at(t_s);
  std::vector<Eigen::Vector3d> points_W;
  for (int j = 0; j < kMotionGrid; ++j) {
    for (int i = 0; i < kMotionGrid; ++i) {
      const Eigen::Vector2d uv((i + kHalf) / kMotionGrid * camera_.width_px(),
                               (j + kHalf) / kMotionGrid * camera_.height_px());
      const std::optional<RayHit> hit = scene_.CastRay(mid.p_WI_m, mid.R_WI * camera_.Unproject(uv));
      if (hit) points_W.push_back(hit->p_W_m);
    }
  }
  // Their image paths over the exposure.
  std::vector<Pose> poses;
  for (int k = 0; k <= kMotionSteps; ++k) {
    poses.push_back(pose_at(t_s + options_.exposure_s * (static_cast<double>(k) / kMotionSteps - kHalf)));
  }
  for (const Eigen::Vector3d& p_W : points_W) {
    double path_px = 0.0;
    Eigen::Vector2d previous = Eigen::Vector2d::Zero();
    bool has_previous = false;
    for (const Pose& pose : poses) {
      Eigen::Vector2d uv;
      if (!camera_.Project(pose.R_WI.transpose() * (p_W - pose.p_WI_m), &uv)) {
        has_previous = false;
        continue;
      }
      if (has_previous) path_px += (uv - previous).norm();
      previous = uv;
      has_previous = true;
    }
    info.image_motion_px = std::max(info.image_motion_px, path_px);
  }
  info.subframes = std::clamp(static_cast<int>(std::ceil(info.image_motion_px / options_.blur_max_step_px)),
                              1, options_.blur_max_subframes);
  return info;
}

cv::Mat Renderer::RenderFrame(const PoseFunction& pose_at, double t_s, std::uint64_t noise_seed,
                              FrameRenderInfo* info) const {
  const FrameRenderInfo plan = PlanExposure(pose_at, t_s);
  cv::Mat radiance = cv::Mat::zeros(rays_.height(), rays_.width(), CV_32FC1);
  if (plan.subframes == 1) {
    Accumulate(pose_at(t_s), 1.0f, &radiance);
  } else {
    // Sub-frame k renders the middle of the k-th of `subframes` equal parts of the exposure
    // (the midpoint rule for the time integral of the image).
    const float weight = 1.0f / static_cast<float>(plan.subframes);
    for (int k = 0; k < plan.subframes; ++k) {
      const double fraction = (k + kHalf) / plan.subframes - kHalf;
      Accumulate(pose_at(t_s + options_.exposure_s * fraction), weight, &radiance);
    }
  }
  Rng rng(noise_seed);
  cv::Mat image(rays_.height(), rays_.width(), CV_8UC1);
  const float* in = radiance.ptr<float>();
  uchar* out = image.ptr<uchar>();
  const int pixels = rays_.width() * rays_.height();
  const float sigma = static_cast<float>(options_.noise_sigma_grey);
  for (int p = 0; p < pixels; ++p) {
    const float noisy = in[p] + (sigma > 0.0f ? sigma * static_cast<float>(rng.Normal()) : 0.0f);
    out[p] = static_cast<uchar>(std::clamp(std::floor(noisy + 0.5f), 0.0f, kMaxGrey));
  }
  if (info != nullptr) *info = plan;
  return image;
}

}  // namespace mimic::tools::simulate
