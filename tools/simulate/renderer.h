#pragma once
// Renders camera frames of the scene: exact perspective through the camera model by ray
// casting, super-sampled anti-aliasing, motion blur integrated over the exposure, additive
// Gaussian sensor noise and 8-bit quantization; with the fault scenes that change what the
// camera sees over time (a moving occluder, the light, a covered lens, a gain step).

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera.h"
#include "tools/simulate/camera_rays.h"
#include "tools/simulate/image_faults.h"
#include "tools/simulate/occluder.h"
#include "tools/simulate/pose.h"
#include "tools/simulate/render_options.h"
#include "tools/simulate/scene.h"

namespace mimic::tools::simulate {

// What one frame took.
struct FrameRenderInfo {
  int subframes = 1;           // renders averaged for motion blur
  double image_motion_px = 0;  // largest image path of a scene point during the exposure
};

// What changes in the picture besides the camera's pose (the scenario's fault scenes); the
// default changes nothing.
struct RenderFaults {
  const Occluder* occluder = nullptr;  // walks through the scene; must outlive the renderer
  ImageFaultOptions image;             // the light, the lens cover, the gain
};

// Not thread-safe: one renderer reuses one scratch buffer (use one renderer per thread).
class Renderer {
 public:
  // Keeps references to scene and camera, which must outlive the renderer.
  Renderer(const Scene& scene, const core::CameraModel& camera, const RenderOptions& options,
           const RenderFaults& faults = {});

  // The noise-free image (CV_32FC1, grey levels) seen at one instant, anti-aliased; t_s places
  // the occluder and sets the light (the static scene does not depend on it). No gain.
  cv::Mat RenderInstant(const Pose& pose, double t_s = 0.0) const;

  // The frame with timestamp t_s: the mean of the instants of its exposure (see
  // RenderOptions), plus noise from Rng(noise_seed), rounded and clamped to 8 bits.
  cv::Mat RenderFrame(const PoseFunction& pose_at, double t_s, std::uint64_t noise_seed,
                      FrameRenderInfo* info = nullptr) const;

  // How many sub-frames the exposure around t_s needs, and the image motion that decided it
  // (of the points seen at a grid of pixels: the room's, and the occluder's, which move
  // themselves).
  FrameRenderInfo PlanExposure(const PoseFunction& pose_at, double t_s) const;

  const RenderOptions& options() const { return options_; }

 private:
  // Adds the anti-aliased radiance at `pose` and time t_s, times `weight`, to `accumulator`
  // (CV_32FC1).
  void Accumulate(const Pose& pose, double t_s, float weight, cv::Mat* accumulator) const;

  const Scene& scene_;
  const core::CameraModel& camera_;
  RenderOptions options_;
  RenderFaults faults_;
  CameraRays rays_;
  mutable std::vector<float> sample_radiance_;  // scratch for one instant's ray samples
  mutable std::vector<float> sample_t_;         // ... and their distances to the scene
};

}  // namespace mimic::tools::simulate
