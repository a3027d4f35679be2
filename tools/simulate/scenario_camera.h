#pragma once
// A scenario's camera stream as the dataset gets it: the scene, the fault scenes (the occluder,
// the light, the lens cover, the gain step), the renderer, and which frames are dropped
// (faults.dropouts). simulation.cpp writes its frames; tests render single frames of it, so
// that what they check is exactly what the dataset holds.

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <set>
#include <vector>

#include "core/camera.h"
#include "core/time.h"
#include "tools/simulate/dropouts.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/occluder.h"
#include "tools/simulate/renderer.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/scene.h"

namespace mimic::tools::simulate {

class ScenarioCamera {
 public:
  // Builds the scene and the occluder's textures from `seed`.
  ScenarioCamera(const Scenario& scenario, std::uint64_t seed);
  ScenarioCamera(const ScenarioCamera&) = delete;  // the renderer refers to the members
  ScenarioCamera& operator=(const ScenarioCamera&) = delete;

  // The true exposure times of every frame k, dropped or not.
  const std::vector<core::Timestamp_ns>& frame_times_ns() const { return frame_times_ns_; }
  // Whether frame k is written, or why not.
  FrameDrop DropOf(size_t k) const;
  // Frame k as the dataset has it (if it is not dropped), with its own noise stream.
  cv::Mat Render(size_t k, FrameRenderInfo* info = nullptr) const;

  const Scene& scene() const { return scene_; }
  const core::CameraModel& camera() const { return *camera_; }
  const MotionModel& motion() const { return motion_; }
  // The occluder, or nullptr without one.
  const Occluder* occluder() const { return occluder_ ? &*occluder_ : nullptr; }

 private:
  std::uint64_t seed_;
  DropoutOptions dropouts_;
  std::unique_ptr<core::CameraModel> camera_;
  MotionModel motion_;
  Scene scene_;
  std::optional<Occluder> occluder_;
  Renderer renderer_;
  std::vector<core::Timestamp_ns> frame_times_ns_;
  std::set<long long> marker_frames_;  // never dropped at random
};

}  // namespace mimic::tools::simulate
