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

// The image path of a point seen at points_W[k] from poses[k], k = 0.. (a back-and-forth
// motion counts with its whole path); where it is not in front of the camera the path breaks.
double ImagePath_px(const core::CameraModel& camera, const std::vector<Pose>& poses,
                    const std::vector<Eigen::Vector3d>& points_W) {
  double path_px = 0.0;
  Eigen::Vector2d previous = Eigen::Vector2d::Zero();
  bool has_previous = false;
  for (size_t k = 0; k < poses.size(); ++k) {
    Eigen::Vector2d uv;
    if (!camera.Project(poses[k].R_WI.transpose() * (points_W[k] - poses[k].p_WI_m), &uv)) {
      has_previous = false;
      continue;
    }
    if (has_previous) path_px += (uv - previous).norm();
    previous = uv;
    has_previous = true;
  }
  return path_px;
}

}  // namespace

Renderer::Renderer(const Scene& scene, const core::CameraModel& camera, const RenderOptions& options,
                   const RenderFaults& faults)
    : scene_(scene), camera_(camera), options_(options), faults_(faults), rays_(camera, options.samples_per_pixel) {}

void Renderer::Accumulate(const Pose& pose, double t_s, float weight, cv::Mat* accumulator) const {
  const int spp = rays_.samples_per_pixel();
  const int pixels = rays_.width() * rays_.height();
  sample_radiance_.resize(static_cast<size_t>(pixels) * spp);
  const bool occluder_in_room = faults_.occluder != nullptr && faults_.occluder->path().PresentAt(t_s);
  if (occluder_in_room) sample_t_.resize(sample_radiance_.size());
  scene_.TraceRadiance(pose.R_WI, pose.p_WI_m, rays_.x_I(), rays_.y_I(), rays_.z_I(), rays_.num_rays(),
                       sample_radiance_.data(), occluder_in_room ? sample_t_.data() : nullptr);
  if (occluder_in_room) {
    faults_.occluder->Trace(pose.R_WI, pose.p_WI_m, t_s, rays_.x_I(), rays_.y_I(), rays_.z_I(), rays_.num_rays(),
                            sample_t_.data(), sample_radiance_.data());
  }
  // The light and the lens cover scale the radiance of this instant (1 without them, which
  // leaves the arithmetic of a scenario without faults as it was).
  const float light = static_cast<float>(RadianceScale(faults_.image, t_s));
  const float scale = weight * light / static_cast<float>(spp);
  float* out = accumulator->ptr<float>();
  const float* in = sample_radiance_.data();
  for (int p = 0; p < pixels; ++p) {
    float sum = 0.0f;
    for (int s = 0; s < spp; ++s) sum += in[s];
    out[p] += scale * sum;
    in += spp;
  }
}

cv::Mat Renderer::RenderInstant(const Pose& pose, double t_s) const {
  cv::Mat image = cv::Mat::zeros(rays_.height(), rays_.width(), CV_32FC1);
  Accumulate(pose, t_s, 1.0f, &image);
  return image;
}

FrameRenderInfo Renderer::PlanExposure(const PoseFunction& pose_at, double t_s) const {
  FrameRenderInfo info;
  if (options_.exposure_s <= 0.0) return info;
  // The scene points at the grid pixels at mid-exposure, and the occluder's points where it
  // stands before them (those move with it).
  const Pose mid = pose_at(t_s);
  const OccluderPath* occluder = faults_.occluder != nullptr ? &faults_.occluder->path() : nullptr;
  std::vector<Eigen::Vector3d> points_W, occluder_points_O;
  for (int j = 0; j < kMotionGrid; ++j) {
    for (int i = 0; i < kMotionGrid; ++i) {
      const Eigen::Vector2d uv((i + kHalf) / kMotionGrid * camera_.width_px(),
                               (j + kHalf) / kMotionGrid * camera_.height_px());
      const Eigen::Vector3d direction_W = mid.R_WI * camera_.Unproject(uv);
      const std::optional<RayHit> hit = scene_.CastRay(mid.p_WI_m, direction_W);
      const auto on_occluder = occluder != nullptr ? occluder->CastRay(mid.p_WI_m, direction_W, t_s) : std::nullopt;
      if (on_occluder && (!hit || on_occluder->first < hit->t)) {
        occluder_points_O.push_back(on_occluder->second);
      } else if (hit) {
        points_W.push_back(hit->p_W_m);
      }
    }
  }
  // Their image paths over the exposure.
  std::vector<double> times_s;
  std::vector<Pose> poses;
  for (int k = 0; k <= kMotionSteps; ++k) {
    times_s.push_back(t_s + options_.exposure_s * (static_cast<double>(k) / kMotionSteps - kHalf));
    poses.push_back(pose_at(times_s.back()));
  }
  for (const Eigen::Vector3d& p_W : points_W) {
    info.image_motion_px =
        std::max(info.image_motion_px, ImagePath_px(camera_, poses, std::vector<Eigen::Vector3d>(poses.size(), p_W)));
  }
  // The occluder's points move themselves.
  if (!occluder_points_O.empty()) {
    std::vector<OccluderPose> occluder_poses;
    for (const double t : times_s) occluder_poses.push_back(occluder->PoseAt(t));
    for (const Eigen::Vector3d& p_O : occluder_points_O) {
      std::vector<Eigen::Vector3d> path_W;
      for (const OccluderPose& o : occluder_poses) path_W.push_back(o.R_WO * p_O + o.p_WO_m);
      info.image_motion_px = std::max(info.image_motion_px, ImagePath_px(camera_, poses, path_W));
    }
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
    Accumulate(pose_at(t_s), t_s, 1.0f, &radiance);
  } else {
    // Sub-frame k renders the middle of the k-th of `subframes` equal parts of the exposure
    // (the midpoint rule for the time integral of the image).
    const float weight = 1.0f / static_cast<float>(plan.subframes);
    for (int k = 0; k < plan.subframes; ++k) {
      const double fraction = (k + kHalf) / plan.subframes - kHalf;
      const double sub_s = t_s + options_.exposure_s * fraction;
      Accumulate(pose_at(sub_s), sub_s, weight, &radiance);
    }
  }
  Rng rng(noise_seed);
  cv::Mat image(rays_.height(), rays_.width(), CV_8UC1);
  const float* in = radiance.ptr<float>();
  uchar* out = image.ptr<uchar>();
  const int pixels = rays_.width() * rays_.height();
  const float sigma = static_cast<float>(options_.noise_sigma_grey);
  // The gain amplifies the signal before the read noise is added (1: the image as it was).
  const float gain = static_cast<float>(CameraGain(faults_.image, t_s));
  for (int p = 0; p < pixels; ++p) {
    const float noisy = gain * in[p] + (sigma > 0.0f ? sigma * static_cast<float>(rng.Normal()) : 0.0f);
    out[p] = static_cast<uchar>(std::clamp(std::floor(noisy + 0.5f), 0.0f, kMaxGrey));
  }
  if (info != nullptr) *info = plan;
  return image;
}

}  // namespace mimic::tools::simulate
