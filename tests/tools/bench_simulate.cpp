// Rendering speed of mimic_simulate (issue 3: without blur, at least 30 frames/s at 320x240
// on one core). Run from the project root, which holds configs/scenarios/:
//   build/bench/tools_bench_simulate
// The "fps" counter is frames per second of wall time on one thread.

#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "core/camera.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/random.h"
#include "tools/simulate/renderer.h"
#include "tools/simulate/sample_times.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/scene.h"

namespace mimic::tools::simulate {
namespace {

constexpr char kScenario[] = "configs/scenarios/paper_markers.yaml";

// The paper_markers scene and motion, built once.
struct Setup {
  Scenario scenario;
  std::unique_ptr<core::CameraModel> camera;
  std::unique_ptr<Scene> scene;
  std::unique_ptr<MotionModel> motion;
  std::vector<core::Timestamp_ns> frame_times;
};

const Setup* GetSetup() {
  static const Setup* setup = [] () -> const Setup* {
    if (!std::ifstream(kScenario).good()) return nullptr;
    auto* s = new Setup;
    s->scenario = LoadScenario(kScenario);
    s->camera = core::MakeCamera(s->scenario.camera);
    s->scene = std::make_unique<Scene>(s->scenario.scene, s->scenario.seed);
    s->motion = std::make_unique<MotionModel>(s->scenario.motion);
    s->frame_times = SampleTimes_ns(s->scenario.camera.rate_hz, s->scenario.duration_s);
    return s;
  }();
  return setup;
}

// Frames of paper_markers in turn, rendered with `exposure_s`, with noise and quantization.
void RenderFrames(benchmark::State& state, double exposure_s, bool encode_png) {
  const Setup* s = GetSetup();
  if (s == nullptr) {
    state.SkipWithError("run from the project root (configs/scenarios/paper_markers.yaml not found)");
    return;
  }
  RenderOptions options = s->scenario.render;
  options.exposure_s = exposure_s;
  const Renderer renderer(*s->scene, *s->camera, options);
  const PoseFunction pose_at = [s](double t) { return s->motion->PoseAt(t); };
  size_t k = 0;
  long subframes = 0;
  std::vector<uchar> png;
  for (auto _ : state) {
    FrameRenderInfo info;
    const cv::Mat image = renderer.RenderFrame(pose_at, core::NanosecondsToSeconds(s->frame_times[k]),
                                               StreamSeed(1, RandomStream::kImageNoise, k), &info);
    if (encode_png) cv::imencode(".png", image, png);
    benchmark::DoNotOptimize(image.data);
    subframes += info.subframes;
    k = (k + 7) % s->frame_times.size();  // spread over the whole scenario
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["subframes_per_frame"] = static_cast<double>(subframes) / static_cast<double>(state.iterations());
}

// The target: no blur, 320x240, 4 rays per pixel.
void BM_RenderFrameNoBlur(benchmark::State& state) { RenderFrames(state, 0.0, false); }
BENCHMARK(BM_RenderFrameNoBlur)->Unit(benchmark::kMillisecond)->UseRealTime();

// As the scenario renders (20 ms exposure, adaptive sub-frames), plus the PNG encoding.
void BM_RenderFrameAsScenario(benchmark::State& state) { RenderFrames(state, 0.02, true); }
BENCHMARK(BM_RenderFrameAsScenario)->Unit(benchmark::kMillisecond)->UseRealTime();

// Building the scene: painting every surface's texture.
void BM_BuildScene(benchmark::State& state) {
  const Setup* s = GetSetup();
  if (s == nullptr) {
    state.SkipWithError("run from the project root (configs/scenarios/paper_markers.yaml not found)");
    return;
  }
  for (auto _ : state) {
    const Scene scene(s->scenario.scene, 1);
    benchmark::DoNotOptimize(&scene);
  }
}
BENCHMARK(BM_BuildScene)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace mimic::tools::simulate
