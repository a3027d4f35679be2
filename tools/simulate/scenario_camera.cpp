#include "tools/simulate/scenario_camera.h"

#include "tools/simulate/random.h"
#include "tools/simulate/sample_times.h"

namespace mimic::tools::simulate {

namespace {

std::optional<Occluder> MakeOccluder(const Scenario& s, std::uint64_t seed) {
  if (!s.faults.occluder.enabled()) return std::nullopt;
  return std::optional<Occluder>(std::in_place, s.faults.occluder, s.scene, seed);
}

}  // namespace

ScenarioCamera::ScenarioCamera(const Scenario& scenario, std::uint64_t seed)
    : seed_(seed),
      dropouts_(scenario.faults.dropouts),
      camera_(core::MakeCamera(scenario.camera)),
      motion_(scenario.motion),
      scene_(scenario.scene, seed),
      occluder_(MakeOccluder(scenario, seed)),
      renderer_(scene_, *camera_, scenario.render, RenderFaults{occluder(), scenario.faults.image}),
      frame_times_ns_(SampleTimes_ns(scenario.camera.rate_hz, scenario.duration_s)) {
  for (const MarkerEventOptions& e : scenario.markers.events) marker_frames_.insert(e.frame);
}

FrameDrop ScenarioCamera::DropOf(size_t k) const {
  return CameraFrameDrop(dropouts_, seed_, k, frame_times_ns_.at(k), marker_frames_.count(static_cast<long long>(k)) > 0);
}

cv::Mat ScenarioCamera::Render(size_t k, FrameRenderInfo* info) const {
  const PoseFunction pose_at = [this](double t_s) { return motion_.PoseAt(t_s); };
  return renderer_.RenderFrame(pose_at, core::NanosecondsToSeconds(frame_times_ns_.at(k)),
                               StreamSeed(seed_, RandomStream::kImageNoise, k), info);
}

}  // namespace mimic::tools::simulate
